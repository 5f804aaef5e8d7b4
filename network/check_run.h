#pragma once
// Check mode: runs a graph node by node, each beside its CPU reference (network/node_check.h).
// For node i: download its inputs and outputs, record and submit that node alone, download its
// outputs again, compute the expected outputs on the host from the inputs as they were before
// the node ran, and compare: relative L2 over each declared output region against the node's
// tolerance, and every element outside the regions unchanged bit for bit. Each node is judged on
// the device's own inputs, so an error does not spread to the nodes after it. After the first
// failure (by default) the remaining nodes run in one submission, unchecked, so the graph's
// outputs are still what a plain run gives.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/context.h"
#include "network/graph.h"

namespace pagc {

struct CheckOptions {
  bool stop_at_first_failure = true;  // false: check every node and report every failure
  std::string only;                   // check only nodes whose name contains this ("" = all)
};

struct NodeCheckResult {
  enum class Status { Passed, Failed, Unchecked, Skipped };
  size_t node = 0;
  std::string name, op;
  Status status = Status::Unchecked;
  // The output with the largest rel_l2 / tolerance (all outputs pass or the first failing one).
  std::string tensor;
  double rel_l2 = 0, tolerance = 0;
  int64_t worst_index = -1;        // flat index in `tensor` of the largest |got − expected|
  std::string worst_coords;        // the same as [i, j, c] in the tensor's shape
  float got = 0, expected = 0;     // the values there
  int64_t changed_outside = 0;     // elements outside the declared regions the node changed
  int64_t first_changed_outside = -1;
  bool reference_nonfinite = false;  // the reference produced NaN/Inf (bad inputs)
  double gpu_ms = 0, cpu_ms = 0;   // the node's submission; its reference
};

struct CheckReport {
  size_t graph_nodes = 0;
  std::vector<NodeCheckResult> nodes;  // every node visited, in execution order
  size_t checked = 0, passed = 0, failed = 0, skipped = 0;
  std::vector<std::string> unchecked;  // names of the graph's nodes that have no check (all of them)
  int first_failure = -1;              // index into nodes, -1 when none
  bool stopped_early = false;          // nodes after the first failure ran unchecked
  double wall_ms = 0;

  bool ok() const { return failed == 0; }
  // One line on the first failure ("" when none): node, op, tensor, rel L2 vs tolerance, worst element.
  std::string failure_message() const;
  // Counts, unchecked node names, worst rel L2 per op kind, time.
  std::string summary() const;
  // One line per visited node.
  std::string table() const;
  // Worst rel L2 and the node it came from, per op kind (checked nodes only).
  std::map<std::string, std::pair<double, std::string>> worst_by_op() const;
};

// The graph must be allocated and its input tensors written. Throws pagc::Error only for device
// errors or a check that is inconsistent with its tensors, never for a failed comparison.
CheckReport check_graph(Context& ctx, const Graph& graph, const CheckOptions& options = {});

// $PAGC_CHECK: 0 (or unset) off, 1 check mode, 2 also the per-node table; $PAGC_CHECK_ONLY fills
// CheckOptions::only.
int check_level_from_env();
CheckOptions check_options_from_env();

}  // namespace pagc
