"""Extra validation on the exported model at every checkpoint: the real-photo validation set.

train.py calls `validate_exported` after each model.safetensors is written and logs what it
returns under "exported_val" in the checkpoint record (and in pagc.training of the next export).
With the config's "real_validation" block it scores the export with the engine on the real
panoramas of ../shared/data (tools/results/real_panoramas.py: `pagc eval` on 12 ZInD panoramas
and two Matterport rooms; layout 3D IoU and the camera-height error). These panoramas are for
choosing and tuning, never for training. Without the block, or without the data or the pagc
binary, it returns why nothing was scored.

    "real_validation": {"pagc": "build/bin/pagc", "data": "../shared/data",
                        "out": "runs/real_val", "eval_options": []}
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "results"))

import real_panoramas  # noqa: E402

KEYS = ("zind_iou3d", "zind_iou2d", "all_iou3d", "zind_h_mae", "mp3d_iou3d", "corners_found_mean")


def validate_exported(model_path, step, cfg, device):
    """model_path: the exported .safetensors; cfg: the training config. Returns a dict of
    JSON-serialisable numbers, or {"real_skipped": reason}."""
    rv = cfg.get("real_validation")
    if not rv:
        return {}
    path = lambda p: p if os.path.isabs(p) else os.path.join(ROOT, p)
    pagc = path(rv.get("pagc", "build/bin/pagc"))
    data = path(rv.get("data", "../shared/data"))
    if not os.path.isfile(pagc):
        reason = f"no pagc binary at {pagc} (cmake --build build --target pagc_cli)"
    elif not os.path.isdir(os.path.join(data, "zind_sample_tour_000")):
        reason = f"no validation panoramas in {data}"
    else:
        out = os.path.join(path(rv.get("out", "runs/real_val")), f"step_{step:07d}")
        try:
            _, summary, _ = real_panoramas.evaluate(model_path, data, pagc, out, rv.get("eval_options", []),
                                                    baseline=False)
        except SystemExit as e:  # pagc eval failed: log it, keep training
            reason = str(e)
        else:
            result = {f"real_{k}": summary[k] for k in KEYS}
            print("real validation: " + ", ".join(f"{k} {v}" for k, v in result.items()), flush=True)
            return result
    print(f"real validation skipped: {reason}", flush=True)
    return {"real_skipped": reason}
