"""Photometric augmentation: what a real camera does to a panorama that the renderer does not.

Only the RGB image changes; every target stays exact (unlike the roll/flip of synth_dataset.augment,
nothing here moves a pixel, except random erasing, which hides some and keeps the targets: the
network has to infer what a person or a stitching hole covers). Every op takes and returns
float32 (H, W, 3) in [0, 1]; `photometric_augment` runs the configured chain on a uint8 image
with a numpy Generator, so a sample's augmentation is fixed by its seed. With every probability
0 the image comes back bit for bit.

Panoramas wrap horizontally, so blurs are circular along x (the seam stays invisible) and
reflect along y.

Config (the "augment": {"photometric": {...}} object of the training config; each op has a
probability `p`, missing ops are off, see DEFAULT_PHOTOMETRIC):
  colour_jitter: brightness, contrast, saturation (factor uniform in [1−s, 1+s]), hue (shift
                 uniform in [−h, h] turns of the HSV hue circle), applied in a random order;
  gamma:         exponent uniform in log space over `range`;
  white_balance: per-channel gains uniform in `range`, normalised to keep the mean gain 1;
  blur:          Gaussian, σ px uniform in `gaussian_sigma`; or, with probability
                 `defocus_frac`, a defocus disk of radius px uniform in `defocus_radius`;
  noise:         Gaussian std uniform in `gaussian_std` plus signal-dependent noise of variance
                 k·I, k uniform in `shot` (Poisson-like shot noise);
  jpeg:          PIL re-compression at a quality uniform integer in `quality`;
  erasing:       1..max_count rectangles, each of area fraction uniform in `area` and aspect
                 log-uniform in `aspect`, filled with noise or the image's mean colour (`fill`).
"""
import io

import numpy as np
from PIL import Image

DEFAULT_PHOTOMETRIC = {
    "colour_jitter": {"p": 0.8, "brightness": 0.3, "contrast": 0.3, "saturation": 0.3,
                      "hue": 0.04},
    "gamma": {"p": 0.5, "range": [0.7, 1.4]},
    "white_balance": {"p": 0.5, "range": [0.85, 1.15]},
    "blur": {"p": 0.3, "gaussian_sigma": [0.3, 1.2], "defocus_radius": [1.0, 2.0],
             "defocus_frac": 0.3},
    "noise": {"p": 0.4, "gaussian_std": [0.0, 0.02], "shot": [0.0, 0.01]},
    "jpeg": {"p": 0.5, "quality": [30, 95]},
    "erasing": {"p": 0.25, "max_count": 2, "area": [0.002, 0.02], "aspect": [0.3, 3.3],
                "fill": ["noise", "mean"]},
}

LUMA = np.asarray([0.299, 0.587, 0.114], np.float32)  # ITU-R BT.601, as PIL's "L"


def _clip(img):
    return np.clip(img, 0.0, 1.0).astype(np.float32)


def grayscale(img):
    return img @ LUMA


def adjust_brightness(img, factor):
    return _clip(img * factor)


def adjust_contrast(img, factor):
    """Blend with the mean grey level (factor 0: flat grey, 1: unchanged)."""
    m = float(grayscale(img).mean())
    return _clip(m + (img - m) * factor)


def adjust_saturation(img, factor):
    """Blend with the pixel's own grey (factor 0: greyscale, 1: unchanged)."""
    g = grayscale(img)[..., None]
    return _clip(g + (img - g) * factor)


def rgb_to_hsv(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    mx, mn = img.max(-1), img.min(-1)
    d = mx - mn
    safe = np.where(d > 0, d, 1.0)
    h = np.where(mx == r, (g - b) / safe % 6.0,
                 np.where(mx == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0))
    h = np.where(d > 0, h / 6.0, 0.0)
    s = np.where(mx > 0, d / np.where(mx > 0, mx, 1.0), 0.0)
    return np.stack([h, s, mx], -1)


def hsv_to_rgb(hsv):
    h, s, v = hsv[..., 0] * 6.0, hsv[..., 1], hsv[..., 2]
    i = np.floor(h) % 6
    f = h - np.floor(h)
    p, q, t = v * (1 - s), v * (1 - s * f), v * (1 - s * (1 - f))
    choices = [np.stack(c, -1) for c in ((v, t, p), (q, v, p), (p, v, t), (p, q, v),
                                         (t, p, v), (v, p, q))]
    out = np.zeros_like(hsv)
    for k in range(6):
        out = np.where((i == k)[..., None], choices[k], out)
    return out


def adjust_hue(img, shift):
    """Rotates the HSV hue by `shift` turns (0.5 = opposite colour); greys are unchanged."""
    if shift == 0:
        return img.copy()
    hsv = rgb_to_hsv(img.astype(np.float64))
    hsv[..., 0] = (hsv[..., 0] + shift) % 1.0
    return _clip(hsv_to_rgb(hsv))


def adjust_gamma(img, gamma):
    return _clip(np.power(np.clip(img, 0.0, 1.0), gamma))


def white_balance(img, gains):
    return _clip(img * np.asarray(gains, np.float32)[None, None, :])


def _filter_rows_cols(img, kx, ky):
    """Separable filter: kernel kx along x (circular), ky along y (reflect)."""
    out = np.zeros_like(img, dtype=np.float64)
    rx = len(kx) // 2
    for k, w in enumerate(kx):
        out += w * np.roll(img, k - rx, axis=1)
    ry = len(ky) // 2
    pad = np.pad(out, ((ry, ry), (0, 0), (0, 0)), mode="reflect")
    res = np.zeros_like(out)
    H = img.shape[0]
    for k, w in enumerate(ky):
        res += w * pad[k:k + H]
    return res


def gaussian_blur(img, sigma):
    if sigma <= 0:
        return img.copy()
    r = max(1, int(np.ceil(3.0 * sigma)))
    x = np.arange(-r, r + 1, dtype=np.float64)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    k /= k.sum()
    return _clip(_filter_rows_cols(img, k, k))


def defocus_blur(img, radius):
    """Mean over a disk of `radius` px (an out-of-focus lens's point spread)."""
    if radius <= 0:
        return img.copy()
    r = int(np.floor(radius))
    H = img.shape[0]
    pad = np.pad(img.astype(np.float64), ((r, r), (0, 0), (0, 0)), mode="reflect")
    out = np.zeros(img.shape, np.float64)
    n = 0
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy <= radius * radius:
                out += np.roll(pad[r + dy:r + dy + H], dx, axis=1)
                n += 1
    return _clip(out / n)


def add_noise(img, rng, gaussian_std, shot):
    """I + N(0, σ²) + N(0, k·I): read noise plus signal-dependent shot noise."""
    if gaussian_std <= 0 and shot <= 0:
        return img.copy()
    std = np.sqrt(gaussian_std ** 2 + shot * np.clip(img, 0.0, 1.0))
    return _clip(img + std * rng.standard_normal(img.shape))


def jpeg_recompress(img, quality):
    u8 = np.clip(np.round(img * 255.0), 0, 255).astype(np.uint8)
    buf = io.BytesIO()
    Image.fromarray(u8).save(buf, format="JPEG", quality=int(quality))
    buf.seek(0)
    with Image.open(buf) as im:
        return np.asarray(im.convert("RGB"), np.float32) / 255.0


def random_erasing(img, rng, count, area, aspect, fill):
    """`count` rectangles of area fraction in `area`, aspect (w/h) log-uniform in `aspect`,
    each filled with uniform noise ("noise") or the image's mean colour ("mean")."""
    out = img.copy()
    H, W = img.shape[:2]
    mean = img.reshape(-1, 3).mean(0)
    for _ in range(count):
        a = rng.uniform(*area) * H * W
        r = np.exp(rng.uniform(np.log(aspect[0]), np.log(aspect[1])))
        h = int(round(np.sqrt(a / r)))
        w = int(round(np.sqrt(a * r)))
        h, w = min(max(h, 0), H), min(max(w, 0), W)
        kind = fill[int(rng.integers(len(fill)))]
        y0 = int(rng.integers(H - h + 1))
        x0 = int(rng.integers(W - w + 1))
        if h == 0 or w == 0:
            continue
        if kind == "noise":
            out[y0:y0 + h, x0:x0 + w] = rng.uniform(0.0, 1.0, (h, w, 3))
        elif kind == "mean":
            out[y0:y0 + h, x0:x0 + w] = mean
        else:
            raise ValueError(f"erasing fill {kind!r}: use 'noise' or 'mean'")
    return out.astype(np.float32)


def _uniform(rng, lo_hi):
    lo, hi = lo_hi
    return float(rng.uniform(lo, hi)) if hi > lo else float(lo)


def photometric_augment(rgb, rng, cfg):
    """Runs the configured ops (in the order of the module docstring) on a uint8 (H, W, 3)
    image; returns uint8. cfg: {op: {"p": ..., params}}; an op that is absent or has p 0 is
    skipped."""
    unknown = set(cfg) - set(DEFAULT_PHOTOMETRIC)
    if unknown:
        raise ValueError(f"unknown photometric ops {sorted(unknown)}; known: "
                         f"{sorted(DEFAULT_PHOTOMETRIC)}")

    def on(name):
        c = cfg.get(name)
        return c is not None and c.get("p", 0) > 0 and rng.uniform() < c["p"]

    img = rgb.astype(np.float32) / 255.0
    if on("colour_jitter"):
        c = cfg["colour_jitter"]
        for op in rng.permutation(4):
            if op == 0 and c.get("brightness", 0) > 0:
                img = adjust_brightness(img, _uniform(rng, (1 - c["brightness"], 1 + c["brightness"])))
            elif op == 1 and c.get("contrast", 0) > 0:
                img = adjust_contrast(img, _uniform(rng, (1 - c["contrast"], 1 + c["contrast"])))
            elif op == 2 and c.get("saturation", 0) > 0:
                img = adjust_saturation(img, _uniform(rng, (1 - c["saturation"], 1 + c["saturation"])))
            elif op == 3 and c.get("hue", 0) > 0:
                img = adjust_hue(img, _uniform(rng, (-c["hue"], c["hue"])))
    if on("gamma"):
        lo, hi = cfg["gamma"]["range"]
        img = adjust_gamma(img, float(np.exp(_uniform(rng, (np.log(lo), np.log(hi))))))
    if on("white_balance"):
        g = rng.uniform(*cfg["white_balance"]["range"], size=3)
        img = white_balance(img, g / g.mean())
    if on("blur"):
        c = cfg["blur"]
        if rng.uniform() < c.get("defocus_frac", 0.0):
            img = defocus_blur(img, _uniform(rng, c["defocus_radius"]))
        else:
            img = gaussian_blur(img, _uniform(rng, c["gaussian_sigma"]))
    if on("noise"):
        c = cfg["noise"]
        img = add_noise(img, rng, _uniform(rng, c["gaussian_std"]), _uniform(rng, c["shot"]))
    if on("jpeg"):
        lo, hi = cfg["jpeg"]["quality"]
        img = jpeg_recompress(img, int(rng.integers(lo, hi + 1)))
    if on("erasing"):
        c = cfg["erasing"]
        img = random_erasing(img, rng, int(rng.integers(1, c.get("max_count", 1) + 1)),
                             c["area"], c["aspect"], c.get("fill", ["noise", "mean"]))
    return np.clip(np.round(img * 255.0), 0, 255).astype(np.uint8)
