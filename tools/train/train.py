#!/usr/bin/python3
"""Train PAGCNet on pagc-synth panoramas and export the engine's weights (issue 7).

    /usr/bin/python3 tools/train/train.py --config tools/train/config_default.json \\
        --out runs/default [--hours 2 | --steps N] [--device auto|cpu|cuda]

The model is the project's PyTorch reference (tools/reference/pagcnet.py, matched to the
official modules stage by stage), so the exported safetensors load in the engine unchanged.
Data: pagc-synth samples, rendered on first use into the config's data folders (seed ranges in
the config; the held-out evaluation seeds of docs/RESULTS.md are never used here), alone or mixed
by weight with real datasets (`data.sources`, training_data.py; docs/TRAINING.md). Samples carry
which targets they have and the losses skip the missing ones (losses.py). Augmentation
(`augment`): roll + flip, and the photometric ops of photometric_augment.py; validation is never
augmented.

Schedule: the paper pre-trains the layout decoder first, then trains everything. Phase 1
(layout_pretrain_frac of the budget) optimises the backbone + layout decoder on the layout loss
alone; phase 2 optimises all heads with the total loss. Each phase runs its own one-cycle
learning rate (cosine warm-up over 10 %, cosine decay to lr/1e3). With --hours the schedule
follows elapsed time (so a budget on a shared CPU ends on time); with --steps it follows steps
(reproducible; what a GPU run should use).

Fine-tuning: --init-from MODEL.safetensors (or the config's train.init_from; an exported model, e.g. the committed default) or a
checkpoint.pt starts from those weights (from a checkpoint also its Adam moments) with a fresh
schedule (warm restart); the config must describe the same network. Its `pagc.training` metadata then records
the base model and the cumulative steps and minutes. A fine-tune config normally sets
layout_pretrain_frac 0 (the layout decoder was pre-trained in the base run).

Writes to --out: train_log.jsonl (one JSON object per logged step), checkpoint.pt (resumable
with --resume), model.safetensors (F16, `pagc.config` + `pagc.training` metadata) at every
checkpoint and at the end. --resume continues from checkpoint.pt: weights, Adam, step, time
and the data stream's position (epoch, place in its shuffled order), so the batches and their
augmentation are those the uninterrupted run would have drawn. --stop-at-step N ends a run
early with a checkpoint (as an interruption would; the schedule still assumes the full budget).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "reference"))
sys.path.insert(0, HERE)

import hashlib  # noqa: E402

import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402
from batch_stream import BatchStream  # noqa: E402
from checkpoint_validation import validate_exported  # noqa: E402
from export_weights import export_safetensors  # noqa: E402
from losses import target_masks, total_loss  # noqa: E402
from model_init import build_model  # noqa: E402
from training_data import MixedDataset, make_source  # noqa: E402


def one_cycle(p, lr_max, warm=0.1, final_div=1e3, start_div=25.0):
    """Learning rate at progress p in [0, 1] of a phase (cosine one-cycle, like OneCycleLR)."""
    p = min(max(p, 0.0), 1.0)
    if p < warm:
        a = p / warm
        lo = lr_max / start_div
        return lo + (lr_max - lo) * 0.5 * (1 - math.cos(math.pi * a))
    a = (p - warm) / (1 - warm)
    lo = lr_max / final_div
    return lo + (lr_max - lo) * 0.5 * (1 + math.cos(math.pi * a))


def render_if_missing(synth, folder, seed, count, height, style="realistic", camera="phone"):
    """Renders the missing samples with pagc-synth --style/--camera (the config's
    synth_style/synth_camera; default the command's: realistic rooms through the phone camera)."""
    done = 0
    if os.path.isdir(folder):
        done = sum(os.path.isfile(os.path.join(folder, n, "meta.json")) for n in os.listdir(folder))
    if done >= count:
        return
    if not synth or not os.path.isfile(synth):
        raise SystemExit(f"train: {folder} has {done} of {count} samples and no pagc-synth "
                         f"binary was given (--synth build/bin/pagc-synth)")
    print(f"rendering {count} samples (seed {seed}.., {style}, camera {camera}) into {folder}", flush=True)
    subprocess.run([synth, "--out", folder, "--seed", str(seed), "--count", str(count),
                    "--height", str(height), "--style", style, "--camera", camera, "--quiet"], check=True)


# The batch count (losses.total_loss's n_<target>) each logged loss term depends on.
TERM_TARGET = {"layout": "n_layout", "bon": "n_layout", "cor": "n_layout", "depth": "n_depth",
               "seg": "n_bg", "pose": "n_pose"}


def source_entries(data, key, synth_dir_key):
    """The config's source list for training (key "sources") or validation ("val_sources");
    without one, pagc-synth alone from the classic train_dir / val_dir."""
    if data.get(key):
        return data[key]
    return [{"type": "pagc-synth", "dir": data[synth_dir_key], "weight": 1.0}]


def build_dataset(entries, data, H, args, data_path, seed, train):
    """Renders missing pagc-synth samples, opens every source, mixes them."""
    sources, weights = [], []
    for e in entries:
        if e["type"] == "pagc-synth":
            d = data_path(e["dir"])
            # The classic folders keep their seed ranges in data; other pagc-synth entries
            # name theirs (or must exist already).
            seed_key = "train" if train else "val"
            if "seed" in e or e["dir"] == data.get(f"{seed_key}_dir"):
                render_if_missing(args.synth, d, e.get("seed", data.get(f"{seed_key}_seed")),
                                  e.get("count", data.get(f"{seed_key}_count")), H,
                                  e.get("style", data.get("synth_style", "realistic")),
                                  e.get("camera", data.get("synth_camera", "phone")))
        sources.append(make_source(e, H, data_path))
        weights.append(float(e.get("weight", 1.0)))
    aug = args.augment if train else {}
    return MixedDataset(sources, weights, seed=seed,
                        epoch_size=data.get("epoch_size") if train else None,
                        geometric=bool(aug.get("geometric", True)) if train else False,
                        photometric=aug.get("photometric") if train else None,
                        in_order=not train)


def init_weights(model, opt, path, device):
    """Loads a base model's weights for fine-tuning; returns what pagc.training records of it.
    From a checkpoint.pt the Adam moments come too: a fresh Adam moves every weight by ~lr on
    its first steps (m/sqrt(v) = ±1), which here raised the validation depth loss 18 % in 3
    steps at lr 8e-6; with the base run's moments the restart is smooth."""
    if not os.path.isfile(path):
        raise SystemExit(f"train: --init-from {path}: no such file")
    with open(path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    info = {"path": os.path.relpath(os.path.abspath(path), ROOT), "sha256": sha}
    if path.endswith(".safetensors"):
        sd, meta = safetensors_io.load(path, with_metadata=True)
        base_cfg = json.loads(meta.get("pagc.config", "{}"))
        want = json.loads(pagcnet.config_json(model.cfg))
        if base_cfg and base_cfg != want:
            raise SystemExit(f"train: --init-from {path}: its pagc.config {base_cfg} differs "
                             f"from this config's network {want}")
        trained = json.loads(meta.get("pagc.training", "{}"))
        sd = {k: v.astype(np.float32) if v.dtype == np.float16 else v for k, v in sd.items()}
    else:
        ck = torch.load(path, map_location="cpu")
        sd = ck["model"]
        trained = {"steps": ck["step"], "minutes": round(ck["elapsed"] / 60, 1)}
        if ck.get("base"):  # a fine-tune's checkpoint: count its own base too
            trained["total_steps"] = ck["base"]["steps"] + ck["step"]
            trained["total_minutes"] = round(ck["base"]["minutes"] + ck["elapsed"] / 60, 1)
    model.load_pagc_state_dict(sd, strict=True)
    model.to(device)
    if not path.endswith(".safetensors"):
        opt.load_state_dict(ck["opt"])
    info["steps"] = trained.get("total_steps", trained.get("steps", 0))
    info["minutes"] = trained.get("total_minutes", trained.get("minutes", 0.0))
    return info


@torch.no_grad()
def validate(model, ds, device, batch=8):
    model.eval()
    sums, n_of = {}, {}
    for s in range(0, len(ds), batch):
        items = [ds[i] for i in range(s, min(s + batch, len(ds)))]
        b = {k: torch.stack([it[k] for it in items]).to(device) for k in items[0]}
        pred = model.predict(b["rgb"])
        _, parts = total_loss(pred, b)
        has_pose = target_masks(b)["pose"]
        counts = {k: parts.pop(k) for k in list(parts) if k.startswith("n_")}
        if has_pose.any():
            err = (pred["pose"] - b["pose"]).abs()[has_pose].sum(0)
            for j, name in enumerate(("hc_mae", "hu_mae")):
                sums[name] = sums.get(name, 0.0) + float(err[j])
        # Each loss is a mean over the batch's samples with that target: weight it by them.
        weight = {"layout": counts["n_layout"], "bon": counts["n_layout"],
                  "cor": counts["n_layout"], "depth": counts["n_depth"],
                  "seg": counts["n_bg"], "pose": counts["n_pose"]}
        for k, v in parts.items():
            w = weight.get(k, len(items))
            sums[k] = sums.get(k, 0.0) + v * w
            n_of[k] = n_of.get(k, 0) + w
        for k, c in counts.items():
            n_of[k] = n_of.get(k, 0) + c
        n_of["hc_mae"] = n_of["hu_mae"] = n_of.get("hc_mae", 0) + int(has_pose.sum())
    model.train()
    out = {k: v / n_of[k] for k, v in sums.items() if n_of.get(k, 0) > 0}
    out.update({k: n_of[k] for k in n_of if k.startswith("n_")})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--out", required=True)
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--hours", type=float, help="wall-clock budget (schedule follows time)")
    g.add_argument("--steps", type=int, help="optimizer steps (schedule follows steps)")
    ap.add_argument("--device", default="auto", choices=["auto", "cpu", "cuda"])
    ap.add_argument("--threads", type=int, default=int(os.environ.get("PAGC_TRAIN_THREADS", 2)))
    ap.add_argument("--synth", default=os.path.join(ROOT, "build", "bin", "pagc-synth"))
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--init-from", help="start from these weights (.safetensors or checkpoint.pt)")
    ap.add_argument("--stop-at-step", type=int,
                    help="end (with a checkpoint) at this step, the schedule unchanged")
    args = ap.parse_args()
    with open(args.config) as f:
        cfg = json.load(f)
    if args.hours is None and args.steps is None:
        args.hours = cfg["train"]["hours"]
    torch.set_num_threads(args.threads)
    device = ("cuda" if torch.cuda.is_available() else "cpu") if args.device == "auto" else args.device
    if device == "cuda" and not torch.cuda.is_available():
        raise SystemExit("train: --device cuda, but this PyTorch sees no CUDA device "
                         "(--device auto or cpu)")
    os.makedirs(args.out, exist_ok=True)
    tr, data = cfg["train"], cfg["data"]
    H = cfg["model"]["img_h"]
    def data_path(p):
        return p if os.path.isabs(p) else os.path.normpath(os.path.join(ROOT, p))
    args.augment = cfg.get("augment", {})
    train_ds = build_dataset(source_entries(data, "sources", "train_dir"), data, H, args,
                             data_path, tr["seed"], train=True)
    val_ds = build_dataset(source_entries(data, "val_sources", "val_dir"), data, H, args,
                           data_path, 0, train=False)

    torch.manual_seed(tr["seed"])
    model = build_model(cfg["model"]).to(device)
    model.train()
    nparam = sum(p.numel() for p in model.parameters())
    opt = torch.optim.Adam(model.parameters(), lr=tr["lr"], weight_decay=tr.get("weight_decay", 0))
    step, elapsed0 = 0, 0.0
    stream_state = {"epoch": 0, "pos": 0}
    ckpt_path = os.path.join(args.out, "checkpoint.pt")
    base = None
    init_from = args.init_from or (tr.get("init_from") and data_path(tr["init_from"]))
    if init_from and not (args.resume and os.path.isfile(ckpt_path)):
        base = init_weights(model, opt, init_from, device)
        print(f"initialised from {init_from} ({base['steps']} steps, "
              f"{base['minutes']} min)", flush=True)
    if args.resume and os.path.isfile(ckpt_path):
        ck = torch.load(ckpt_path, map_location=device)
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["opt"])
        step, elapsed0 = ck["step"], ck["elapsed"]
        stream_state = ck.get("data", {"epoch": ck.get("epoch", 0), "pos": 0})
        if "torch_rng" in ck:
            torch.set_rng_state(ck["torch_rng"].cpu())  # map_location moved it to the device
        base = ck.get("base")
        print(f"resumed at step {step}, {elapsed0 / 60:.1f} min", flush=True)
    log = open(os.path.join(args.out, "train_log.jsonl"), "a")
    header = {"event": "start", "device": device, "threads": args.threads, "params": nparam,
              "train_samples": len(train_ds), "val_samples": len(val_ds), "config": cfg,
              "sources": [{"name": s.name, "samples": len(s), "weight": float(w)}
                          for s, w in zip(train_ds.sources, train_ds.p)],
              "resumed_at": step if args.resume else None,
              "budget": {"hours": args.hours, "steps": args.steps}, "torch": torch.__version__,
              "init_from": base}
    log.write(json.dumps(header) + "\n")
    log.flush()
    print(f"device {device}, {args.threads} threads, {nparam / 1e6:.2f} M parameters, "
          f"{len(train_ds)} train / {len(val_ds)} val samples", flush=True)

    frac1 = tr["layout_pretrain_frac"]
    t0 = time.time() - elapsed0
    last_ckpt = time.time()
    smooth = {}
    skipped = 0
    it = BatchStream(train_ds, tr["batch"], tr["seed"], device, **stream_state)

    def progress():
        if args.steps is not None:  # --steps 0: evaluate and export the initial weights
            return step / args.steps if args.steps > 0 else 1.0
        return (time.time() - t0) / (args.hours * 3600.0)

    def save(final=False):
        torch.save({"model": model.state_dict(), "opt": opt.state_dict(), "step": step,
                    "elapsed": time.time() - t0, "epoch": it.epoch, "data": it.state(),
                    "torch_rng": torch.get_rng_state(), "base": base},
                   ckpt_path + ".tmp")
        os.replace(ckpt_path + ".tmp", ckpt_path)
        v = validate(model, val_ds, device)
        info = {"steps": step, "minutes": round((time.time() - t0) / 60, 1), "device": device,
                "train_samples": len(train_ds), "final": final,
                "val": {k: round(x, 5) for k, x in v.items()}}
        if base:
            info["init_from"] = base
            info["total_steps"] = base["steps"] + step
            info["total_minutes"] = round(base["minutes"] + (time.time() - t0) / 60, 1)
        model_path = os.path.join(args.out, "model.safetensors")
        export_safetensors(model, model_path, info, dtype=cfg["export"]["dtype"])
        rec = {"event": "checkpoint", "step": step, "elapsed_s": round(time.time() - t0, 1),
               "val": v, "exported_val": validate_exported(model_path, step, cfg, device)}
        log.write(json.dumps(rec) + "\n")
        log.flush()
        print(f"checkpoint step {step}: val " + " ".join(f"{k} {x:.4f}" for k, x in v.items()),
              flush=True)

    while progress() < 1.0 and (args.stop_at_step is None or step < args.stop_at_step):
        p = progress()
        layout_only = p < frac1
        phase_p = p / frac1 if layout_only else (p - frac1) / (1 - frac1)
        lr = one_cycle(phase_p, tr["lr"])
        for gparam in opt.param_groups:
            gparam["lr"] = lr
        batch = next(it)
        ts = time.time()
        pred = model.predict(batch["rgb"])
        loss, parts = total_loss(pred, batch, layout_only=layout_only)
        opt.zero_grad(set_to_none=True)
        if not torch.isfinite(loss):
            skipped += 1
            log.write(json.dumps({"event": "skip", "step": step, "why": "non-finite loss",
                                  "loss": parts}) + "\n")
            if skipped > 20:
                raise SystemExit("train: more than 20 non-finite losses; lower the lr")
            continue
        loss.backward()
        gnorm = torch.nn.utils.clip_grad_norm_(model.parameters(), tr["clip_grad"])
        if not torch.isfinite(gnorm):
            skipped += 1
            log.write(json.dumps({"event": "skip", "step": step, "why": "non-finite gradient"})
                      + "\n")
            continue
        opt.step()
        step += 1
        counts = {k: parts.pop(k) for k in list(parts) if k.startswith("n_")}
        for k, v in parts.items():
            if counts.get(TERM_TARGET.get(k, ""), 1) == 0:
                continue  # no sample of this batch had the target: 0 is not a measurement
            smooth[k] = v if k not in smooth else 0.95 * smooth[k] + 0.05 * v
        if step % tr["log_every"] == 0 or step == 1:
            rec = {"event": "step", "step": step, "elapsed_s": round(time.time() - t0, 1),
                   "phase": "layout" if layout_only else "joint", "lr": lr,
                   "step_s": round(time.time() - ts, 3),
                   "loss": {k: round(v, 5) for k, v in parts.items()},
                   "loss_ema": {k: round(v, 5) for k, v in smooth.items()},
                   "targets": counts}
            log.write(json.dumps(rec) + "\n")
            log.flush()
            print(f"step {step} {rec['phase']} {rec['elapsed_s'] / 60:.1f} min lr {lr:.2e} "
                  + " ".join(f"{k} {v:.4f}" for k, v in smooth.items()), flush=True)
        if time.time() - last_ckpt > tr["checkpoint_minutes"] * 60:
            save()
            last_ckpt = time.time()
    save(final=progress() >= 1.0)
    log.write(json.dumps({"event": "end", "step": step,
                          "elapsed_s": round(time.time() - t0, 1)}) + "\n")
    log.close()


if __name__ == "__main__":
    main()
