"""pagc-synth samples (docs/SYNTH.md) as training tensors, with the paper's augmentation.

One sample directory holds rgb.png, depth.npy (metres), background.png, irregular.png,
layout.json (per-column phi_ceil_rad / phi_floor_rad and the corner list) and meta.json.
Targets, per docs/spec/GEOMETRY.md:
- depth: Euclidean range in metres (H, W);
- bg / ir: the background and irregular-region masks in {0, 1} (H, W);
- bon: per-column [phi_c, phi_f] in radians (2, W), the layout decoder's channels 1 and 2;
- cor: per-column corner target 0.96^d (W,), d the wrap-aware distance to the nearest
  non-occluded corner column in pixels of a 1024-wide panorama (HorizonNet's unit, §2.1), so
  the target keeps its angular width at any W;
- pose: [h_c, h_u] in metres (camera to floor, camera to ceiling);
- has: which targets exist (datasets/sample.py TARGETS); a pagc-synth sample has them all.
Augmentation (HorizonNet/PanoFormer): a random horizontal rotation (circular roll of every map
and per-column target) and a random left-right flip. Both keep the room upright, so every
target transforms exactly.
"""
import json
import os

import numpy as np
import torch
from PIL import Image

from datasets.sample import TARGETS

# Per-pixel maps (H, W, ...) and per-column targets (.., W): the axes a roll or flip moves.
IMAGE_MAPS = ("rgb", "depth", "bg", "ir", "bon")
COLUMN_TARGETS = ("cor",)


def visible_corner_columns(corners):
    """Corner x of the non-occluded corners. The list is rolled so the minimum x comes first;
    a corner whose x falls behind the largest x so far is hidden by a nearer wall (HorizonNet's
    occlusion convention, docs/spec/GEOMETRY.md §2.2)."""
    xs = [c[0] for c in corners]
    if not xs:
        return np.zeros(0)
    k = int(np.argmin(xs))
    xs = xs[k:] + xs[:k]
    out, run = [], -np.inf
    for x in xs:
        if x >= run:
            out.append(x)
            run = x
    return np.asarray(out, dtype=np.float64)


def corner_target(corner_x, width):
    """0.96^d per column, d in 1024-wide pixels, wrap-aware. Corner x and column x share one grid:
    pixel x's centre is at x (docs/SYNTH.md: corners' x in [-1/2, W-1/2)). The first two default
    models were trained with the columns at x + 1/2 (a half-pixel shift: the target peaked at
    0.92 at 256 wide); fixed for the transfer training."""
    cols = np.arange(width, dtype=np.float64)
    if corner_x.size == 0:
        return np.zeros(width, np.float32)
    d = np.abs(cols[:, None] - corner_x[None, :])
    d = np.minimum(d, width - d).min(axis=1) * (1024.0 / width)
    return (0.96 ** d).astype(np.float32)


def load_sample(path):
    """Returns a dict of numpy arrays for one sample directory (see the module docstring)."""
    rgb = np.asarray(Image.open(os.path.join(path, "rgb.png")).convert("RGB"), dtype=np.uint8)
    depth = np.load(os.path.join(path, "depth.npy")).astype(np.float32)
    bg = (np.asarray(Image.open(os.path.join(path, "background.png"))) > 127).astype(np.float32)
    ir = (np.asarray(Image.open(os.path.join(path, "irregular.png"))) > 127).astype(np.float32)
    with open(os.path.join(path, "layout.json")) as f:
        lay = json.load(f)
    H, W = depth.shape
    if rgb.shape[:2] != (H, W) or lay["width"] != W or lay["height"] != H:
        raise ValueError(f"{path}: rgb {rgb.shape[:2]}, depth {(H, W)} and layout "
                         f"{(lay['height'], lay['width'])} disagree")
    cols = lay["columns"]
    bon = np.stack([np.asarray(cols["phi_ceil_rad"], np.float32),
                    np.asarray(cols["phi_floor_rad"], np.float32)])
    cor = corner_target(visible_corner_columns(lay["corners"]), W)
    pose = np.asarray([lay["camera_height_m"], lay["ceiling_distance_m"]], np.float32)
    return {"rgb": rgb, "depth": depth, "bg": bg, "ir": ir, "bon": bon, "cor": cor,
            "pose": pose, "has": np.ones(len(TARGETS), np.float32)}


def augment(sample, rng):
    """Random roll (any column shift) and left-right flip, applied to every map alike."""
    W = sample["depth"].shape[1]
    shift = int(rng.integers(W))
    flip = bool(rng.integers(2))
    out = {}
    for k, v in sample.items():
        if k not in IMAGE_MAPS and k not in COLUMN_TARGETS:  # pose, has: no columns
            out[k] = v
            continue
        v = np.roll(v, shift, axis=1 if k in IMAGE_MAPS else 0)
        if flip:
            # Column x maps to W-1-x: theta(x) = 2pi(x+0.5)/W - pi is odd about the centre.
            v = v[:, ::-1] if k in IMAGE_MAPS else v[::-1]
        out[k] = np.ascontiguousarray(v)
    return out


def list_samples(root):
    """Sample directories under root (those with meta.json, written last by pagc-synth)."""
    names = sorted(n for n in os.listdir(root)
                   if os.path.isfile(os.path.join(root, n, "meta.json")))
    return [os.path.join(root, n) for n in names]


class SynthDataset(torch.utils.data.Dataset):
    def __init__(self, root, augment_data=True, seed=0, cache=True):
        self.paths = list_samples(root)
        if not self.paths:
            raise ValueError(f"no pagc-synth samples (sample/meta.json) under {root}")
        self.augment_data = augment_data
        self.seed = seed
        self.cache = {} if cache else None
        self.epoch = 0

    def __len__(self):
        return len(self.paths)

    def __getitem__(self, i):
        if self.cache is not None and i in self.cache:
            s = self.cache[i]
        else:
            s = load_sample(self.paths[i])
            if self.cache is not None:
                self.cache[i] = s
        if self.augment_data:
            rng = np.random.default_rng((self.seed, self.epoch, i))
            s = augment(s, rng)
        return to_tensors(s)


def to_tensors(s):
    return {
        "rgb": torch.from_numpy(np.array(s["rgb"])).permute(2, 0, 1).float() / 255.0,
        "depth": torch.from_numpy(s["depth"]),
        "bg": torch.from_numpy(s["bg"]),
        "ir": torch.from_numpy(s["ir"]),
        "bon": torch.from_numpy(s["bon"]),
        "cor": torch.from_numpy(s["cor"]),
        "pose": torch.from_numpy(s["pose"]),
        "has": torch.from_numpy(s["has"]),
    }
