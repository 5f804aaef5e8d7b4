#!/usr/bin/python3
"""Check the project's PyTorch reference against the official-module goldens.

For each folder of /work/shared/golden (or the ones given), loads pagcnet.safetensors
(strict, keys of docs/spec/PAGCNET.md §2), the image and run/*.npy, runs tools/reference/pagcnet.py and
prints the relative L2 (‖ref − golden‖ / ‖golden‖) of every stage. Also checks the
reference-point tables bit for bit and, where there is one, loads pagcnet.pth strictly.
Exit 1 if any stage is above --tol (default 1e-5).
"""
import argparse
import json
import os
import sys

import numpy as np
import torch
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pagcnet  # noqa: E402
import refpoints  # noqa: E402
import safetensors_io  # noqa: E402


def rel_l2(a, b):
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    nb = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / (nb if nb > 0 else 1.0))


def check_folder(folder, tol):
    sd, meta = safetensors_io.load(os.path.join(folder, "pagcnet.safetensors"), with_metadata=True)
    cfg = json.loads(meta["pagc.config"])
    model = pagcnet.PAGCNet(cfg).eval()
    model.load_pagc_state_dict(sd, strict=True)
    ok = True
    # Loading the .pth too, where there is one (it carries num_batches_tracked).
    pth = os.path.join(folder, "pagcnet.pth")
    if os.path.exists(pth):
        m2 = pagcnet.PAGCNet(cfg).eval()
        m2.load_pagc_state_dict(torch.load(pth, map_location="cpu"), strict=True)
        print(f"  pagcnet.pth loads strictly ({len(torch.load(pth, map_location='cpu'))} entries)")
    refs = safetensors_io.load(os.path.join(folder, "pagcnet_refpoints.safetensors"))
    for k, v in refs.items():
        h, w = map(int, k[len("ref_"):].split("x"))
        d = np.abs(refpoints.reference_points(h, w) - v[0]).max()
        print(f"  refpoints {k}: max |diff| {d:.3g}")
        ok &= bool(d == 0)
    img = np.asarray(Image.open(os.path.join(folder, "image.png")).convert("RGB"))
    torch.set_num_threads(2)
    out = model(pagcnet.image_to_tensor(img))
    index = json.load(open(os.path.join(folder, "run", "index.json")))
    worst = 0.0
    rows = []
    for f in index["files"]:
        name = f["name"]
        g = np.load(os.path.join(folder, "run", f["file"]))
        if name not in out:
            print(f"  {name}: MISSING from the reference output")
            ok = False
            continue
        r = out[name].numpy()
        if r.shape != g.shape:
            print(f"  {name}: shape {r.shape} vs golden {g.shape}")
            ok = False
            continue
        e = rel_l2(r, g)
        worst = max(worst, e)
        rows.append((name, e, float(np.abs(r - g).max())))
        ok &= e <= tol
    for name, e, m in rows:
        print(f"  {name:22s} rel L2 {e:.3e}   max|diff| {m:.3e}  {'OK' if e <= tol else 'FAIL'}")
    print(f"  worst rel L2 {worst:.3e} over {len(rows)} stages")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("folders", nargs="*")
    ap.add_argument("--golden-dir", default=os.environ.get(
        "PAGC_SHARED_DIR", os.path.join(os.path.dirname(__file__), "../../../shared")) + "/golden")
    ap.add_argument("--tol", type=float, default=1e-5)
    a = ap.parse_args()
    folders = a.folders or [os.path.join(a.golden_dir, d) for d in sorted(os.listdir(a.golden_dir))
                            if os.path.isdir(os.path.join(a.golden_dir, d))]
    ok = True
    for f in folders:
        print(f"== {f}")
        ok &= check_folder(f, a.tol)
    print("ALL OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
