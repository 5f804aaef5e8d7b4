#pragma once
// Which GEMM kernel runs a given shape on a given device, and with which tile sizes. Decided
// from DeviceCaps and the shape only (never from vendor names), once, when a Gemm is built.
//
//   generic    shaders/gemm.comp: any shape and stride; one row × 8 columns per invocation.
//   broadcast  shaders/gemm_broadcast.comp: CPU drivers (lavapipe). Lane = output row, the
//              workgroup's W tile in shared memory read at compile-time-constant offsets,
//              fully unrolled by specialization constants. Needs K, lda, a_offset % 4 == 0 and
//              the whole K of NS ≥ 4 columns in shared memory (K ≤ shared bytes / 16); chosen
//              automatically for M ≥ 16 and ≥ 2^26 FLOP (below, its pipeline build costs more
//              than it saves). A and W are read through texel buffers where each fits
//              maxTexelBufferElements, else through the shader's storage-buffer build.
//   rolled     shaders/gemm_rolled.comp: CPU drivers, fast to compile. Lane = output row, a
//              rolled K loop over blocks of KB vec4s, W handed to every lane by subgroupShuffle,
//              every size and offset a push constant (one pipeline per epilogue, not per
//              shape). Needs subgroup shuffle in compute, a subgroup of ≥ 4 lanes, and K, lda,
//              a_offset % 4 == 0. Chosen for every shape it can take under the fast-start
//              kernel preference (engine/kernel_preference.h), or on request (PAGC_GEMM=rolled).
//   tiled      shaders/gemm_tiled.comp: GPUs. 64×64 output tiles through shared memory, 4×4
//              outputs per invocation; any shape and stride.
//
// PAGC_GEMM=generic|fast|broadcast|rolled|tiled overrides the automatic choice for debugging ("fast":
// the device's fast kernel even where the heuristics would pick generic, e.g. tiny M); a shape
// the forced kernel cannot take still falls back to generic.
// PAGC_GEMM_TUNE="ns=32,nc=16,wg=128,order=0" overrides broadcast tile sizes, "ns=16,kb=8,wg=64,r=2"
// rolled ones (tuning only).
#include <cstdint>
#include <string>

#include "engine/device_caps.h"
#include "engine/kernel_preference.h"

namespace pagc::ops {

// A request; a plan's variant is always Generic, Broadcast, Rolled or Tiled.
enum class GemmVariant { Auto, Generic, Fast, Broadcast, Rolled, Tiled };

const char* to_string(GemmVariant v);
// "auto", "generic", "fast", "broadcast", "rolled", "tiled"; throws pagc::Error on anything else.
GemmVariant parse_gemm_variant(const std::string& name);

// The shape after defaults (lda/ldc/ldr resolved).
struct GemmLayout {
  int64_t M = 0, N = 0, K = 0;
  int64_t lda = 0, a_offset = 0, ldc = 0, c_offset = 0, ldr = 0, r_offset = 0;
  bool residual = false;
};

struct GemmPlan {
  GemmVariant variant = GemmVariant::Generic;
  std::string why;  // why this variant (e.g. "K % 4 != 0"), for logs and tests
  // broadcast and rolled
  uint32_t wg = 128;      // rows per workgroup
  uint32_t ns = 32;       // columns per workgroup
  // rolled only
  uint32_t kb = 8;        // vec4s per K block (≤ the subgroup size)
  uint32_t n_groups = 1;  // workgroups along N (the last one may be ragged)
  uint32_t rm = 1;        // rows per lane
  // broadcast only
  uint32_t nc = 8;        // accumulators per column group (multiple of 4)
  uint32_t order = 0;     // 0: k4 -> column -> component, 1: k4 -> component -> column
  uint32_t slices = 1;    // full NS-column slices in the main dispatch
  uint32_t tail_ns = 0;   // columns of the tail dispatch (N % NS), 0 = none
  // broadcast and rolled
  bool c_vec = false;     // vec4 C stores
  bool r_vec = false;     // vec4 residual loads
  bool storage_reads = false;  // A or W exceeds maxTexelBufferElements: the kernel's .storage build
};

// requested = Auto consults $PAGC_GEMM, then the preference; an explicit request ignores both.
GemmPlan plan_gemm(const DeviceCaps& caps, const GemmLayout& layout, GemmVariant requested,
                   KernelPreference preference = KernelPreference::FastRun);

}  // namespace pagc::ops
