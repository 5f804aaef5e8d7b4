#!/usr/bin/python3
"""The engine's outputs for a trained model against the PyTorch reference's, image by image.

    /usr/bin/python3 tools/results/engine_vs_torch.py --model models/pagc-synth128.safetensors \
        --infer build/results/synth_infer --data build/results/synth [--count 8]

Reads `pagc infer --save-raw` outputs (<seed>.depth_pred.npy, .prob_bg.npy, .prob_ir.npy,
.layout.json, .summary.json) for panoramas already at the model's input size (pagc-synth at
img_h), runs tools/reference/pagcnet.py on the same rgb.png, and prints the relative L2 of D_p,
σ(z_bg), σ(z_ir), the per-column boundaries and the pose heights. The golden tests do this with
seeded weights; this is the same check on trained (F16) weights, whose activations are the ones
that matter. Exits 1 when any relative L2 is above --tol (default 1e-4).
"""
import argparse
import json
import os
import sys

import numpy as np
import torch
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "reference"))

import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402


def rel_l2(a, b):
    a = np.asarray(a, np.float64).ravel()
    b = np.asarray(b, np.float64).ravel()
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-30))


def load_model(path):
    tensors, meta = safetensors_io.load(path, with_metadata=True)
    cfg = pagcnet.make_config(**json.loads(meta["pagc.config"]))
    m = pagcnet.PAGCNet(cfg)
    m.load_pagc_state_dict({k: np.asarray(v, np.float32) for k, v in tensors.items()})
    return m.eval()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default=os.path.join(ROOT, "models", "pagc-synth128.safetensors"))
    ap.add_argument("--infer", default=os.path.join(ROOT, "build", "results", "synth_infer"))
    ap.add_argument("--data", default=os.path.join(ROOT, "build", "results", "synth"))
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--tol", type=float, default=1e-4)
    args = ap.parse_args()
    torch.set_num_threads(int(os.environ.get("PAGC_TORCH_THREADS", 2)))
    model = load_model(args.model)
    stems = sorted(f[:-len(".depth_pred.npy")] for f in os.listdir(args.infer)
                   if f.endswith(".depth_pred.npy"))[:args.count]
    if not stems:
        raise SystemExit(f"engine_vs_torch: no <stem>.depth_pred.npy in {args.infer}")
    worst = {}
    for stem in stems:
        rgb = np.asarray(Image.open(os.path.join(args.data, stem, "rgb.png")).convert("RGB"))
        with torch.no_grad():
            out = model(pagcnet.image_to_tensor(rgb), stages=False)
        eng = lambda suffix: np.load(os.path.join(args.infer, stem + suffix))  # noqa: E731
        with open(os.path.join(args.infer, stem + ".layout.json")) as f:
            lay = json.load(f)["columns"]
        with open(os.path.join(args.infer, stem + ".summary.json")) as f:
            summ = json.load(f)
        lay_t = out["layout"].numpy()
        row = {
            "D_p": rel_l2(eng(".depth_pred.npy"), out["depth"].numpy()),
            "sigma(z_bg)": rel_l2(eng(".prob_bg.npy"), torch.sigmoid(out["seg_bg"]).numpy()),
            "sigma(z_ir)": rel_l2(eng(".prob_ir.npy"), torch.sigmoid(out["seg_ir"]).numpy()),
            "phi_c, phi_f": rel_l2([lay["phi_ceil_rad"], lay["phi_floor_rad"]], lay_t[1:3]),
            "pose (h_c, h_u)": rel_l2([summ["camera_height_m"]["pose"], summ["ceiling_distance_m"]["pose"]],
                                      out["pose"].numpy()),
        }
        print(stem + ": " + ", ".join(f"{k} {v:.2e}" for k, v in row.items()), flush=True)
        for k, v in row.items():
            worst[k] = max(worst.get(k, 0.0), v)
    print(f"worst over {len(stems)} panoramas: " + ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
    bad = {k: v for k, v in worst.items() if not v <= args.tol}
    if bad:
        print(f"engine_vs_torch: above the tolerance {args.tol:g}: {bad}", file=sys.stderr)
        return 1
    print(f"all within relative L2 {args.tol:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
