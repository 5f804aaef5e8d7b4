"""The training sample every reader returns, and the pieces they share.

A sample is synth_dataset.load_sample's dict (rgb uint8 (H, W, 3); depth, bg, ir float32 (H, W);
bon float32 (2, W); cor float32 (W,); pose float32 (2,)) plus `has`, float32 (len(TARGETS),):
1 where that target is real, 0 where the dataset has none (its array is then zeros of the right
shape, so samples of different datasets batch together, and the losses skip it).
Depth 0 marks an invalid pixel (losses.depth_loss uses depth > 0 only).
"""
import numpy as np
from PIL import Image

# "layout" covers bon and cor (both come from the same polygon); "pose" covers [h_c, h_u].
TARGETS = ("depth", "bg", "ir", "layout", "pose")


def has_mask(*present):
    for name in present:
        if name not in TARGETS:
            raise ValueError(f"unknown target {name!r}; targets are {TARGETS}")
    return np.asarray([1.0 if t in present else 0.0 for t in TARGETS], np.float32)


def empty_sample(rgb):
    """A sample with this image and no targets (all zeros, `has` all 0)."""
    H, W = rgb.shape[:2]
    return {"rgb": rgb, "depth": np.zeros((H, W), np.float32),
            "bg": np.zeros((H, W), np.float32), "ir": np.zeros((H, W), np.float32),
            "bon": np.zeros((2, W), np.float32), "cor": np.zeros(W, np.float32),
            "pose": np.zeros(2, np.float32), "has": has_mask()}


def read_rgb(path, height):
    """8-bit RGB resized to height × 2·height (bicubic; PIL filters when shrinking). 16-bit
    PNGs are reduced to 8 bits by PIL's convert."""
    with Image.open(path) as im:
        im = im.convert("RGB")
        if im.size != (2 * height, height):
            im = im.resize((2 * height, height), Image.BICUBIC)
        return np.asarray(im, dtype=np.uint8).copy()


def read_depth_png(path, height, units_per_metre, max_depth_m):
    """A 16-bit depth PNG in metres at height × 2·height. Nearest-neighbour resampling, so an
    invalid 0 never blends into a valid neighbour; beyond max_depth_m (and 0) becomes 0 (invalid)."""
    with Image.open(path) as im:
        d = np.asarray(im).astype(np.float32)
    if d.ndim == 3:  # some exports store depth in every channel
        d = d[..., 0]
    d = d / float(units_per_metre)
    if d.shape != (height, 2 * height):
        d = np.asarray(Image.fromarray(d, mode="F").resize((2 * height, height), Image.NEAREST))
    d = np.where((d > 0) & (d <= max_depth_m) & np.isfinite(d), d, 0.0)
    return d.astype(np.float32)


def read_pair_list(list_file):
    """PanoFormer-style split list: one `rgb_path depth_path` (or `a b` id pair) per line,
    blank lines and '#' comments ignored."""
    pairs = []
    with open(list_file) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split()
            if len(parts) != 2:
                raise ValueError(f"{list_file}:{n}: expected two fields, got {line!r}")
            pairs.append((parts[0], parts[1]))
    if not pairs:
        raise ValueError(f"{list_file}: no entries")
    return pairs
