"""Layout training targets from a floor polygon, computed as pagc-synth computes layout.json.

The polygon is in the camera frame (x_c, z_c) of docs/spec/GEOMETRY.md §1.2 (θ = atan2(x_c, z_c),
camera at the origin), in metres or any unit shared with the two heights. What comes out matches
the C++ code that writes pagc-synth's layout.json:
- per-column boundaries: the first hit of column x's horizontal ray u(θ) = (sin θ, cos θ),
  θ(x) = 2π(x + 0.5)/W − π, on the polygon's edges (geometry::first_wall_hit: den = u × e,
  skip |den| < 1e-12, t = (a × e)/den, s = (a × u)/den, hit iff t > 0 and −1e-6 ≤ s ≤ 1 + 1e-6,
  nearest t wins), then φ_f = atan(h_c/ρ), φ_c = −atan(h_u/ρ) (geometry::render_boundaries);
- corners: every vertex in HorizonNet order (θ increasing, so the polygon is reversed when its
  shoelace area is positive), column x = W(θ + π)/(2π) − 0.5, rolled so the smallest x comes
  first (geometry::corners_from_floor_plan); occluded corners are kept, as in layout.json, and
  synth_dataset.visible_corner_columns drops them for the corner target.
"""
import numpy as np

from synth_dataset import corner_target, visible_corner_columns

PARALLEL_EPS = 1e-12
EDGE_SLACK = 1e-6


def column_longitudes(width):
    return 2.0 * np.pi * (np.arange(width, dtype=np.float64) + 0.5) / width - np.pi


def _cross(px, pz, qx, qz):
    return px * qz - pz * qx


def wall_range_per_column(poly, width):
    """ρ per column (W,), +inf where the ray meets no edge. poly: (N, 2) array of (x_c, z_c)."""
    poly = np.asarray(poly, dtype=np.float64)
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3:
        raise ValueError(f"floor polygon needs >= 3 (x, z) vertices, got shape {poly.shape}")
    th = column_longitudes(width)[:, None]
    ux, uz = np.sin(th), np.cos(th)                       # (W, 1)
    a = poly[None, :, :]
    e = np.roll(poly, -1, axis=0)[None, :, :] - a         # (1, N, 2): edge k is v_k -> v_k+1
    den = _cross(ux, uz, e[..., 0], e[..., 1])            # (W, N)
    ok = np.abs(den) >= PARALLEL_EPS
    safe = np.where(ok, den, 1.0)
    t = _cross(a[..., 0], a[..., 1], e[..., 0], e[..., 1]) / safe
    s = _cross(a[..., 0], a[..., 1], ux, uz) / safe
    hit = ok & (t > 0.0) & (s >= -EDGE_SLACK) & (s <= 1.0 + EDGE_SLACK)
    return np.where(hit, t, np.inf).min(axis=1)


def column_boundaries(poly, camera_height, ceiling_distance, width):
    """(2, W) float32 [φ_c, φ_f] in radians and the (W,) range ρ; NaN where no wall is hit."""
    rho = wall_range_per_column(poly, width)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi_f = np.where(np.isfinite(rho), np.arctan(camera_height / rho), np.nan)
        phi_c = np.where(np.isfinite(rho), -np.arctan(ceiling_distance / rho), np.nan)
    return np.stack([phi_c, phi_f]).astype(np.float32), rho


def signed_area(poly):
    poly = np.asarray(poly, dtype=np.float64)
    nxt = np.roll(poly, -1, axis=0)
    return 0.5 * float(np.sum(poly[:, 0] * nxt[:, 1] - poly[:, 1] * nxt[:, 0]))


def corner_columns(poly, width):
    """Corner x of every vertex in HorizonNet order, min-x first (occluded corners kept)."""
    poly = np.asarray(poly, dtype=np.float64)
    if signed_area(poly) > 0.0:
        poly = poly[::-1]
    th = np.arctan2(poly[:, 0], poly[:, 1])
    x = width * (th + np.pi) / (2.0 * np.pi) - 0.5
    k = int(np.argmin(x))
    return np.concatenate([x[k:], x[:k]])


def layout_targets(poly, camera_height, ceiling_distance, width):
    """bon (2, W), cor (W,) as synth_dataset.load_sample makes them, or None when some column's
    ray meets no wall (the camera is outside the polygon or the polygon is open there)."""
    bon, rho = column_boundaries(poly, camera_height, ceiling_distance, width)
    if not np.all(np.isfinite(rho)):
        return None
    corners = [[x, 0.0, 0.0] for x in corner_columns(poly, width)]
    cor = corner_target(visible_corner_columns(corners), width)
    return bon, cor
