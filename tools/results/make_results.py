#!/usr/bin/env python3
"""Issue 7's results: writes docs/RESULTS.md from held-out synthetic panoramas and the real ones.

Everything goes through the engine: one `pagc infer --save-raw` call over the set (D_f, D_p, D_b,
valid, w, sigma(z_bg), sigma(z_ir), layout, camera-height parts) and one `pagc eval` call over the
same set (the engine's own depth, layout and camera-height metrics, docs/spec/GEOMETRY.md section 6).
The headline depth, layout and h_c numbers are pagc eval's; this script computes with numpy only
what eval does not (the Table XII ablation, mask mIoU, the h_pose / h_geo / h_c split, D_b
accuracy) and first checks that its numpy metrics equal eval's per image (it stops, writing no
RESULTS.md, when they do not). See tools/results/README.md.

Usage (from the repository root; needs /usr/bin/python3 with numpy and PIL):
    python3 tools/results/make_results.py [--model models/pagc-synth128.safetensors]
        [--data build/results/synth] [--seed 900000] [--count 300] [--out build/results]
        [--results docs/RESULTS.md] [--mode raw|manhattan] [--real-data ../shared/data] [--reuse]
"""
import argparse
import csv
import datetime
import hashlib
import json
import math
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[2]

# Seeds the training run used (tools/train/config_default.json, docs/TRAINING.md); a results set
# overlapping them is refused. The config's ranges are added when it is readable.
USED_SEED_RANGES = [(100000, 104000, "training"), (800000, 800048, "validation")]

DEPTH_KEYS = ["mae", "abs_rel", "sq_rel", "rmse", "rmse_log10", "log10", "delta1", "delta2", "delta3"]
# pagc eval's CSV names of the PanoFormer-compat columns, in DEPTH_KEYS order (true names, §6.1.3)
COMPAT_KEYS = ["mae", "abs_rel", "sq_rel", "rmse", "rmse_log", "log10", "delta1", "delta2", "delta3"]
CROSS_TOL = 1e-6          # numpy vs pagc eval, per image (relative to max(1, |value|))
FUSION_TOL_ABS = 1e-5     # recomputed D_f vs the engine's (float kernel vs double), as test_cli
FUSION_TOL_REL = 1e-6
TARGET_DELTA1 = 0.80
TARGET_IOU3D = 0.70
TARGET_MIN_IMAGES = 200


class CheckFailed(Exception):
    pass


def fusion_mismatch(recomposed, Df):
    """Max |recomposed − D_f| in metres, and whether it is within FUSION_TOL_ABS + FUSION_TOL_REL·|D_f|."""
    d = np.abs(recomposed - Df.astype(np.float64))
    return float(np.max(d)), bool(np.all(d - FUSION_TOL_REL * np.abs(Df.astype(np.float64)) <= FUSION_TOL_ABS))


def log(msg):
    print(f"[make_results] {msg}", flush=True)


def resolve(p):
    """Paths given on the command line are relative to the working directory; defaults to the repo."""
    return Path(p).expanduser().resolve()


# ------------------------------------------------------------------------------------------------
# Engine calls


def run_logged(cmd, log_path, what):
    log(f"{what}: {shlex.join(str(c) for c in cmd)}")
    log(f"  (output in {log_path})")
    t0 = time.monotonic()
    with open(log_path, "w") as f:
        rc = subprocess.call([str(c) for c in cmd], stdout=f, stderr=subprocess.STDOUT)
    dt = time.monotonic() - t0
    if rc not in (0, 1):  # 1: some images failed, the others are there
        tail = Path(log_path).read_text(errors="replace").splitlines()[-20:]
        raise SystemExit(f"{what} failed with exit code {rc}:\n" + "\n".join(tail))
    log(f"  {what}: exit {rc}, {dt:.1f} s")
    return rc, dt


def sha256_file(p):
    h = hashlib.sha256()
    with open(p, "rb") as f:
        for b in iter(lambda: f.read(1 << 20), b""):
            h.update(b)
    return h.hexdigest()


def stamp_matches(path, stamp):
    try:
        return json.loads(Path(path).read_text()) == stamp
    except (OSError, ValueError):
        return False


def model_metadata(path):
    with open(path, "rb") as f:
        n = int.from_bytes(f.read(8), "little")
        header = json.loads(f.read(n))
    meta = header.get("__metadata__", {}) or {}
    out = {}
    for k in ("pagc.config", "pagc.training", "pagc.calibration"):
        if k in meta:
            try:
                out[k] = json.loads(meta[k])
            except ValueError:
                out[k] = meta[k]
    return out


# ------------------------------------------------------------------------------------------------
# Metrics in numpy (the same formulas as metrics/depth_metrics.cpp)


def depth_metrics(pred, gt, mask=None, min_depth=0.0, max_depth=10.0):
    g = gt.astype(np.float64)
    p = pred.astype(np.float64)
    m = np.isfinite(g) & (g > min_depth) & (g <= max_depth)
    if mask is not None:
        m &= mask
    n = int(m.sum())
    if n == 0:
        return None
    p, g = p[m], g[m]
    e = p - g
    with np.errstate(divide="ignore", invalid="ignore"):
        le = np.log10(p) - np.log10(g)
        ratio = np.maximum(p / g, g / p)
    return {
        "count": n,
        "mae": float(np.mean(np.abs(e))),
        "abs_rel": float(np.mean(np.abs(e) / g)),
        "sq_rel": float(np.mean(e * e / g)),
        "rmse": float(math.sqrt(np.mean(e * e))),
        "rmse_log10": float(math.sqrt(np.mean(le * le))),
        "log10": float(np.mean(np.abs(le))),
        "delta1": float(np.mean(ratio < 1.25)),
        "delta2": float(np.mean(ratio < 1.25 ** 2)),
        "delta3": float(np.mean(ratio < 1.25 ** 3)),
    }


def binary_counts(pred, gt, ignore):
    """TP, FP, FN of class 1 and of class 0 (pred, gt boolean; ignore boolean = left out)."""
    keep = ~ignore
    p, g = pred[keep], gt[keep]
    tp1 = int(np.sum(p & g)); fp1 = int(np.sum(p & ~g)); fn1 = int(np.sum(~p & g))
    tp0 = int(np.sum(~p & ~g)); fp0 = fn1; fn0 = fp1
    return np.array([[tp0, fp0, fn0], [tp1, fp1, fn1]], dtype=np.int64)


def iou_from_counts(c):
    d = c[0] + c[1] + c[2]
    return float(c[0] / d) if d > 0 else float("nan")


def per_image_miou(c):
    vals = [iou_from_counts(c[k]) for k in (0, 1)]
    vals = [v for v in vals if not math.isnan(v)]
    return float(np.mean(vals)) if vals else float("nan")


def mean_of(rows, key):
    v = [r[key] for r in rows if r.get(key) is not None and not (isinstance(r[key], float) and math.isnan(r[key]))]
    return (float(np.mean(v)) if v else float("nan")), len(v)


# ------------------------------------------------------------------------------------------------
# pagc eval output


def read_eval_csv(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append(r)
    return rows


def fnum(s):
    if s is None or s == "":
        return None
    try:
        return float(s)
    except ValueError:
        return None


def parse_eval_stdout(text):
    """The aggregate numbers pagc eval prints (4 decimals), to cross-check the tables."""
    out = {}
    for name, key in (("D_p standard", "dp"), ("D_f standard", "df"), ("D_p PanoFormer-compat", "dp_compat"),
                      ("D_f PanoFormer-compat", "df_compat")):
        m = re.search(r"\|\s*" + re.escape(name) + r"\s*\|\s*(\d+)\s*\|(.*)\|\s*$", text, re.M)
        if m:
            vals = [float(x) for x in m.group(2).split("|")]
            out[key] = dict(zip(DEPTH_KEYS, vals))
            out[key]["images"] = int(m.group(1))
    m = re.search(r"layout \((\d+) images.*?2D IoU ([\d.]+), 3D IoU ([\d.]+), layout RMSE ([\d.]+), d1 ([\d.]+)", text)
    if m:
        out["layout"] = {"images": int(m.group(1)), "iou2d": float(m.group(2)), "iou3d": float(m.group(3)),
                         "rmse": float(m.group(4)), "delta1": float(m.group(5))}
    groups = {}
    for m in re.finditer(r"^\s+(\S+)\s+corners: (\d+) images, 2D IoU ([\d.]+), 3D IoU ([\d.]+)", text, re.M):
        groups[m.group(1)] = {"images": int(m.group(2)), "iou2d": float(m.group(3)), "iou3d": float(m.group(4))}
    out["layout_groups"] = groups
    m = re.search(r"camera height: mean \|h_c - h_gt\| ([\d.]+) m, max ([\d.]+) m over (\d+) images", text)
    if m:
        out["camera"] = {"mae": float(m.group(1)), "max": float(m.group(2)), "images": int(m.group(3))}
    return out


def corner_group(n):  # metrics/layout_metrics.cpp group_of
    if n % 2:
        return "odd"
    if n <= 4:
        return "4"
    if n == 6:
        return "6"
    if n == 8:
        return "8"
    return "10+"


# ------------------------------------------------------------------------------------------------
# Synthetic set


CALIBRATION_SEEDS = (810000, 810200, "fusion calibration (calibrate_fusion.py)")
RESULTS_SEEDS = (900000, 900300, "docs/RESULTS.md test")  # this script's default set


def used_seed_ranges():
    """(first, end, what) of every seed range the project uses for something other than results."""
    ranges = list(USED_SEED_RANGES) + [CALIBRATION_SEEDS]
    for name in ("config_default.json", "config_transfer.json"):
        try:
            d = json.loads((REPO / "tools/train" / name).read_text())["data"]
            ranges.append((d["train_seed"], d["train_seed"] + d["train_count"], f"training ({name})"))
            ranges.append((d["val_seed"], d["val_seed"] + d["val_count"], f"validation ({name})"))
        except (OSError, ValueError, KeyError):
            pass
    return ranges


def refuse_overlap(seed, count, ranges):
    lo, hi = seed, seed + count
    for a, b, what in ranges:
        if lo < b and a < hi:
            raise SystemExit(f"seeds {lo}..{hi - 1} overlap the {what} seeds {a}..{b - 1}: refusing")


def check_seeds(seed, count):
    refuse_overlap(seed, count, used_seed_ranges())


def ensure_synth(data, seeds, synth_bin, height, style="plain", camera="none"):
    missing = [s for s in seeds if not (data / f"{s:08d}" / "meta.json").exists()]
    if missing:
        if not synth_bin.exists():
            raise SystemExit(f"{len(missing)} panoramas missing in {data} and no {synth_bin} to render them "
                             "(build the project first)")
        data.mkdir(parents=True, exist_ok=True)
        runs, start, prev = [], missing[0], missing[0]
        for s in missing[1:] + [None]:
            if s is not None and s == prev + 1:
                prev = s
                continue
            runs.append((start, prev - start + 1))
            if s is not None:
                start = prev = s
        t0 = time.monotonic()
        for a, n in runs:
            cmd = [str(synth_bin), "--out", str(data), "--seed", str(a), "--count", str(n), "--height", str(height),
                   "--style", style, "--camera", camera, "--quiet"]
            log("render: " + shlex.join(cmd))
            subprocess.check_call(cmd)
        log(f"  rendered {len(missing)} panoramas in {time.monotonic() - t0:.1f} s")
    metas = {}
    for s in seeds:
        m = json.loads((data / f"{s:08d}" / "meta.json").read_text())
        if m.get("seed") != s or m.get("height") != height or m.get("width") != 2 * height:
            raise SystemExit(f"{data}/{s:08d}: meta.json says seed {m.get('seed')} size "
                             f"{m.get('width')}x{m.get('height')}, expected seed {s} size {2 * height}x{height}")
        metas[s] = m
    return metas


def make_links(link_dir, items):
    """items: (stem, target path). pagc infer names its outputs after the file's stem."""
    if link_dir.exists():
        shutil.rmtree(link_dir)
    link_dir.mkdir(parents=True)
    paths = []
    for stem, target in items:
        p = link_dir / (stem + target.suffix.lower())
        os.symlink(target.resolve(), p)
        paths.append(p)
    return paths


def load_npy(p):
    return np.load(p).astype(np.float32)


def evaluate_synth(args, model, out, metas, seeds):
    data = resolve(args.data)
    infer_dir = out / "synth_infer"
    stamp = {"model_sha256": sha256_file(model), "mode": args.mode, "seeds": [seeds[0], len(seeds)],
             "data": str(data), "pagc": str(resolve(args.pagc)), "pagc_mtime": os.path.getmtime(resolve(args.pagc))}
    timings = {}

    # 1. pagc infer --save-raw over the whole set (one call: the model loads once).
    if args.reuse and stamp_matches(out / "synth_infer.stamp.json", stamp):
        log(f"reusing {infer_dir} (--reuse, same model, mode, seeds and binary)")
        timings["infer_s"] = json.loads((out / "synth_infer.timing.json").read_text())["infer_s"]
        timings["reused"] = True
    else:
        links = make_links(out / "synth_links", [(f"{s:08d}", data / f"{s:08d}" / "rgb.png") for s in seeds])
        if infer_dir.exists():
            shutil.rmtree(infer_dir)
        # --output-size model: the .npy files are compared with the model-size GT of the set.
        cmd = [resolve(args.pagc), "infer", model, *links, "-o", infer_dir, "--save-raw", "--mode", args.mode,
               "--output-size", "model"]
        if args.device:
            cmd += ["--device", args.device]
        _, timings["infer_s"] = run_logged(cmd, out / "synth_infer.log", "pagc infer")
        (out / "synth_infer.timing.json").write_text(json.dumps({"infer_s": timings["infer_s"]}))
        (out / "synth_infer.stamp.json").write_text(json.dumps(stamp))

    # 2. pagc eval over the same set.
    eval_csv = out / "synth_eval.csv"
    if args.reuse and stamp_matches(out / "synth_eval.stamp.json", stamp):
        log(f"reusing {eval_csv}")
        timings["eval_s"] = json.loads((out / "synth_eval.timing.json").read_text())["eval_s"]
    else:
        lst = out / "synth_eval_list.txt"
        with open(lst, "w") as f:
            f.write("# image depth(metres .npy) layout(HorizonNet corners) camera_height\n")
            for s in seeds:
                d = data / f"{s:08d}"
                f.write(f"{d / 'rgb.png'} {d / 'depth.npy'} {d / 'layout.txt'} "
                        f"camera_height={metas[s]['camera_height_m']!r}\n")
        cmd = [resolve(args.pagc), "eval", model, lst, "--csv", eval_csv, "--mode", args.mode,
               "--max-depth", str(args.max_depth)]
        if args.device:
            cmd += ["--device", args.device]
        _, timings["eval_s"] = run_logged(cmd, out / "synth_eval.log", "pagc eval")
        (out / "synth_eval.timing.json").write_text(json.dumps({"eval_s": timings["eval_s"]}))
        (out / "synth_eval.stamp.json").write_text(json.dumps(stamp))
    eval_text = (out / "synth_eval.log").read_text(errors="replace")
    eval_agg = parse_eval_stdout(eval_text)
    eval_rows = {}
    for r in read_eval_csv(eval_csv):
        m = re.search(r"(\d{8})[/\\]rgb\.png$", r["image"])
        if m:
            eval_rows[int(m.group(1))] = r

    # 3. Per image: load GT + engine outputs, ablation, masks, heights, and the cross-checks.
    rows, failed = [], []
    seg = {"bg": np.zeros((2, 3), np.int64), "ir": np.zeros((2, 3), np.int64)}
    worst = {"metrics": 0.0, "fusion": 0.0, "weight": 0.0, "h_c": 0.0}
    fusion_info = set()  # (w_max, its source) per image: one value expected
    device = None
    gpu_ms = []
    t0 = time.monotonic()
    for s in seeds:
        stem = f"{s:08d}"
        d = data / stem
        er = eval_rows.get(s)
        summ_p = infer_dir / f"{stem}.summary.json"
        if not summ_p.exists() or er is None or er["status"] != "ok":
            failed.append((s, "pagc infer wrote no summary" if not summ_p.exists() else
                           f"pagc eval: {er['error'] if er else 'no row'}"))
            continue
        summ = json.loads(summ_p.read_text())
        device = device or summ.get("device")
        gpu_ms.append(summ.get("timings_ms", {}).get("gpu"))
        lay = json.loads((infer_dir / f"{stem}.layout.json").read_text())
        gt = np.load(d / "depth.npy").astype(np.float32)
        bg_gt = np.array(Image.open(d / "background.png")) > 127
        ir_gt = np.array(Image.open(d / "irregular.png")) > 127
        Df = load_npy(infer_dir / f"{stem}.depth.npy")
        Dp = load_npy(infer_dir / f"{stem}.depth_pred.npy")
        Db = load_npy(infer_dir / f"{stem}.background.npy")
        valid = load_npy(infer_dir / f"{stem}.valid.npy") > 0.5
        w_eng = load_npy(infer_dir / f"{stem}.weight.npy")
        pbg = load_npy(infer_dir / f"{stem}.prob_bg.npy")
        pir = load_npy(infer_dir / f"{stem}.prob_ir.npy")
        if gt.shape != Df.shape:
            raise CheckFailed(f"{stem}: GT {gt.shape} vs prediction {Df.shape}: the set must be at the model's size")

        b_bg = pbg > 0.5
        b_ir = pir > 0.5
        Dp64, Db64 = Dp.astype(np.float64), np.where(valid, Db, 0).astype(np.float64)

        def fuse(w):
            return w * Db64 + (1.0 - w) * Dp64

        # w_max: the model's pagc.calibration (or 1, the paper's); summary.json says which.
        fusion = summ.get("fusion") or {}
        w_max = fusion.get("weight_max")
        if w_max is None or not 0 < w_max <= 1:
            raise CheckFailed(f"{stem}: summary.json has no fusion weight_max in (0, 1]: {fusion}")
        fusion_info.add((w_max, fusion.get("weight_max_source")))
        w_paper = pbg.astype(np.float64) * (~b_ir).astype(np.float64) * valid
        variants = {
            "dp": Dp64,
            "bgrep": np.where(valid, Db64, Dp64),                                           # w = valid
            "fmg_hard": fuse((b_bg & ~b_ir & valid).astype(np.float64)),                     # hard FMG
            "adaptive_paper": fuse(w_paper),                                                 # w_max = 1
            "adaptive": fuse(w_max * w_paper),                                               # = D_f
        }
        # Check: the recomputed adaptive weight and D_f equal the engine's.
        w_rec = w_max * w_paper
        worst["weight"] = max(worst["weight"], float(np.max(np.abs(w_rec - w_eng))))
        diff, ok = fusion_mismatch(variants["adaptive"], Df)
        worst["fusion"] = max(worst["fusion"], diff)
        if not ok:
            raise CheckFailed(f"{stem}: w·D_b + (1−w)·D_p with w = {w_max}·σ(z_bg)·(1−[σ(z_ir)>0.5])·valid differs from the "
                              f"engine's D_f by up to {np.max(np.abs(variants['adaptive'] - Df)):.3g} m")

        row = {"seed": s, "room_type": metas[s].get("room_type"), "gt_corners": metas[s].get("corners")}
        for name, D in variants.items():
            m = depth_metrics(D, gt, max_depth=args.max_depth)
            for k in ("mae", "abs_rel", "rmse", "delta1", "delta2", "delta3", "rmse_log10"):
                row[f"{name}_{k}"] = m[k] if m else float("nan")
            row[f"{name}_count"] = m["count"] if m else 0
        # The engine's D_f itself through numpy (the cross-check is on the engine's file).
        m_dp = depth_metrics(Dp, gt, max_depth=args.max_depth)
        m_df = depth_metrics(Df, gt, max_depth=args.max_depth)
        for tag, m in (("dp", m_dp), ("df", m_df)):
            for k in DEPTH_KEYS:
                ev = fnum(er[f"{tag}_{k}"])
                diff = abs(m[k] - ev) / max(1.0, abs(ev))
                worst["metrics"] = max(worst["metrics"], diff)
                if not diff <= CROSS_TOL:
                    raise CheckFailed(f"{stem}: numpy {tag} {k} = {m[k]!r} but pagc eval says {ev!r}")
            if int(er["valid_pixels"]) != m_dp["count"]:
                raise CheckFailed(f"{stem}: mask has {m_dp['count']} pixels, pagc eval {er['valid_pixels']}")
        for k, ck in zip(DEPTH_KEYS, COMPAT_KEYS):
            for tag in ("dp", "df"):
                row[f"eval_{tag}_{k}"] = fnum(er[f"{tag}_{k}"])
                row[f"eval_{tag}_compat_{k}"] = fnum(er[f"{tag}_compat_{ck}"])

        # D_b on regular background (Tab. VII): bg_gt ∧ ¬ir_gt ∧ valid; beside it D_p on the same
        # pixels, and D_b with the GT camera height: D_b·h_GT/h_c, exact under the κ ceiling
        # (docs/spec/GEOMETRY.md §3.2, D_b is linear in h_c), so it shows what the camera-height error costs.
        regular = bg_gt & ~ir_gt & valid
        h_c, h_gt = summ["camera_height_m"].get("value"), float(metas[s]["camera_height_m"])
        scalable = h_c is not None and (summ.get("ceiling_distance_m") or {}).get("source") == "kappa"
        for tag, D in (("db", Db), ("dp_regular", Dp), ("db_gt_height", Db * (h_gt / h_c) if scalable else None)):
            m = depth_metrics(D, gt, mask=regular, max_depth=args.max_depth) if D is not None else None
            for k in ("mae", "abs_rel", "rmse", "delta1"):
                row[f"{tag}_{k}"] = m[k] if m else float("nan")
            row[f"{tag}_count"] = m["count"] if m else 0
        row["valid_fraction"] = float(valid.mean())

        # Masks (docs/spec/GEOMETRY.md 6.3): binarised at σ > 0.5; ignore: GT depth invalid (none in pagc-synth).
        ignore = ~(np.isfinite(gt) & (gt > 0))
        for name, pred, g in (("bg", b_bg, bg_gt), ("ir", b_ir, ir_gt)):
            c = binary_counts(pred, g, ignore)
            seg[name] += c
            row[f"{name}_iou1"] = iou_from_counts(c[1])
            row[f"{name}_iou0"] = iou_from_counts(c[0])
            row[f"{name}_miou"] = per_image_miou(c)

        # Layout (pagc eval: decoded corners vs layout.txt) and camera height (summary.json parts).
        for k in ("iou2d", "iou3d", "rmse", "delta1"):
            row[f"layout_{k}"] = fnum(er[f"layout_{k}"])
        dec = lay.get("decode", {})
        row["layout_dt_valid"] = bool(dec.get("valid"))
        row["layout_dt_corners"] = len(dec.get("corners", []) or [])
        ch = summ["camera_height_m"]
        h_gt = float(metas[s]["camera_height_m"])
        row["h_gt"] = h_gt
        row["h_pose"] = ch.get("pose")
        row["h_geo"] = ch.get("geometry")
        row["h_c"] = ch.get("value")
        row["h_source"] = ch.get("source")
        row["h_valid_columns"] = ch.get("valid_columns")
        for k in ("h_pose", "h_geo", "h_c"):
            row[f"{k}_abs_err"] = abs(row[k] - h_gt) if row[k] is not None else None
        ev_h = fnum(er["camera_height"])
        if row["h_c"] is not None and ev_h is not None:
            dh = abs(row["h_c"] - ev_h)
            worst["h_c"] = max(worst["h_c"], dh)
            if dh > 1e-6:
                raise CheckFailed(f"{stem}: summary.json h_c {row['h_c']} vs pagc eval {ev_h}")
        if ev_h is not None and fnum(er["camera_height_gt"]) is not None and abs(fnum(er["camera_height_gt"]) - h_gt) > 1e-9:
            raise CheckFailed(f"{stem}: eval's GT camera height {er['camera_height_gt']} vs meta.json {h_gt}")
        rows.append(row)
    timings["numpy_s"] = time.monotonic() - t0
    if not rows:
        raise SystemExit("no panorama was evaluated")

    # Aggregates must equal what pagc eval printed (to its 4 decimals).
    agg_checks = []
    if failed:
        log(f"{len(failed)} panoramas failed and are left out: the check of the means against pagc eval's "
            "printed table is skipped (its means are over the entries it evaluated)")
        agg_checks.append(float("nan"))
    else:
        for tag in ("dp", "df", "dp_compat", "df_compat"):
            if tag not in eval_agg:
                raise CheckFailed(f"pagc eval printed no '{tag}' row")
            for k in DEPTH_KEYS:
                mine, _ = mean_of(rows, f"eval_{tag}_{k}")
                agg_checks.append(abs(mine - eval_agg[tag][k]))
                if abs(mine - eval_agg[tag][k]) > 5.01e-5:
                    raise CheckFailed(f"mean {tag} {k} {mine:.6f} vs pagc eval's table {eval_agg[tag][k]}")
        for k in ("iou2d", "iou3d", "rmse", "delta1"):
            mine, _ = mean_of(rows, f"layout_{k}")
            agg_checks.append(abs(mine - eval_agg["layout"][k]))
            if abs(mine - eval_agg["layout"][k]) > 5.01e-5:
                raise CheckFailed(f"mean layout {k} {mine:.6f} vs pagc eval's {eval_agg['layout'][k]}")
        for g, v in eval_agg["layout_groups"].items():
            mine, n = mean_of([r for r in rows if corner_group(int(r["gt_corners"])) == g], "layout_iou3d")
            agg_checks.append(abs(mine - v["iou3d"]))
            if n != v["images"] or abs(mine - v["iou3d"]) > 5.01e-5:
                raise CheckFailed(f"layout group {g}: {n} images 3D IoU {mine:.6f} vs pagc eval's {v}")
        mine, _ = mean_of(rows, "h_c_abs_err")
        agg_checks.append(abs(mine - eval_agg["camera"]["mae"]))
        if abs(mine - eval_agg["camera"]["mae"]) > 5.01e-5:
            raise CheckFailed(f"h_c MAE {mine:.6f} vs pagc eval's {eval_agg['camera']['mae']}")
    worst["aggregates_vs_eval_table"] = max(agg_checks)
    log("cross-checks passed over %d panoramas: numpy depth metrics vs pagc eval per image max rel diff %.2e "
        "(tolerance %.0e); recomputed D_f vs engine max |diff| %.2e m; recomputed w vs engine max %.2e; "
        "h_c summary vs eval max %.2e m; means vs eval's printed table max %.2e (4-decimal rounding)"
        % (len(rows), worst["metrics"], CROSS_TOL, worst["fusion"], worst["weight"], worst["h_c"],
           worst["aggregates_vs_eval_table"]))
    gpu = [g for g in gpu_ms if g is not None]
    timings["gpu_ms_median"] = float(np.median(gpu)) if gpu else float("nan")
    if len(fusion_info) != 1:
        raise CheckFailed(f"the fusion weight max differs between images: {sorted(fusion_info)}")
    return {"rows": rows, "failed": failed, "seg": seg, "worst": worst, "eval_agg": eval_agg,
            "timings": timings, "device": device, "fusion": next(iter(fusion_info))}


# ------------------------------------------------------------------------------------------------
# Real panoramas (../shared/data)


def zind_heights(folder):
    j = json.loads((folder / "zind_data.json").read_text())
    mpc = j["scale_meters_per_coordinate"]
    out = {}
    for floor, rooms in j["merger"].items():
        for _, parts in rooms.items():
            for _, panos in parts.items():
                for key, p in panos.items():
                    v = p.get("layout_raw", {}).get("vertices", [])
                    yaw = [math.degrees(math.atan2(v[(i + 1) % len(v)][1] - v[i][1],
                                                   v[(i + 1) % len(v)][0] - v[i][0])) % 90 for i in range(len(v))]
                    yaw = [min(a, 90 - a) for a in yaw]
                    out[p["image_path"]] = (key, p["camera_height"] * p["floor_plan_transformation"]["scale"] * mpc[floor],
                                            max(yaw) if yaw else None)
    return out


def evaluate_real(args, model, out):
    root = resolve(args.real_data)
    if not root.is_dir():
        log(f"real data: {root} absent, skipped")
        return {"skipped": f"{args.real_data} absent"}
    entries, notes = [], []
    zind = root / "zind_sample_tour_000"
    if (zind / "zind_data.json").exists():
        heights = zind_heights(zind)
        for img in sorted((zind / "panos").glob("*.jpg")):
            rel = f"panos/{img.name}"
            if rel in heights:
                key, h, yaw = heights[rel]
                entries.append({"name": f"zind_{key}", "dataset": "ZInD", "image": img, "h_gt": h, "layout": None,
                                "wall_yaw_deg": yaw})
            else:
                notes.append(f"ZInD {img.name}: not in zind_data.json, skipped")
    else:
        notes.append("ZInD sample tour absent")
    for d in sorted(root.glob("mp3d_*")):
        rgb, cor = d / "rgb.png", d / "layout_gt_cor.txt"
        if not rgb.exists():
            notes.append(f"{d.name}: no RGB panorama (depth and layout only), skipped")
            continue
        if not cor.exists():
            notes.append(f"{d.name}: no layout_gt_cor.txt, skipped")
            continue
        ncor = sum(1 for line in cor.read_text().splitlines() if line.strip()) // 2
        entries.append({"name": d.name, "dataset": "Matterport3D (MatterportLayout)", "image": rgb, "h_gt": None,
                        "layout": cor, "gt_corners": ncor})
    for n in notes:
        log("real data: " + n)
    if not entries:
        return {"skipped": "no usable real panorama", "notes": notes}

    rdir = out / "real"
    rdir.mkdir(parents=True, exist_ok=True)
    links = make_links(rdir / "links", [(e["name"], e["image"]) for e in entries])
    infer_dir = rdir / "infer"
    stamp = {"model_sha256": sha256_file(model), "mode": args.mode, "names": [e["name"] for e in entries],
             "pagc": str(resolve(args.pagc)), "pagc_mtime": os.path.getmtime(resolve(args.pagc))}
    if args.reuse and stamp_matches(rdir / "stamp.json", stamp):
        log(f"reusing {rdir}")
    else:
        if infer_dir.exists():
            shutil.rmtree(infer_dir)
        cmd = [resolve(args.pagc), "infer", model, *links, "-o", infer_dir, "--mode", args.mode, "--output-size", "model"]
        if args.device:
            cmd += ["--device", args.device]
        run_logged(cmd, rdir / "infer.log", "pagc infer (real)")
        # pagc eval needs a GT depth per line; these panoramas have none, so an all-invalid map (NaN)
        # leaves the depth metrics empty and only layout / camera height are scored.
        nan_depth = rdir / "no_depth.npy"
        np.save(nan_depth, np.full((8, 16), np.nan, np.float32))
        lst = rdir / "eval_list.txt"
        with open(lst, "w") as f:
            f.write("# real panoramas: no GT depth (all-NaN placeholder); layout and/or camera height\n")
            for e in entries:
                line = f"{e['image']} {nan_depth}"
                if e["layout"]:
                    line += f" {e['layout']}"
                if e["h_gt"] is not None:
                    line += f" camera_height={e['h_gt']!r}"
                f.write(line + "\n")
        cmd = [resolve(args.pagc), "eval", model, lst, "--csv", rdir / "eval.csv", "--mode", args.mode]
        if args.device:
            cmd += ["--device", args.device]
        run_logged(cmd, rdir / "eval.log", "pagc eval (real)")
        (rdir / "stamp.json").write_text(json.dumps(stamp))
    ev = read_eval_csv(rdir / "eval.csv")
    by_image = {str(Path(r["image"]).resolve()): r for r in ev}
    for e in entries:
        r = by_image.get(str(e["image"].resolve()))
        e["eval_ok"] = bool(r and r["status"] == "ok")
        e["error"] = (r or {}).get("error", "no eval row")
        link = rdir / "links" / (e["name"] + e["image"].suffix.lower())
        sp = infer_dir / f"{link.stem}.summary.json"
        if sp.exists():
            s = json.loads(sp.read_text())
            ch = s["camera_height_m"]
            e.update(h_pose=ch.get("pose"), h_geo=ch.get("geometry"), h_c=ch.get("value"),
                     h_valid_columns=ch.get("valid_columns"), image_size=f"{s['image']['width']}x{s['image']['height']}")
        if r and e["eval_ok"]:
            e["iou2d"] = fnum(r["layout_iou2d"])
            e["iou3d"] = fnum(r["layout_iou3d"])
            e["eval_h_c"] = fnum(r["camera_height"])
            if e.get("h_c") is not None and e["eval_h_c"] is not None and abs(e["h_c"] - e["eval_h_c"]) > 1e-6:
                raise CheckFailed(f"real {e['name']}: infer h_c {e['h_c']} vs eval {e['eval_h_c']}")
    return {"entries": entries, "notes": notes}


# ------------------------------------------------------------------------------------------------
# RESULTS.md


def f4(v, nd=4):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{nd}f}"


def machine_line(device):
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    dev = (device or "?").split("|")[0].strip()
    return f"{platform.node()}: {cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}; " \
           f"Vulkan device {dev}"


def git_describe():
    try:
        rev = subprocess.check_output(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], text=True).strip()
        dirty = subprocess.check_output(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                                        text=True).strip()
        return rev + (" (work tree has uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def write_results(args, model, meta, synth, real, out, argv, wall_s):
    rows = synth["rows"]
    N = len(rows)
    seeds = [r["seed"] for r in rows]
    train = meta.get("pagc.training", {})
    L = []
    A = L.append
    A("# Results (issue 7): PAGCNet through the pagc engine")
    A("")
    A("Written by `tools/results/make_results.py`; do not edit by hand (rerun the command below).")
    A("")
    A(f"- **Command**: `{argv}`")
    A(f"- **Date**: {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}; "
      f"commit {git_describe()}")
    A(f"- **Machine**: {machine_line(synth['device'])}")
    tr = ", ".join(f"{k} {v}" for k, v in train.items() if k in ("steps", "minutes", "device", "train_samples", "final"))
    A(f"- **Model**: `{shown_path(model)}` "
      f"(sha256 {sha256_file(model)[:16]}); pagc.training: {tr or 'none'}")
    if "val" in train:
        A(f"  - its training-time validation losses: `{json.dumps(train['val'])}`")
    if "pagc.config" in meta:
        A(f"  - pagc.config: `{json.dumps(meta['pagc.config'], separators=(',', ':'))}`")
    gen = synth.get("generator", "?")
    A(f"- **Synthetic test set**: {N} panoramas rendered by `pagc-synth` ({gen}) at "
      f"{2 * args.height}×{args.height}, seeds {min(seeds)}–{max(seeds)} (held out: training used 100000–103999, "
      f"validation 800000–800047, the fusion calibration 810000–810199); data `{shown_path(resolve(args.data))}`; fusion mode `{args.mode}`"
      + (f"; **{len(synth['failed'])} failed and are left out**: {synth['failed'][:5]}" if synth["failed"] else ""))
    t = synth["timings"]
    A(f"- **Time**: pagc infer {t['infer_s']:.0f} s and pagc eval {t['eval_s']:.0f} s for {N} panoramas "
      f"(each includes model load and pipeline compilation; median network time {t['gpu_ms_median']:.0f} ms per "
      f"image), numpy {t['numpy_s']:.0f} s, whole script {wall_s:.0f} s"
      + (" (engine outputs reused from an earlier run with --reuse; its engine times)" if t.get("reused") else ""))
    A("")

    # Targets.
    e = synth["eval_agg"]
    df_d1, _ = mean_of(rows, "eval_df_delta1")
    df_rmse, _ = mean_of(rows, "eval_df_rmse")
    dp_rmse, _ = mean_of(rows, "eval_dp_rmse")
    iou3d, n_lay = mean_of(rows, "layout_iou3d")
    yes = lambda b: "**met**" if b else "**not met**"
    A("## Targets")
    A("")
    A("| target | value | |")
    A("|---|---|---|")
    A(f"| ≥ {TARGET_MIN_IMAGES} held-out synthetic panoramas | {N} | {yes(N >= TARGET_MIN_IMAGES)} |")
    A(f"| D_f δ1 ≥ {TARGET_DELTA1:.2f} | {f4(df_d1)} | {yes(df_d1 >= TARGET_DELTA1)} |")
    A(f"| D_f RMSE < D_p RMSE | {f4(df_rmse)} m vs {f4(dp_rmse)} m | {yes(df_rmse < dp_rmse)} |")
    A(f"| layout 3D IoU ≥ {TARGET_IOU3D:.2f} | {f4(iou3d)} | {yes(iou3d >= TARGET_IOU3D)} |")
    A("")
    w_max, w_src = synth["fusion"]
    if w_max != 1:
        paper_rmse, _ = mean_of(rows, "adaptive_paper_rmse")
        paper_d1, _ = mean_of(rows, "adaptive_paper_delta1")
        A(f"D_f is fused with w_max = {w_max:g} ({fusion_source_text(w_src, meta)}). With the paper's w_max = 1 "
          f"(ablation row 4) D_f RMSE would be {f4(paper_rmse)} m and δ1 {f4(paper_d1)}.")
        A("")

    # Depth.
    A("## Depth (pagc eval, docs/spec/GEOMETRY.md §6.1)")
    A("")
    A(f"Standard metrics per image on M = finite(gt) ∧ 0 < gt ≤ {args.max_depth:g} m, averaged over images "
      "(§6.1.1; MRE = AbsRel = mean |p−g|/g, MAE and RMSE in metres, δ_t = mean[max(p/g, g/p) < 1.25^t]). "
      "PanoFormer-compat (§6.1.3, what the authors' code computes: masked pixels count as (0.1, 0.1), "
      "both maps clamped to [0.1, 16]) in its true names. Numbers from `pagc eval`'s CSV.")
    A("")
    A("| depth | MAE | MRE (AbsRel) | SqRel | RMSE | RMSElog10 | δ1 | δ2 | δ3 |")
    A("|---|---|---|---|---|---|---|---|---|")
    for tag, name in (("dp", "D_p (network)"), ("df", "D_f (fused)"), ("dp_compat", "D_p, PanoFormer-compat"),
                      ("df_compat", "D_f, PanoFormer-compat")):
        keys = ["mae", "abs_rel", "sq_rel", "rmse", "rmse_log10", "delta1", "delta2", "delta3"]
        vals = [mean_of(rows, f"eval_{tag}_{k}")[0] for k in keys]
        A(f"| {name} | " + " | ".join(f4(v) for v in vals) + " |")
    A("")

    # Ablation.
    A("## Ablation (paper Table XII), from the `--save-raw` arrays")
    A("")
    A("Every row from the same inference: D_p, D_b (PA-BDR background depth), valid (D_b defined), "
      "σ(z_bg), σ(z_ir). Fusion D = w·D_b + (1−w)·D_p (docs/spec/GEOMETRY.md §5.1, eq. 5); masks binarised at σ > 0.5. "
      "Row 5 recomputed from the arrays equals the engine's D_f (checked per pixel, below); the "
      "definitions follow docs/spec/GEOMETRY.md §5.1 (w uses the complement of the irregular mask).")
    A("")
    A(f"The engine fuses with w_max = {w_max:g} ({fusion_source_text(w_src, meta)}); row 4 is the paper's "
      "w_max = 1, row 5 the engine's D_f." if w_max != 1 else
      "The engine fuses with w_max = 1, the paper's (rows 4 and 5 are the same).")
    A("")
    A("| # | variant | w | MAE | MRE | RMSE | δ1 | δ2 | δ3 |")
    A("|---|---|---|---|---|---|---|---|---|")
    abl = [("dp", "D_p alone", "0"),
           ("bgrep", "background replacement, no masks", "valid"),
           ("fmg_hard", "with FMG (hard masks)", "[σ(z_bg)>0.5]·(1−[σ(z_ir)>0.5])·valid"),
           ("adaptive_paper", "adaptive fusion, the paper's w_max = 1", "σ(z_bg)·(1−[σ(z_ir)>0.5])·valid"),
           ("adaptive", f"adaptive fusion, w_max = {w_max:g} (= engine D_f)",
            f"{w_max:g}·σ(z_bg)·(1−[σ(z_ir)>0.5])·valid")]
    for i, (k, name, w) in enumerate(abl, 1):
        vals = [mean_of(rows, f"{k}_{m}")[0] for m in ("mae", "abs_rel", "rmse", "delta1", "delta2", "delta3")]
        A(f"| {i} | {name} | {w} | " + " | ".join(f4(v) for v in vals) + " |")
    vf, _ = mean_of(rows, "valid_fraction")
    A("")
    A(f"D_b is defined on {100 * vf:.1f} % of the pixels on average. Background depth alone (Table VII's "
      "measure, §6.1.2: D_b vs GT on GT background ∧ ¬GT irregular ∧ valid):")
    A("")
    A("| on regular background | images | MAE | MRE | RMSE | δ1 |")
    A("|---|---|---|---|---|---|")
    for tag, name in (("db", "D_b"), ("dp_regular", "D_p, same pixels"),
                      ("db_gt_height", "D_b with the GT camera height (D_b·h_GT/h_c)")):
        v = [mean_of(rows, f"{tag}_{m}") for m in ("mae", "abs_rel", "rmse", "delta1")]
        A(f"| {name} | {v[0][1]} | " + " | ".join(f4(x[0]) for x in v) + " |")
    A("")
    A("The last row rescales D_b, which is exactly linear in h_c under the default κ ceiling "
      "(docs/spec/GEOMETRY.md §3.2); it is what the camera-height error costs the background depth.")
    A("")

    # Layout.
    A("## Layout (pagc eval, docs/spec/GEOMETRY.md §6.2)")
    A("")
    A("HorizonNet `eval_general` semantics: the engine's decoded corners (Manhattan post-processing of the "
      "layout head; the same in both fusion modes) vs the GT `layout.txt`, floor polygons at an assumed "
      "1.6 m camera, exact polygon intersection, per image then averaged; an invalid decoded polygon scores 0. "
      "Layout RMSE/δ1: layout depth of dt vs gt at the 1.6 m convention.")
    A("")
    A("| GT corners | images | 2D IoU | 3D IoU | layout RMSE | layout δ1 |")
    A("|---|---|---|---|---|---|")
    groups = {}
    for r in rows:
        groups.setdefault(corner_group(int(r["gt_corners"])), []).append(r)
    for gname in ("4", "6", "8", "10+", "odd"):
        if gname in groups:
            g = groups[gname]
            A(f"| {gname} | {len(g)} | " + " | ".join(f4(mean_of(g, f"layout_{k}")[0])
                                                      for k in ("iou2d", "iou3d", "rmse", "delta1")) + " |")
    A(f"| **all** | {n_lay} | " + " | ".join(f4(mean_of(rows, f"layout_{k}")[0])
                                             for k in ("iou2d", "iou3d", "rmse", "delta1")) + " |")
    nd_inv = sum(1 for r in rows if not r["layout_dt_valid"])
    A("")
    A(f"Decoded layout invalid (scored 0) on {nd_inv} of {N} panoramas.")
    A("")

    # Camera height.
    A("## Camera height (paper Table VI, docs/spec/GEOMETRY.md §3.1, §6.1.4)")
    A("")
    A("Mean |h − h_GT| in metres against `meta.json` `camera_height_m`. h_pose = ĥ_c (pose decoder), "
      "h_geo = mean over valid columns of D_p·sin φ at the first pixel below the floor boundary (§3.1 E1; defined "
      "when ≥ 16 columns are valid, i.e. wall pixel on the horizon and floor pixel below, both background and "
      "not irregular), h_c = ½(h_pose + h_geo), or h_pose where h_geo is undefined. (Table VI's labels swap "
      "ĥ and h̃; these are the text's meanings.) Values from each image's `summary.json`; the h_c column "
      "equals pagc eval's camera-height error.")
    A("")
    n_geo = sum(1 for r in rows if r["h_geo"] is not None)
    geo_rows = [r for r in rows if r["h_geo"] is not None]
    A("| estimate | all images (N) | MAE | images with h_geo defined | MAE on those |")
    A("|---|---|---|---|---|")
    for k, name in (("h_pose", "h_pose (ĥ_c, pose decoder)"), ("h_geo", "h_geo (geometric)"), ("h_c", "h_c (fused)")):
        m_all, n_all = mean_of(rows, f"{k}_abs_err")
        m_geo, _ = mean_of(geo_rows, f"{k}_abs_err")
        A(f"| {name} | {n_all} | {f4(m_all)} | {n_geo} | {f4(m_geo)} |")
    A("")
    A(f"h_geo was defined on {n_geo} of {N} panoramas (median valid columns "
      f"{int(np.median([r['h_valid_columns'] or 0 for r in rows]))} of {2 * args.height}).")
    A("")

    # Masks.
    A("## Region masks (docs/spec/GEOMETRY.md §6.3)")
    A("")
    A("Prediction σ > 0.5 vs the GT mask (`background.png`, `irregular.png`: 255 = mask), over all pixels "
      "with valid GT depth (all of them in pagc-synth). IoU_1 = the mask class, IoU_0 = its complement, "
      "mIoU = ½(IoU_0 + IoU_1). Main number: TP/FP/FN accumulated over the whole set (docs/spec/GEOMETRY.md's "
      "default); also the mean of per-image mIoUs (a class absent from both prediction and GT of an image "
      "left out of that image).")
    A("")
    A("| mask | IoU (mask) | IoU (not mask) | mIoU (set) | mIoU (per-image mean) |")
    A("|---|---|---|---|---|")
    for k, name in (("bg", "background (wall/floor/ceiling)"), ("ir", "irregular (outside the layout)")):
        c = synth["seg"][k]
        i1, i0 = iou_from_counts(c[1]), iou_from_counts(c[0])
        A(f"| {name} | {f4(i1)} | {f4(i0)} | {f4(0.5 * (i0 + i1))} | {f4(mean_of(rows, f'{k}_miou')[0])} |")
    A("")

    # Checks.
    w = synth["worst"]
    A("## Checks made by the script")
    A("")
    A(f"- numpy's standard depth metrics of the engine's D_p and D_f files equal pagc eval's per image: "
      f"max relative difference {w['metrics']:.1e} (tolerance {CROSS_TOL:.0e}; pagc eval runs the network "
      "again, so this also shows the two runs agree); its means equal eval's printed table to within its 4 "
      f"decimals (max {w['aggregates_vs_eval_table']:.1e}).")
    A(f"- adaptive fusion recomputed from the arrays vs the engine's D_f: max |diff| {w['fusion']:.1e} m "
      f"(tolerance {FUSION_TOL_ABS:.0e} m + {FUSION_TOL_REL:.0e} relative); recomputed w vs `.weight.npy`: "
      f"max {w['weight']:.1e}.")
    A(f"- h_c in `summary.json` vs pagc eval's: max |diff| {w['h_c']:.1e} m.")
    A("")

    # Real data: tools/results/real_panoramas.py writes its own marked section (kept below).
    A("## Real panoramas")
    A("")
    A("The real-photo validation set is scored by `tools/results/real_panoramas.py` (pagc eval, with a fixed-box "
      "and a constant-height baseline) in the section \"Real panoramas (issue 17)\" at the end, which this "
      f"script keeps as it is. This run's own pass over them (camera height, Matterport IoU) is in "
      f"`{shown_path(out)}/real_per_image.csv`.")
    A("")
    A("## Files")
    A("")
    A(f"Per-image CSV (not committed): `{shown_path(out / 'per_image.csv')}` (one row per panorama: every "
      f"variant's metrics, layout, heights, mask IoUs); engine outputs and logs in `{shown_path(out)}/` "
      "(`synth_infer/`, `synth_eval.csv`, `synth_eval.log`, `real/`).")
    text = "\n".join(L) + "\n"
    res = resolve(args.results)
    begin, end = "<!-- real-panoramas:begin", "<!-- real-panoramas:end -->"
    old = res.read_text() if res.exists() else ""
    if begin in old and end in old:  # real_panoramas.py's section survives a rerun
        text += "\n" + old[old.index(begin):old.index(end) + len(end)] + "\n"
    res.parent.mkdir(parents=True, exist_ok=True)
    tmp = res.with_suffix(res.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, res)
    log(f"wrote {res}")


def fusion_source_text(source, meta):
    """Where the engine's w_max came from, for the report."""
    if source == "model":
        cal = meta.get("pagc.calibration") if isinstance(meta.get("pagc.calibration"), dict) else {}
        return ("the model's `pagc.calibration`, chosen by `tools/results/calibrate_fusion.py` on "
                f"{cal.get('tuning_set', 'its tuning set')}: {cal.get('criterion', '?')}")
    return "`--fusion-weight-max`" if source == "option" else "the default"


def shown_path(p):
    """A path as the report shows it: relative to the repository when inside it."""
    p = Path(p).resolve()
    try:
        return str(p.relative_to(REPO))
    except ValueError:
        return str(p)


def write_csv(path, rows):
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=keys)
        wr.writeheader()
        for r in rows:
            wr.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})


def add_set_arguments(ap, data, seed, count, out, what):
    """The options make_results and calibrate_fusion share: model, panorama set, engine binaries."""
    ap.add_argument("--model", default=str(REPO / "models/pagc-synth128.safetensors"), help="PAGCNet .safetensors")
    ap.add_argument("--data", default=str(REPO / data),
                    help=f"{what} (DIR/<seed 8 digits>/); panoramas missing there are rendered")
    ap.add_argument("--seed", type=int, default=seed, help="first seed")
    ap.add_argument("--count", type=int, default=count, help="number of panoramas")
    ap.add_argument("--height", type=int, default=128, help="panorama height (the model's input height)")
    ap.add_argument("--out", default=str(REPO / out), help="work folder (engine outputs, logs)")
    ap.add_argument("--mode", default="raw", choices=["raw", "manhattan"], help="pagc fusion mode")
    ap.add_argument("--max-depth", type=float, default=10.0, help="GT depth mask upper bound (pagc eval's default)")
    ap.add_argument("--pagc", default=str(REPO / "build/bin/pagc"))
    ap.add_argument("--synth", default=str(REPO / "build/bin/pagc-synth"))
    # The committed model was trained and measured on plain rooms without the simulated camera.
    ap.add_argument("--synth-style", default="plain", choices=["plain", "realistic"], help="pagc-synth --style")
    ap.add_argument("--synth-camera", default="none", choices=["none", "phone"], help="pagc-synth --camera")
    ap.add_argument("--device", default="", help="pagc --device (default: $PAGC_DEVICE, else the best)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_set_arguments(ap, "build/results/synth", RESULTS_SEEDS[0], RESULTS_SEEDS[1] - RESULTS_SEEDS[0], "build/results",
                      "synthetic test set")
    ap.add_argument("--results", default=str(REPO / "docs/RESULTS.md"), help="Markdown report to write")
    ap.add_argument("--real-data", default=str(REPO.parent / "shared/data"), help="real panoramas (skipped if absent)")
    ap.add_argument("--no-real", action="store_true", help="skip the real panoramas")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse engine outputs in --out made with the same model, mode, seeds and pagc binary")
    args = ap.parse_args()
    t_start = time.monotonic()

    model = resolve(args.model)
    if not model.exists():
        raise SystemExit(f"model {model} not found (--model)")
    if not resolve(args.pagc).exists():
        raise SystemExit(f"{args.pagc} not found: build the project first (--pagc)")
    if args.count < 1:
        raise SystemExit("--count must be ≥ 1")
    meta = model_metadata(model)
    cfg_h = (meta.get("pagc.config") or {}).get("img_h") if isinstance(meta.get("pagc.config"), dict) else None
    if cfg_h and cfg_h != args.height:
        raise SystemExit(f"the model's input height is {cfg_h}, --height {args.height}: pass --height {cfg_h}")
    check_seeds(args.seed, args.count)
    out = resolve(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.seed, args.seed + args.count))
    metas = ensure_synth(resolve(args.data), seeds, resolve(args.synth), args.height, args.synth_style,
                         args.synth_camera)

    try:
        synth = evaluate_synth(args, model, out, metas, seeds)
        synth["generator"] = metas[seeds[0]].get("generator", "?")
        real = {"skipped": "--no-real"} if args.no_real else evaluate_real(args, model, out)
    except CheckFailed as e:
        raise SystemExit(f"CROSS-CHECK FAILED, no {args.results} written: {e}")
    write_csv(out / "per_image.csv", synth["rows"])
    log(f"wrote {out / 'per_image.csv'}")
    if "entries" in real:
        write_csv(out / "real_per_image.csv",
                  [{k: (str(v) if isinstance(v, Path) else v) for k, v in e.items()} for e in real["entries"]])
    argv = "python3 " + shlex.join([os.path.relpath(sys.argv[0], REPO) if os.path.isabs(sys.argv[0]) else sys.argv[0]]
                                   + sys.argv[1:])
    write_results(args, model, meta, synth, real, out, argv, time.monotonic() - t_start)


if __name__ == "__main__":
    main()
