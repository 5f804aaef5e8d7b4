"""PanoFormer spherical reference points (docs/spec/PANOFORMER.md §2.5), float64 math then float32.

ref[h, w, k] = (row, col) in pixels of an H×W level, k = ky*3 + kx (ky, kx in -1, 0, +1):
the inverse gnomonic projection of a 3×3 tangent-plane kernel centred on pixel (h, w).
"""
import numpy as np


def reference_points(h, w):
    """Returns float32 array [h, w, 9, 2] (row, col)."""
    dlat = np.pi / h
    dlon = 2.0 * np.pi / w
    r = np.array([-1.0, 0.0, 1.0], dtype=np.float64)
    x_t = np.tan(r * dlon)                         # indexed by kx
    y_t = np.tan(r * dlat) / np.cos(r * dlon)      # indexed by ky (sic: dlon in the cosine)
    X = np.tile(x_t[None, :], (3, 1))              # [ky, kx]
    Y = np.tile(y_t[:, None], (1, 3))
    rho = np.sqrt(X * X + Y * Y)
    rho[1, 1] = 1e-8
    nu = np.arctan(rho)
    X = X.reshape(1, 1, 9)
    Y = Y.reshape(1, 1, 9)
    rho = rho.reshape(1, 1, 9)
    nu = nu.reshape(1, 1, 9)
    lat0 = ((np.arange(h, dtype=np.float64) / h - 0.5) * np.pi).reshape(h, 1, 1)
    lon0 = ((np.arange(w, dtype=np.float64) / w - 0.5) * 2.0 * np.pi).reshape(1, w, 1)
    sin_l, cos_l = np.sin(lat0), np.cos(lat0)
    cos_n, sin_n = np.cos(nu), np.sin(nu)
    lat = np.arcsin(cos_n * sin_l + Y * sin_n * cos_l / rho)
    dl = np.arctan(X * sin_n / (rho * cos_l * cos_n - Y * sin_l * sin_n))
    row = (lat / np.pi + 0.5) * h
    col = ((lon0 + dl) / (2.0 * np.pi) + 0.5) * w
    col = np.mod(col, w)
    row = np.broadcast_to(row, (h, w, 9))
    col = np.broadcast_to(col, (h, w, 9))
    return np.stack([row, col], axis=-1).astype(np.float32)
