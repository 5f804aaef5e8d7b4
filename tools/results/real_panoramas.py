#!/usr/bin/python3
"""Score a model on the real-photo validation set (docs/RESULTS.md, "Real panoramas"; issue 17).

    python3 tools/results/real_panoramas.py [--model models/pagc-synth128.safetensors]
        [--data ../shared/data] [--out build/results/real] [--write docs/RESULTS.md]
        [--images docs/images] [-- extra pagc eval options, e.g. --corner-threshold 0.2]

The set (../shared/data/README.md): the 12 ZInD panoramas of zind_sample_tour_000 (GT: each pano's
layout_visible and metric camera height from zind_data.json) and the two Matterport3D rooms with
RGB (mp3d_1LXt..., mp3d_7y3s...; MatterportLayout GT, heights normalised to a 1.6 m camera, so
no metric camera-height error there). Everything is scored by `pagc eval` (the metric code of
metrics/, HorizonNet's eval_general semantics): the model's decoded layout, and as baselines

  - box: a fixed 4 m x 4 m square room centred on the camera, walls at yaw 0 (corners at
    theta = +-45 and +-135 degrees), camera 1.5 m above the floor, ceiling 1.0 m above the camera;
    the same for every image (written as HorizonNet corner text, scored via layout_prediction=);
  - 1.5 m: a constant camera height, |1.5 - h_GT|.

The data's licences are research-only, so the overlays written to --images are top views drawn
from the layouts alone (GT, model, box), never the photos.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

from PIL import Image, ImageDraw

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BEGIN = "<!-- real-panoramas:begin (tools/results/real_panoramas.py) -->"
END = "<!-- real-panoramas:end -->"

BOX_HALF_M, BOX_CAMERA_M, BOX_CEILING_M, CONSTANT_HEIGHT_M = 2.0, 1.5, 1.0, 1.5
MP3D_ROOMS = ["mp3d_1LXtFkjw3qL_4b77e304", "mp3d_7y3sRwLe3Va_1410b021"]


def zind_panos(tour_dir):
    """(key, image path, GT camera height m, GT floor plan (x_c, z_c) m) of every pano in panos/."""
    with open(os.path.join(tour_dir, "zind_data.json")) as f:
        j = json.load(f)
    out = []
    for floor, rooms in j["merger"].items():
        mpc = j["scale_meters_per_coordinate"][floor]
        for partials in rooms.values():
            for panos in partials.values():
                for key, p in panos.items():
                    image = os.path.join(tour_dir, p["image_path"])
                    if not os.path.isfile(image):
                        continue
                    m = p["floor_plan_transformation"]["scale"] * mpc
                    # the conversion of panorama/geometry/dataset_layouts.h (x_c, z_c) = (-x, y)·m
                    plan = [(-v[0] * m, v[1] * m) for v in p["layout_visible"]["vertices"]]
                    out.append((key, image, p["camera_height"] * m, plan))
    return sorted(out, key=lambda t: int(t[0].split("_")[-1]))


def box_corner_text(width, height):
    """The fixed box as HorizonNet corner text in a width x height image's pixels (pagc's grid:
    theta(x) = 2 pi (x + 1/2)/W - pi, phi(y) = pi (y + 1/2)/H - pi/2, y down, theta = atan2(x_c, z_c))."""
    lines = []
    pts = [(BOX_HALF_M, BOX_HALF_M), (BOX_HALF_M, -BOX_HALF_M), (-BOX_HALF_M, -BOX_HALF_M), (-BOX_HALF_M, BOX_HALF_M)]
    cols = []
    for xc, zc in pts:
        theta, r = math.atan2(xc, zc), math.hypot(xc, zc)
        x = (theta + math.pi) / (2 * math.pi) * width - 0.5
        yc = (-math.atan(BOX_CEILING_M / r) + math.pi / 2) / math.pi * height - 0.5
        yf = (math.atan(BOX_CAMERA_M / r) + math.pi / 2) / math.pi * height - 0.5
        cols.append((x, yc, yf))
    for x, yc, yf in sorted(cols):
        lines += [f"{x:.6f} {yc:.6f}", f"{x:.6f} {yf:.6f}"]
    return "\n".join(lines) + "\n"


def image_size(path):
    with Image.open(path) as im:
        return im.size


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run_eval(pagc, model, list_path, csv_path, extra):
    cmd = [pagc, "eval", model, list_path, "--csv", csv_path] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"real_panoramas: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    rows = read_csv(csv_path)
    bad = [row for row in rows if row["status"] != "ok"]
    if bad:
        raise SystemExit(f"real_panoramas: {len(bad)} entries failed: {bad[0]['error']}")
    return rows


def fnum(s):
    return float(s) if s not in ("", None) else float("nan")


def draw_top_view(path, plans, title):
    """plans: list of (label, colour, [(x_c, z_c)...]); the camera is the black dot."""
    size, margin = 360, 24
    pts = [p for _, _, poly in plans for p in poly] + [(0.0, 0.0)]
    span = max(max(abs(x) for x, _ in pts), max(abs(z) for _, z in pts), 1.0)
    scale = (size / 2 - margin) / span
    im = Image.new("RGB", (size, size + 40), "white")
    d = ImageDraw.Draw(im)
    to_px = lambda x, z: (size / 2 + x * scale, size / 2 - z * scale)  # z forward = up
    for label, colour, poly in plans:
        if len(poly) >= 3:
            d.line([to_px(*p) for p in poly + poly[:1]], fill=colour, width=3)
    d.ellipse([size / 2 - 4, size / 2 - 4, size / 2 + 4, size / 2 + 4], fill="black")
    d.text((8, size + 2), title, fill="black")
    x = 8
    for label, colour, _ in plans:
        d.rectangle([x, size + 22, x + 12, size + 34], fill=colour)
        d.text((x + 16, size + 22), label, fill="black")
        x += 16 + 7 * len(label) + 16
    im.save(path)


def validation_entries(data):
    """(name, image, GT layout spec, h_GT or None, GT plan or None) of the validation set."""
    tour = os.path.join(data, "zind_sample_tour_000")
    if not os.path.isfile(os.path.join(tour, "zind_data.json")):
        raise FileNotFoundError(f"no {tour}/zind_data.json (the validation set lives in ../shared/data)")
    entries = []
    for key, image, h_gt, plan in zind_panos(tour):
        entries.append((f"zind {key}", image, f"{tour}/zind_data.json#{key}", h_gt, plan))
    for room in MP3D_ROOMS:
        d = os.path.join(data, room)
        if os.path.isfile(os.path.join(d, "rgb.png")):
            entries.append((room[:9], os.path.join(d, "rgb.png"), os.path.join(d, "layout_gt_mp3dlayout.json"), None, None))
    return entries


def evaluate(model, data, pagc, out, extra=(), baseline=True):
    """Scores `model` with `pagc eval` (and the box baseline unless baseline=False). Returns the
    per-image dicts, the summary and the entries."""
    entries = validation_entries(data)
    extra = list(extra)
    os.makedirs(out, exist_ok=True)
    model_list, box_list = [], []
    for i, (name, image, layout, h_gt, _) in enumerate(entries):
        w, h = image_size(image)
        box = os.path.join(out, f"box_{i:02d}_{w}x{h}.txt")
        with open(box, "w") as f:
            f.write(box_corner_text(w, h))
        cam = f" camera_height={h_gt:.6f}" if h_gt else ""
        model_list.append(f"{image} - {layout}{cam}")
        box_list.append(f"{image} - {layout} layout_prediction={box}")
    for path, lines in (("model.list", model_list), ("box.list", box_list)):
        with open(os.path.join(out, path), "w") as f:
            f.write("\n".join(lines) + "\n")
    model_rows = run_eval(pagc, model, os.path.join(out, "model.list"), os.path.join(out, "model.csv"), extra)
    box_rows = (run_eval(pagc, model, os.path.join(out, "box.list"), os.path.join(out, "box.csv"), extra)
                if baseline else [None] * len(model_rows))
    per = []
    for (name, image, _, h_gt, plan), m, b in zip(entries, model_rows, box_rows):
        h_c = fnum(m["camera_height"])
        per.append({
            "name": name, "image": os.path.basename(image),
            "corners_gt": int(m["layout_corners_gt"]), "corners": int(m["layout_corners"]),
            "iou2d": fnum(m["layout_iou2d"]), "iou3d": fnum(m["layout_iou3d"]),
            "box_iou2d": fnum(b["layout_iou2d"]) if b else float("nan"),
            "box_iou3d": fnum(b["layout_iou3d"]) if b else float("nan"),
            "h_c": h_c, "h_gt": h_gt,
            "h_err": fnum(m["camera_height_abs_error"]) if h_gt else None,  # pagc eval's, as listed
            "h_err_const": abs(CONSTANT_HEIGHT_M - h_gt) if h_gt else None,
            "gt_plan": plan,
        })
    zind = [p for p in per if p["name"].startswith("zind")]
    mp3d = [p for p in per if not p["name"].startswith("zind")]
    mean = lambda xs: sum(xs) / len(xs) if xs else float("nan")
    summary = {
        "zind_iou3d": mean([p["iou3d"] for p in zind]), "zind_box_iou3d": mean([p["box_iou3d"] for p in zind]),
        "zind_iou2d": mean([p["iou2d"] for p in zind]), "zind_box_iou2d": mean([p["box_iou2d"] for p in zind]),
        "all_iou3d": mean([p["iou3d"] for p in per]), "all_box_iou3d": mean([p["box_iou3d"] for p in per]),
        "zind_above_box": sum(p["iou3d"] > p["box_iou3d"] for p in zind) if baseline else None,
        "zind_h_mae": mean([p["h_err"] for p in zind]), "zind_h_mae_const": mean([p["h_err_const"] for p in zind]),
        "mp3d_iou3d": {p["name"]: p["iou3d"] for p in mp3d},
        "corners_found_mean": mean([p["corners"] for p in per]), "corners_gt_mean": mean([p["corners_gt"] for p in per]),
    }
    return per, summary, entries


def summary_line(per, s):
    zind = sum(p["name"].startswith("zind") for p in per)
    return (f"ZInD ({zind}): 3D IoU {s['zind_iou3d']:.4f} (box {s['zind_box_iou3d']:.4f}), "
            f"above the box on {s['zind_above_box']}/{zind}; h_c MAE {s['zind_h_mae']:.4f} m "
            f"(constant 1.5 m: {s['zind_h_mae_const']:.4f}); Matterport 3D IoU "
            + ", ".join(f"{k} {v:.4f}" for k, v in s["mp3d_iou3d"].items())
            + f"; all {len(per)}: 3D IoU {s['all_iou3d']:.4f}; corners found {s['corners_found_mean']:.1f} "
            f"(GT {s['corners_gt_mean']:.1f})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default=os.path.join(ROOT, "models", "pagc-synth128.safetensors"))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data"))
    ap.add_argument("--pagc", default=os.path.join(ROOT, "build", "bin", "pagc"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "results", "real"))
    ap.add_argument("--write", help="replace the 'Real panoramas' section of this markdown file")
    ap.add_argument("--images", help="write top-view overlays of a few rooms into this folder")
    ap.add_argument("--json", help="also write the per-image numbers and means as JSON")
    ap.add_argument("extra", nargs="*", help="options passed to pagc eval (after --)")
    a = ap.parse_args()
    try:
        per, summary, entries = evaluate(a.model, a.data, a.pagc, a.out, a.extra)
    except FileNotFoundError as e:
        raise SystemExit(f"real_panoramas: {e}")
    print(summary_line(per, summary))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"per_image": [{k: v for k, v in p.items() if k != "gt_plan"} for p in per],
                       "summary": summary, "eval_options": a.extra}, f, indent=1)
    if a.images:
        write_overlays(a, per, entries)
    if a.write:
        write_section(a, per, summary)


def write_overlays(a, per, entries):
    """Top views of the best, the median and the worst ZInD room by 3D IoU."""
    os.makedirs(a.images, exist_ok=True)
    zind = sorted([p for p in per if p["gt_plan"]], key=lambda p: p["iou3d"])
    picks = [zind[-1], zind[len(zind) // 2], zind[0]]
    infer_dir = os.path.join(a.out, "infer")
    images = [os.path.join(a.data, "zind_sample_tour_000", "panos", p["image"]) for p in picks]
    cmd = [a.pagc, "infer", a.model] + images + ["-o", infer_dir, "--output-size", "model"] + a.extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"real_panoramas: {' '.join(cmd)} failed:\n{r.stderr}")
    box = [(BOX_HALF_M, BOX_HALF_M), (BOX_HALF_M, -BOX_HALF_M), (-BOX_HALF_M, -BOX_HALF_M), (-BOX_HALF_M, BOX_HALF_M)]
    for tag, p in zip(("best", "median", "worst"), picks):
        stem = os.path.splitext(p["image"])[0]
        with open(os.path.join(infer_dir, stem + ".layout.json")) as f:
            lj = json.load(f)
        pred = [tuple(v) for v in lj.get("floor_plan_m") or []]
        draw_top_view(os.path.join(a.images, f"real_layout_{tag}.png"),
                      [("GT", (0, 150, 0), p["gt_plan"]), ("model", (220, 40, 40), pred), ("4 m box", (120, 120, 220), box)],
                      f"{p['name']}: 3D IoU {p['iou3d']:.2f} (box {p['box_iou3d']:.2f}), {p['corners']} corners (GT {p['corners_gt']})")


def write_section(a, per, s):
    f = lambda v: "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.3f}"
    rows = ["| image | GT corners | corners found | 2D IoU | 3D IoU | box 3D IoU | h_c (m) | abs(h_c - GT) | abs(1.5 - GT) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for p in per:
        rows.append(f"| {p['name']} | {p['corners_gt']} | {p['corners']} | {f(p['iou2d'])} | {f(p['iou3d'])} | "
                    f"{f(p['box_iou3d'])} | {f(p['h_c'])} | {f(p['h_err'])} | {f(p['h_err_const'])} |")
    model_rel = os.path.relpath(a.model, ROOT)
    opts = " ".join(a.extra) if a.extra else "(none: pagc's defaults)"
    mp3d = ", ".join(f"{k} {v:.3f}" for k, v in s["mp3d_iou3d"].items())
    text = f"""{BEGIN}
## Real panoramas (issue 17)

Command: `/usr/bin/python3 tools/results/real_panoramas.py --write docs/RESULTS.md --images docs/images`
(model `{model_rel}`, pagc eval options {opts}). The real-photo validation set of
../shared/data/README.md: 12 ZInD panoramas (GT layout_visible and the metric camera height,
1.435 m) and two Matterport3D rooms (layouts normalised to a 1.6 m camera: no metric height).
Layout IoU is `pagc eval`'s (HorizonNet eval_general semantics, docs/spec/GEOMETRY.md §6.2). Baselines
scored by the same command: **box**, the same 4 m × 4 m room centred on the camera for every image
(walls at yaw 0, camera 1.5 m, ceiling 1.0 m above it), and a constant 1.5 m camera height.

| on the validation set | model | baseline | target |
|---|---|---|---|
| ZInD layout 3D IoU, mean of 12 | {s['zind_iou3d']:.3f} | box {s['zind_box_iou3d']:.3f} | ≥ 0.60 |
| ZInD panoramas above the box | {s['zind_above_box']} of 12 | | ≥ 10 |
| ZInD camera height MAE (m) | {s['zind_h_mae']:.3f} | 1.5 m: {s['zind_h_mae_const']:.3f} | ≤ 0.05 |
| Matterport 3D IoU | {mp3d} | | ≥ 0.60 each |
| corners found, mean (GT mean) | {s['corners_found_mean']:.1f} ({s['corners_gt_mean']:.1f}) | | |

{chr(10).join(rows)}

Top views (GT green, model red, the box blue; drawn from the layouts, not the photos, whose
licences are research-only): the best, the median and the worst ZInD room by 3D IoU.

![best](images/real_layout_best.png) ![median](images/real_layout_median.png) ![worst](images/real_layout_worst.png)
{END}"""
    try:
        with open(a.write) as fh:
            doc = fh.read()
    except FileNotFoundError:
        doc = ""
    if BEGIN in doc and END in doc:
        doc = doc[:doc.index(BEGIN)] + text + doc[doc.index(END) + len(END):]
    else:
        doc = doc.rstrip("\n") + "\n\n" + text + "\n"
    tmp = a.write + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(doc)
    os.replace(tmp, a.write)
    print(f"wrote {a.write}")


if __name__ == "__main__":
    sys.exit(main())
