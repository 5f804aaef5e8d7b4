"""layout_targets.py: the per-column boundaries and corner target from a floor polygon equal
what pagc-synth writes in layout.json (rendered here by the built pagc-synth), and an
axis-aligned room's ranges equal the closed form."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

from fixtures import require_synth, require_torch


@require_torch
class AgainstPagcSynth(unittest.TestCase):
    def test_layout_json_columns_and_corners(self):
        from layout_targets import corner_columns, layout_targets
        from synth_dataset import load_sample
        synth = require_synth(self)
        with tempfile.TemporaryDirectory() as tmp:
            for seed in (5, 11, 23):  # an L room (seed 5) and two others
                out = os.path.join(tmp, str(seed))
                subprocess.run([synth, "--out", out, "--seed", str(seed), "--count", "1",
                                "--height", "64", "--quiet"], check=True)
                sample = os.path.join(out, f"{seed:08d}")
                with open(os.path.join(sample, "layout.json")) as f:
                    lay = json.load(f)
                W = lay["width"]
                bon, cor = layout_targets(lay["floor_plan_m"], lay["camera_height_m"],
                                          lay["ceiling_distance_m"], W)
                want = np.stack([lay["columns"]["phi_ceil_rad"], lay["columns"]["phi_floor_rad"]])
                # layout.json stores float32 precision (docs/SYNTH.md): ≤ 1e-5 rad
                self.assertLessEqual(float(np.abs(bon - want).max()), 1e-5, f"seed {seed}")
                xs = corner_columns(lay["floor_plan_m"], W)
                np.testing.assert_allclose(xs, [c[0] for c in lay["corners"]], atol=1e-9)
                s = load_sample(sample)
                np.testing.assert_allclose(cor, s["cor"], atol=1e-6)
                np.testing.assert_allclose(bon, s["bon"], atol=1e-5)


@require_torch
class ClosedForm(unittest.TestCase):
    def test_rectangle_ranges(self):
        from layout_targets import column_boundaries, column_longitudes, layout_targets
        W = 256
        x0, x1, z0, z1 = -1.0, 3.0, -2.0, 1.5  # camera at the origin inside
        poly = [(x0, z0), (x1, z0), (x1, z1), (x0, z1)]
        bon, rho = column_boundaries(poly, 1.4, 1.1, W)
        th = column_longitudes(W)
        s, c = np.sin(th), np.cos(th)
        with np.errstate(divide="ignore"):
            tx = np.where(s > 0, x1 / s, np.where(s < 0, x0 / s, np.inf))
            tz = np.where(c > 0, z1 / c, np.where(c < 0, z0 / c, np.inf))
        want = np.minimum(tx, tz)
        np.testing.assert_allclose(rho, want, rtol=1e-12)
        np.testing.assert_allclose(bon[1], np.arctan(1.4 / want), atol=1e-6)
        np.testing.assert_allclose(bon[0], -np.arctan(1.1 / want), atol=1e-6)
        # clockwise or counter-clockwise: the same targets
        b2, c2 = layout_targets(poly[::-1], 1.4, 1.1, W)
        b1, c1 = layout_targets(poly, 1.4, 1.1, W)
        np.testing.assert_array_equal(b1, b2)
        np.testing.assert_array_equal(c1, c2)
        # the corner target peaks at the four corners: within a column, 0.96^(1024/W) or more
        from layout_targets import corner_columns
        for x in corner_columns(poly, W):
            self.assertGreaterEqual(float(c1[int(round(x)) % W]), 0.96 ** (1024 / W) - 1e-6)
        self.assertLess(float(np.median(c1)), 0.15)  # 4 corners in 256 columns: mostly far

    def test_camera_outside_gives_no_target(self):
        from layout_targets import layout_targets
        self.assertIsNone(layout_targets([(1, 1), (2, 1), (2, 2), (1, 2)], 1.5, 1.0, 64))


if __name__ == "__main__":
    unittest.main()
