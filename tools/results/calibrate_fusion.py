#!/usr/bin/env python3
"""Calibrates a trained PAGCNet's fusion weight cap w_max on a tuning set and (with --write)
records it in the model file's `pagc.calibration` metadata, which the engine then uses by default.

Fusion (docs/spec/GEOMETRY.md §5.1): D_f = w·D_b + (1−w)·D_p with w = w_max·σ(z_bg)·[z_ir ≤ 0]·valid. The
paper uses w_max = 1; the authors' RGCNet tester divides by its impact factor 2. Which is better
depends on how good a model's D_b is next to its D_p, so it is measured per model, on panoramas that
neither training, validation nor docs/RESULTS.md use (default: pagc-synth seeds 810000–810199).

One `pagc infer --save-raw --fusion-weight-max 1` call over the set gives D_p, D_b, valid and the
uncapped weight w₁; for every w_max on the grid, D_f = w_max·w₁·D_b + (1 − w_max·w₁)·D_p exactly
(w_max does not enter PA-BDR), scored with the metrics of make_results.py. The chosen w_max is the
grid value with the lowest mean per-image D_f RMSE (ties: the larger). Before that, w₁·D_b +
(1 − w₁)·D_p is checked against the engine's D_f file.

With --write, the model file is rewritten with only its header's `pagc.calibration` changed (the
tensor bytes are copied and compared), to a temporary name and then renamed.

Usage (from the repository root; /usr/bin/python3 with numpy and PIL; build first):
    python3 tools/results/calibrate_fusion.py [--model models/pagc-synth128.safetensors]
        [--data build/calibrate/synth] [--seed 810000] [--count 200] [--out build/calibrate] [--write]
"""
import argparse
import datetime
import json
import os
import struct
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_results as mr  # noqa: E402  (its metrics, seed checks, rendering and engine calls)

REPO = mr.REPO
GRID = [round(0.05 * k, 2) for k in range(1, 21)]  # 0.05 … 1.00
METADATA_KEY = "pagc.calibration"


def log(msg):
    print(f"[calibrate_fusion] {msg}", flush=True)


def check_seeds(seed, count):
    """Refuses the training, validation and results seeds (the calibration range itself is the default)."""
    ranges = [r for r in mr.used_seed_ranges() if r != mr.CALIBRATION_SEEDS] + [mr.RESULTS_SEEDS]
    mr.refuse_overlap(seed, count, ranges)


def run_engine(args, model, out, seeds):
    data = mr.resolve(args.data)
    infer_dir = out / "infer"
    links = mr.make_links(out / "links", [(f"{s:08d}", data / f"{s:08d}" / "rgb.png") for s in seeds])
    infer_dir.mkdir(parents=True, exist_ok=True)
    cmd = [mr.resolve(args.pagc), "infer", model, *links, "-o", infer_dir, "--save-raw", "--output-size", "model",
           "--mode", args.mode, "--fusion-weight-max", "1"]
    if args.device:
        cmd += ["--device", args.device]
    mr.run_logged(cmd, out / "infer.log", "pagc infer")
    return infer_dir


def load_set(infer_dir, data, seeds, max_depth):
    """Per image: the GT-masked D_p, D_b (D_p where invalid), w₁ and GT; checks the engine's D_f."""
    recs, worst = [], 0.0
    for s in seeds:
        stem = f"{s:08d}"
        summ_p = infer_dir / f"{stem}.summary.json"
        if not summ_p.exists():
            raise SystemExit(f"{stem}: pagc infer wrote no summary (see {infer_dir.parent / 'infer.log'})")
        summ = json.loads(summ_p.read_text())
        fusion = summ.get("fusion") or {}
        if fusion.get("weight_max") != 1.0 or fusion.get("weight_max_source") != "option":
            raise SystemExit(f"{stem}: summary.json fusion is {fusion}, expected weight_max 1 from the option")
        gt = np.load(data / stem / "depth.npy").astype(np.float64)
        Dp = mr.load_npy(infer_dir / f"{stem}.depth_pred.npy").astype(np.float64)
        Db = mr.load_npy(infer_dir / f"{stem}.background.npy").astype(np.float64)
        Df = mr.load_npy(infer_dir / f"{stem}.depth.npy").astype(np.float64)
        w1 = mr.load_npy(infer_dir / f"{stem}.weight.npy").astype(np.float64)
        if gt.shape != Dp.shape:
            raise SystemExit(f"{stem}: GT {gt.shape} vs prediction {Dp.shape}: the set must be at the model's size")
        diff, ok = mr.fusion_mismatch(w1 * Db + (1 - w1) * Dp, Df)
        worst = max(worst, diff)
        if not ok:
            raise SystemExit(f"{stem}: w·D_b + (1−w)·D_p differs from the engine's D_f by {diff:.3g} m")
        m = np.isfinite(gt) & (gt > 0) & (gt <= max_depth)
        if not m.any():
            raise SystemExit(f"{stem}: no GT depth within (0, {max_depth}] m")
        recs.append({"gt": gt[m], "dp": Dp[m], "db": Db[m], "w1": w1[m]})
    log(f"checked: the engine's D_f equals w₁·D_b + (1 − w₁)·D_p within {worst:.2e} m over {len(recs)} panoramas")
    return recs


def sweep(recs):
    rows = []
    for v in GRID:
        rmse, d1 = [], []
        for r in recs:
            w = v * r["w1"]
            D = w * r["db"] + (1 - w) * r["dp"]
            m = mr.depth_metrics(D, r["gt"])
            rmse.append(m["rmse"])
            d1.append(m["delta1"])
        rows.append({"w_max": v, "rmse": float(np.mean(rmse)), "delta1": float(np.mean(d1))})
    dp = [mr.depth_metrics(r["dp"], r["gt"]) for r in recs]
    return rows, float(np.mean([m["rmse"] for m in dp])), float(np.mean([m["delta1"] for m in dp]))


def choose(rows):
    best = min(r["rmse"] for r in rows)
    return max(r["w_max"] for r in rows if r["rmse"] == best)


def write_calibration(model, calibration):
    """Rewrites the header with pagc.calibration set; tensor bytes unchanged; temp name + rename."""
    blob = model.read_bytes()
    n = struct.unpack("<Q", blob[:8])[0]
    header = json.loads(blob[8:8 + n].decode("utf-8"))
    data = blob[8 + n:]
    meta = dict(header.get("__metadata__") or {})
    meta[METADATA_KEY] = json.dumps(calibration, separators=(",", ":"))
    new = {"__metadata__": meta}
    new.update((k, v) for k, v in header.items() if k != "__metadata__")
    hb = json.dumps(new, separators=(",", ":")).encode("utf-8")
    hb += b" " * ((8 - (8 + len(hb)) % 8) % 8)  # the data stays 8-byte aligned
    tmp = model.with_name(model.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(hb)))
        f.write(hb)
        f.write(data)
    check = tmp.read_bytes()
    m = struct.unpack("<Q", check[:8])[0]
    if check[8 + m:] != data or json.loads(check[8:8 + m])["__metadata__"][METADATA_KEY] != meta[METADATA_KEY]:
        tmp.unlink()
        raise SystemExit(f"{tmp}: the rewritten file does not read back; {model} left as it was")
    os.replace(tmp, model)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    mr.add_set_arguments(ap, "build/calibrate/synth", 810000, 200, "build/calibrate", "tuning set")
    ap.add_argument("--write", action="store_true", help="record the chosen w_max in the model's pagc.calibration")
    args = ap.parse_args()

    model = mr.resolve(args.model)
    if not model.exists():
        raise SystemExit(f"model {model} not found (--model)")
    if not mr.resolve(args.pagc).exists():
        raise SystemExit(f"{args.pagc} not found: build the project first (--pagc)")
    if args.count < 20:
        raise SystemExit("--count must be ≥ 20 (a calibration on fewer panoramas is noise)")
    check_seeds(args.seed, args.count)
    meta = mr.model_metadata(model)
    cfg = meta.get("pagc.config") if isinstance(meta.get("pagc.config"), dict) else {}
    if cfg.get("img_h") and cfg["img_h"] != args.height:
        raise SystemExit(f"the model's input height is {cfg['img_h']}, --height {args.height}: pass --height {cfg['img_h']}")
    out = mr.resolve(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.seed, args.seed + args.count))
    metas = mr.ensure_synth(mr.resolve(args.data), seeds, mr.resolve(args.synth), args.height, args.synth_style,
                            args.synth_camera)

    infer_dir = run_engine(args, model, out, seeds)
    recs = load_set(infer_dir, mr.resolve(args.data), seeds, args.max_depth)
    rows, dp_rmse, dp_d1 = sweep(recs)
    chosen = choose(rows)
    log(f"D_p alone: RMSE {dp_rmse:.4f} m, δ1 {dp_d1:.4f}")
    for r in rows:
        mark = "  <- chosen" if r["w_max"] == chosen else ""
        log(f"w_max {r['w_max']:.2f}: D_f RMSE {r['rmse']:.4f} m, δ1 {r['delta1']:.4f}{mark}")
    generator = metas[seeds[0]].get("generator", "pagc-synth")
    calibration = {
        "fusion_weight_max": chosen,
        "tuning_set": f"{generator} seeds {seeds[0]}-{seeds[-1]} ({2 * args.height}x{args.height}, {args.mode} mode)",
        "criterion": "lowest mean per-image D_f RMSE (GT depth in (0, "
                     f"{args.max_depth:g}] m) over w_max = 0.05..1.00 step 0.05",
        "d_p": {"rmse": round(dp_rmse, 6), "delta1": round(dp_d1, 6)},
        "sweep": [{"w_max": r["w_max"], "rmse": round(r["rmse"], 6), "delta1": round(r["delta1"], 6)} for r in rows],
        "date": datetime.date.today().isoformat(),
        "pagc": mr.git_describe(),
    }
    (out / "calibration.json").write_text(json.dumps(calibration, indent=1) + "\n")
    log(f"wrote {out / 'calibration.json'}")
    if args.write:
        write_calibration(model, calibration)
        log(f"wrote pagc.calibration (fusion_weight_max {chosen}) into {model}")
    else:
        log("not written into the model (--write)")


if __name__ == "__main__":
    main()
