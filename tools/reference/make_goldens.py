#!/usr/bin/python3
"""Regenerate tests/data/golden_tiny, golden_small and full_fingerprint (tests/data/README.md).

Deterministic: seeded weights (docs/SEEDED_WEIGHTS.md), fixed images, torch on the CPU in
float32. Usage:  /usr/bin/python3 tools/reference/make_goldens.py [--only tiny,small,full]
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import sys
import time

import numpy as np
import torch
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402
import seeded_init  # noqa: E402

REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(REPO, "tests", "data")
# The seamless synthetic panoramas of shared/golden/{tiny64,small128} (generated data), kept
# as golden_tiny/image.png and golden_small/image.png; taken from shared/ when absent.
SHARED_GOLDEN = os.environ.get("PAGC_SHARED_DIR", os.path.join(REPO, "..", "shared")) + "/golden"


def golden_image(folder, shared_name):
    """Path of folder/image.png, copied there from shared/golden/<name>/image.png if absent."""
    dst = os.path.join(folder, "image.png")
    if not os.path.exists(dst):
        shutil.copyfile(os.path.join(SHARED_GOLDEN, shared_name, "image.png"), dst)
    return dst

SMALL_DECODERS = {"layout_dim": 64, "transen": {"layers": 1, "heads": 8, "ffn": 128},
                  "pose_hidden": 32}
CONFIGS = {
    "tiny": dict(img_h=64, embed_dim=8, depths=[1] * 9, **SMALL_DECODERS),
    "small": dict(img_h=128, embed_dim=16, depths=[2] * 9, **SMALL_DECODERS),
    "full": dict(img_h=512, embed_dim=32, depths=[2] * 9),
}
SEEDS = {"tiny": 1, "small": 2, "full": 3}

# golden_small keeps, at float32, the outputs and every named stage from stride 4 down
# (≤ 65,536 elements each), plus the 1-D decoder intermediates; the larger stages are stored
# only as 8×8 average-pooled float32 fingerprints (`<name>_pool8`), to stay within the
# tests/data size budget (tests/data/README.md).
SMALL_FULL = (["depth", "seg_bg", "seg_ir", "layout", "pose"]
              + [f"dowsample_{i}" for i in range(4)] + [f"encoderlayer_{i}" for i in (1, 2, 3)]
              + ["conv"] + [f"upsample_{i}" for i in range(3)]
              + [f"decoderlayer_{i}" for i in (0, 1)]
              + [f"{p}_ehc_branch{i}" for p in ("layout", "pose") for i in range(4)]
              + ["layout_ehc", "layout_transen", "pose_ehc", "pose_transen", "pose_pooled"])
SMALL_POOLED = (["input_proj"] + [f"enc0_blk0_{k}" for k in ("norm1", "psa", "norm2", "leff", "out")]
                + ["encoderlayer_0", "upsample_3", "decoderlayer_2", "decoderlayer_3"])


def synthetic_panorama(h):
    """Deterministic seamless H×2H RGB uint8 image from integer arithmetic only (so C++ can
    rebuild it exactly). T(n, P) = |2·(n mod P) − P| is a triangle wave in [0, P]; every
    period divides W, so column W equals column 0. x = column, y = row, both from 0;
    all divisions are floor divisions of non-negative integers."""
    w = 2 * h
    y, x = np.meshgrid(np.arange(h, dtype=np.int64), np.arange(w, dtype=np.int64), indexing="ij")

    def tri(n, p):
        return np.abs(2 * (n % p) - p)

    r = 16 + tri(x, w) * 160 // w + tri(y, h // 2) * 64 // (h // 2)
    g = 24 + tri(x + 3 * y, w // 8) * 192 // (w // 8)
    b = 32 + tri(2 * x + y, w // 4) * 96 // (w // 4) + y * 96 // h
    return np.stack([r, g, b], axis=-1).astype(np.uint8)


def fnv1a64_bytes(data):
    """FNV-1a 64 of a byte string (numpy-free loop; used for the 1.5 MB synthetic image)."""
    h = seeded_init.FNV_OFFSET
    for byte in data:
        h = ((h ^ byte) * seeded_init.FNV_PRIME) & seeded_init.MASK64
    return h


def load_png(path):
    return np.array(Image.open(path).convert("RGB"), dtype=np.uint8)


def cfg_for(which):
    return pagcnet.make_config(**CONFIGS[which])


def run_model(cfg, seed, img, threads=2, runs=1):
    torch.set_num_threads(threads)
    model = seeded_init.seeded_model(cfg, seed)
    x = pagcnet.image_to_tensor(img)
    times = []
    out = None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = model(x, stages=(runs == 1))
        times.append(time.perf_counter() - t0)
    return model, out, times


def meta_for(cfg, seed, image_desc):
    digest = seeded_init.state_dict_digest(seeded_init.seeded_numpy_state_dict(cfg, seed))
    return {"pagc.config": pagcnet.config_json(cfg), "pagc.seed": str(seed),
            "pagc.init": "seeded, docs/SEEDED_WEIGHTS.md",
            "pagc.weights_digest": "0x%016x" % digest,
            "pagc.image": image_desc,
            "pagc.layout": "backbone stages HWC (tokens H*W x C); depth/seg HxW; layout 3xW "
                           "[corner, phi_c, phi_f]; pose [h_c, h_u]; *_ehc*/*_transen/"
                           "*_upsample1d CxW; pose_pooled C"}


def stage_dict(out, img, names=None, pooled=()):
    d = {"image": img} if img is not None else {}
    for k, v in out.items():
        if names is None or k in names:
            d[k] = v.numpy().astype(np.float32)
    for k in pooled:
        d[k + "_pool8"] = avg_pool_hwc(out[k].numpy(), 8)
    return d


def avg_pool_hwc(a, s):
    """s×s average pool over H and W of an HWC float32 array (torch avg_pool2d)."""
    t = torch.from_numpy(np.ascontiguousarray(a, dtype=np.float32)).permute(2, 0, 1)[None]
    return torch.nn.functional.avg_pool2d(t, s)[0].permute(1, 2, 0).contiguous().numpy()


def check_sane(out):
    for k, v in out.items():
        a = v.double()
        if not torch.isfinite(a).all():
            raise RuntimeError(f"{k}: non-finite values")
        if a.numel() > 1 and float(a.std()) < 1e-3:
            raise RuntimeError(f"{k}: (near) zero variance {float(a.std())}")


def make_tiny():
    d = os.path.join(DATA, "golden_tiny")
    os.makedirs(d, exist_ok=True)
    cfg = cfg_for("tiny")
    img = load_png(golden_image(d, "tiny64"))
    _, out, _ = run_model(cfg, SEEDS["tiny"], img)
    check_sane(out)
    sd = seeded_init.seeded_numpy_state_dict(cfg, SEEDS["tiny"])
    safetensors_io.save(os.path.join(d, "weights.safetensors"), sd,
                        {"pagc.config": pagcnet.config_json(cfg), "pagc.seed": str(SEEDS["tiny"]),
                         "pagc.init": "seeded, docs/SEEDED_WEIGHTS.md",
                         "pagc.weights_digest": "0x%016x" % seeded_init.state_dict_digest(sd)})
    safetensors_io.save(os.path.join(d, "stages.safetensors"), stage_dict(out, img),
                        meta_for(cfg, SEEDS["tiny"], "image.png"))


def make_small():
    d = os.path.join(DATA, "golden_small")
    os.makedirs(d, exist_ok=True)
    cfg = cfg_for("small")
    img = load_png(golden_image(d, "small128"))
    _, out, _ = run_model(cfg, SEEDS["small"], img)
    check_sane(out)
    safetensors_io.save(os.path.join(d, "stages.safetensors"), stage_dict(out, None, SMALL_FULL, SMALL_POOLED),
                        meta_for(cfg, SEEDS["small"], "image.png"))


def avg_pool4(a):
    """4×4 average pool of an HW float32 array (torch avg_pool2d)."""
    return avg_pool_hwc(a[..., None], 4)[..., 0]


def make_full(runs=3):
    d = os.path.join(DATA, "full_fingerprint")
    os.makedirs(d, exist_ok=True)
    cfg = cfg_for("full")
    img = synthetic_panorama(cfg["img_h"])
    _, out, times = run_model(cfg, SEEDS["full"], img, threads=2, runs=runs)
    check_sane(out)
    rss_gib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20
    depth = out["depth"].numpy()
    t = {
        "depth_f16": depth.astype(np.float16),
        "depth_pool4": avg_pool4(depth),
        "seg_bg_pool4": avg_pool4(out["seg_bg"].numpy()),
        "seg_ir_pool4": avg_pool4(out["seg_ir"].numpy()),
        "layout": out["layout"].numpy(),
        "pose": out["pose"].numpy(),
    }
    meta = meta_for(cfg, SEEDS["full"], "make_goldens.synthetic_panorama(512), "
                    "tests/data/README.md")
    meta["pagc.image_fnv1a64"] = "0x%016x" % fnv1a64_bytes(img.tobytes())
    meta["pagc.layout"] = ("depth_f16 HxW float16 (D_p); depth_pool4, seg_bg_pool4, seg_ir_pool4: "
                           "4x4 average pools (H/4 x W/4) of D_p, z_bg, z_ir in float32; layout 3xW "
                           "[corner, phi_c, phi_f]; pose [h_c, h_u]")
    safetensors_io.save(os.path.join(d, "fingerprint.safetensors"), t, meta)
    print(f"full 512x1024, 2 threads: forward runs {', '.join('%.2f' % s for s in times)} s, "
          f"median {statistics.median(times):.2f} s, peak RSS {rss_gib:.2f} GiB")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", default="tiny,small,full")
    ap.add_argument("--runs", type=int, default=3, help="forward passes timed for the full run")
    a = ap.parse_args()
    torch.manual_seed(0)
    parts = a.only.split(",")
    if "tiny" in parts:
        make_tiny()
    if "small" in parts:
        make_small()
    if "full" in parts:
        make_full(a.runs)
    for sub in ("golden_tiny", "golden_small", "full_fingerprint"):
        p = os.path.join(DATA, sub)
        if os.path.isdir(p):
            n = sum(os.path.getsize(os.path.join(p, f)) for f in os.listdir(p))
            print(f"tests/data/{sub}: {n / 2 ** 20:.2f} MiB")


if __name__ == "__main__":
    main()
