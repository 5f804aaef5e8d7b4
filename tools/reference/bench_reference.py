#!/usr/bin/python3
"""PyTorch baseline for docs/PERFORMANCE.md: the full default PAGCNet (all decoders, default
sizes) with seeded weights, or a model file (--model, its own config and input size), on the
CPU, torch.set_num_threads(--threads).

    /usr/bin/python3 tools/reference/bench_reference.py --size 512 [--seed 3] [--runs 3]
    /usr/bin/python3 tools/reference/bench_reference.py --model models/pagc-synth128.safetensors

Prints every forward time, the median, and the peak RSS of the process (getrusage ru_maxrss,
whole process: Python, torch, weights and activations). The input is the deterministic
synthetic panorama of make_goldens.py. Stage tensors are not kept (forward(stages=False)).
"""
import argparse
import os
import resource
import statistics
import sys
import time

import json

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402
import seeded_init  # noqa: E402
from make_goldens import synthetic_panorama  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--size", type=int, default=512, help="input height H (W = 2H)")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--embed-dim", type=int, default=32)
    ap.add_argument("--model", help="a PAGCNet .safetensors (overrides --size/--embed-dim/--seed)")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    t0 = time.perf_counter()
    if a.model:
        tensors, meta = safetensors_io.load(a.model, with_metadata=True)
        cfg = pagcnet.make_config(**json.loads(meta["pagc.config"]))
        model = pagcnet.PAGCNet(cfg)
        model.load_pagc_state_dict({k: np.asarray(v, np.float32) for k, v in tensors.items()})
        model.eval()
        a.size, a.embed_dim, a.seed = cfg["img_h"], cfg["embed_dim"], "file " + os.path.basename(a.model)
    else:
        cfg = pagcnet.make_config(img_h=a.size, embed_dim=a.embed_dim)
        model = seeded_init.seeded_model(cfg, a.seed)
    t_init = time.perf_counter() - t0
    nparam = sum(p.numel() for p in model.parameters())
    x = pagcnet.image_to_tensor(synthetic_panorama(a.size))
    times, cpu = [], []
    for _ in range(a.runs):
        t0, c0 = time.perf_counter(), time.process_time()
        out = model(x, stages=False)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # ru_maxrss is KiB on Linux
    d = out["depth"]
    load = os.getloadavg()
    print(f"PAGCNet {a.size}x{2 * a.size}, embed {a.embed_dim}, {nparam:,} parameters, seed {a.seed}, "
          f"torch {torch.__version__}, {a.threads} threads")
    print(f"{'load' if a.model else 'seeded init'} + build: {t_init:.2f} s")
    print("forward runs: " + ", ".join(f"{t:.2f}" for t in times) + " s")
    print(f"median forward: {statistics.median(times):.2f} s "
          f"(CPU time, all threads: median {statistics.median(cpu):.2f} s)")
    print(f"peak RSS: {rss / 2 ** 30:.2f} GiB")
    print(f"depth: finite={bool(torch.isfinite(d).all())} mean={float(d.mean()):.4f} "
          f"std={float(d.std()):.4f}; pose={[round(float(v), 4) for v in out['pose']]}")
    print(f"load average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
          f"(on {os.cpu_count()} cores; other work on the machine inflates the times)")


if __name__ == "__main__":
    main()
