"""checkpoint_validation.validate_exported: nothing without a "real_validation" block, a logged
reason when the pagc binary or the panoramas are missing, and with both the means of the
engine's own per-image CSV (pagc eval over the 12 ZInD panoramas and the Matterport rooms),
checked here against that CSV to 1e-9. About 40 s (14 inferences of the committed model)."""
import csv
import os
import sys
import tempfile
import unittest

import fixtures as fx

sys.path.insert(0, fx.TRAIN_DIR)
from checkpoint_validation import validate_exported  # noqa: E402

MODEL = os.path.join(fx.ROOT, "models", "pagc-synth128.safetensors")


def pagc_binary():
    base = os.environ.get("PAGC_BINARY_DIR", os.path.join(fx.ROOT, "build"))
    p = os.path.join(base, "bin", "pagc")
    return p if os.path.isfile(p) else None


class CheckpointValidation(unittest.TestCase):
    def test_no_block_scores_nothing(self):
        self.assertEqual(validate_exported(MODEL, 10, {"train": {}}, "cpu"), {})

    def test_missing_binary_or_data_is_a_logged_reason(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = validate_exported(MODEL, 10, {"real_validation": {"pagc": os.path.join(tmp, "nope")}}, "cpu")
            self.assertIn("no pagc binary", r["real_skipped"])
            pagc = pagc_binary() or __file__  # any existing file passes the binary check
            r = validate_exported(MODEL, 10, {"real_validation": {"pagc": pagc, "data": tmp}}, "cpu")
            self.assertIn("no validation panoramas", r["real_skipped"])

    def test_scores_the_validation_set_with_the_engine(self):
        data = fx.shared_data_dir()
        pagc = pagc_binary()
        if not data or not os.path.isdir(os.path.join(data, "zind_sample_tour_000")):
            self.skipTest("no ../shared/data/zind_sample_tour_000: the real-photo validation set is absent")
        if not pagc:
            if os.environ.get("PAGC_BINARY_DIR"):
                self.fail("no pagc binary in $PAGC_BINARY_DIR/bin (the build should have made it)")
            self.skipTest("no build/bin/pagc (cmake --build build --target pagc_cli)")
        with tempfile.TemporaryDirectory() as tmp:
            cfg = {"real_validation": {"pagc": pagc, "data": data, "out": tmp}}
            r = validate_exported(MODEL, 42, cfg, "cpu")
            self.assertNotIn("real_skipped", r, r)
            with open(os.path.join(tmp, "step_0000042", "model.csv")) as f:
                rows = list(csv.DictReader(f))
        zind = [row for row in rows if "zind_sample_tour_000" in row["image"]]
        self.assertEqual(len(zind), 12)
        self.assertTrue(all(row["status"] == "ok" for row in rows))
        mean = lambda k: sum(float(row[k]) for row in zind) / len(zind)
        self.assertAlmostEqual(r["real_zind_iou3d"], mean("layout_iou3d"), delta=1e-9)
        self.assertAlmostEqual(r["real_zind_iou2d"], mean("layout_iou2d"), delta=1e-9)
        self.assertAlmostEqual(r["real_zind_h_mae"], mean("camera_height_abs_error"), delta=1e-9)
        self.assertTrue(0.0 < r["real_zind_iou3d"] < 1.0)
        self.assertEqual(len(r["real_mp3d_iou3d"]), len(rows) - 12)


if __name__ == "__main__":
    unittest.main(verbosity=2)
