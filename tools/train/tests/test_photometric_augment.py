"""photometric_augment.py: every op keeps shape, float32 and [0, 1], is the identity at zero
strength, and does measurably what it says; the chain is deterministic given the seed and is
bit-exact identity when every probability is 0."""
import unittest

import numpy as np

import fixtures  # noqa: F401  (import paths)
import photometric_augment as pa

H, W = 32, 64


def mid_image(seed=0):
    """Values in [0.3, 0.7]: no op below saturates, so factors show up exactly."""
    return np.random.default_rng(seed).uniform(0.3, 0.7, (H, W, 3)).astype(np.float32)


class OpContract(unittest.TestCase):
    """Shape, dtype, range and zero-strength identity of every op."""

    def check(self, out, src):
        self.assertEqual(out.shape, src.shape)
        self.assertEqual(out.dtype, np.float32)
        self.assertGreaterEqual(float(out.min()), 0.0)
        self.assertLessEqual(float(out.max()), 1.0)

    def test_every_op(self):
        img = np.random.default_rng(1).uniform(0, 1, (H, W, 3)).astype(np.float32)
        rng = np.random.default_rng(0)
        strong = [pa.adjust_brightness(img, 1.8), pa.adjust_contrast(img, 2.0),
                  pa.adjust_saturation(img, 2.5), pa.adjust_hue(img, 0.3),
                  pa.adjust_gamma(img, 0.5), pa.white_balance(img, [1.5, 1.0, 0.6]),
                  pa.gaussian_blur(img, 1.5), pa.defocus_blur(img, 2.0),
                  pa.add_noise(img, rng, 0.2, 0.1), pa.jpeg_recompress(img, 20),
                  pa.random_erasing(img, rng, 3, (0.01, 0.05), (0.5, 2.0), ["noise", "mean"])]
        for out in strong:
            self.check(out, img)
        zero = [pa.adjust_brightness(img, 1.0), pa.adjust_contrast(img, 1.0),
                pa.adjust_saturation(img, 1.0), pa.adjust_hue(img, 0.0),
                pa.adjust_gamma(img, 1.0), pa.white_balance(img, [1, 1, 1]),
                pa.gaussian_blur(img, 0.0), pa.defocus_blur(img, 0.0),
                pa.add_noise(img, rng, 0.0, 0.0),
                pa.random_erasing(img, rng, 2, (0.0, 0.0), (1.0, 1.0), ["noise"])]
        for k, out in enumerate(zero):
            self.check(out, img)
            np.testing.assert_allclose(out, img, atol=1e-6, err_msg=f"op {k} at zero strength")
        # A tiny hue turn and a defocus radius below one pixel are identities too.
        np.testing.assert_allclose(pa.defocus_blur(img, 0.5), img, atol=1e-6)


class OpsDoWhatTheySay(unittest.TestCase):
    def test_brightness_scales_values(self):
        img = mid_image()
        np.testing.assert_allclose(pa.adjust_brightness(img, 1.2), img * 1.2, atol=1e-6)

    def test_contrast_scales_spread_about_mean_grey(self):
        img = mid_image()
        out = pa.adjust_contrast(img, 0.5)
        m = float(pa.grayscale(img).mean())
        np.testing.assert_allclose(out - m, (img - m) * 0.5, atol=1e-6)
        self.assertAlmostEqual(float(out.std()), 0.5 * float(img.std()), delta=1e-4)

    def test_saturation_zero_is_grey_and_keeps_luma(self):
        img = mid_image()
        out = pa.adjust_saturation(img, 0.0)
        np.testing.assert_allclose(out[..., 0], out[..., 1], atol=1e-6)
        np.testing.assert_allclose(out[..., 1], out[..., 2], atol=1e-6)
        np.testing.assert_allclose(pa.grayscale(out), pa.grayscale(img), atol=1e-5)

    def test_hue_turn_maps_primaries(self):
        img = np.zeros((2, 4, 3), np.float32)
        img[..., 0] = 1.0  # pure red
        np.testing.assert_allclose(pa.adjust_hue(img, 1 / 3)[0, 0], [0, 1, 0], atol=1e-6)
        np.testing.assert_allclose(pa.adjust_hue(img, 2 / 3)[0, 0], [0, 0, 1], atol=1e-6)
        grey = np.full((2, 4, 3), 0.4, np.float32)
        np.testing.assert_allclose(pa.adjust_hue(grey, 0.25), grey, atol=1e-6)
        # Hue measured back: a quarter turn shifts every saturated pixel's hue by 0.25.
        img = mid_image()
        h0 = pa.rgb_to_hsv(img.astype(np.float64))[..., 0]
        h1 = pa.rgb_to_hsv(pa.adjust_hue(img, 0.25).astype(np.float64))[..., 0]
        dh = (h1 - h0) % 1.0
        self.assertLess(float(np.abs(dh - 0.25).max()), 1e-5)

    def test_gamma_is_a_power(self):
        img = mid_image()
        np.testing.assert_allclose(pa.adjust_gamma(img, 2.0), img ** 2, atol=1e-6)

    def test_white_balance_gains_per_channel(self):
        img = mid_image()
        out = pa.white_balance(img, [1.2, 1.0, 0.8])
        ratio = out.reshape(-1, 3).mean(0) / img.reshape(-1, 3).mean(0)
        np.testing.assert_allclose(ratio, [1.2, 1.0, 0.8], atol=1e-5)

    def test_gaussian_blur_keeps_mean_lowers_variance_and_wraps(self):
        img = np.random.default_rng(3).uniform(0, 1, (H, W, 3)).astype(np.float32)
        out = pa.gaussian_blur(img, 1.0)
        self.assertLess(float(out.var()), 0.3 * float(img.var()))
        self.assertAlmostEqual(float(out.mean()), float(img.mean()), delta=2e-3)
        const = np.full((H, W, 3), 0.6, np.float32)
        np.testing.assert_allclose(pa.gaussian_blur(const, 1.3), const, atol=1e-6)
        # circular along x: an impulse at column 0 reaches column W-1 like column 1
        imp = np.zeros((H, W, 3), np.float32)
        imp[H // 2, 0] = 1.0
        b = pa.gaussian_blur(imp, 1.0)
        self.assertGreater(float(b[H // 2, W - 1, 0]), 0.05)
        self.assertAlmostEqual(float(b[H // 2, W - 1, 0]), float(b[H // 2, 1, 0]), places=6)
        self.assertAlmostEqual(float(b.sum()), 3.0, places=4)

    def test_defocus_is_a_disk(self):
        imp = np.zeros((H, W, 3), np.float32)
        imp[H // 2, W // 2] = 1.0
        b = pa.defocus_blur(imp, 2.0)[..., 0]
        n = sum(1 for dy in range(-2, 3) for dx in range(-2, 3) if dx * dx + dy * dy <= 4)
        self.assertEqual(int((b > 0).sum()), n)  # 13 pixels
        np.testing.assert_allclose(b[b > 0], 1.0 / n, atol=1e-6)

    def test_noise_levels(self):
        flat = np.full((256, 512, 3), 0.5, np.float32)
        out = pa.add_noise(flat, np.random.default_rng(0), 0.05, 0.0)
        self.assertAlmostEqual(float((out - flat).std()), 0.05, delta=0.05 * 0.03)
        self.assertAlmostEqual(float((out - flat).mean()), 0.0, delta=1e-3)
        # signal-dependent: variance k*I, so the bright half is noisier than the dark half
        img = np.full((256, 512, 3), 0.1, np.float32)
        img[:, 256:] = 0.8
        out = pa.add_noise(img, np.random.default_rng(1), 0.0, 0.01)
        v_dark = float((out[:, :256] - 0.1).var())
        v_bright = float((out[:, 256:] - 0.8).var())
        self.assertAlmostEqual(v_dark, 0.01 * 0.1, delta=0.01 * 0.1 * 0.05)
        self.assertAlmostEqual(v_bright, 0.01 * 0.8, delta=0.01 * 0.8 * 0.08)  # some clip at 1

    def test_jpeg_error_grows_as_quality_drops(self):
        # smooth colour blobs (measured: mean error 0.011 at quality 95, 0.059 at 10)
        img = pa.gaussian_blur(np.random.default_rng(4).uniform(0, 1, (64, 128, 3))
                               .astype(np.float32), 2.5)
        img = pa.adjust_contrast(img, 4.0)
        e95 = float(np.abs(pa.jpeg_recompress(img, 95) - img).mean())
        e10 = float(np.abs(pa.jpeg_recompress(img, 10) - img).mean())
        self.assertGreater(e95, 1.0 / 255)
        self.assertGreater(e10, 3.0 * e95)

    def test_erasing_covers_the_asked_area(self):
        img = mid_image()
        out = pa.random_erasing(img, np.random.default_rng(5), 1, (0.1, 0.1), (1.0, 1.0), ["mean"])
        changed = np.any(np.abs(out - img) > 1e-7, axis=-1)
        self.assertAlmostEqual(float(changed.mean()), 0.1, delta=0.02)
        np.testing.assert_allclose(out[changed], np.broadcast_to(img.reshape(-1, 3).mean(0),
                                                                 out[changed].shape), atol=1e-6)
        with self.assertRaises(ValueError):
            pa.random_erasing(img, np.random.default_rng(0), 1, (0.1, 0.1), (1, 1), ["paint"])


class Chain(unittest.TestCase):
    def setUp(self):
        self.rgb = np.random.default_rng(7).integers(0, 256, (H, W, 3), dtype=np.uint8)

    def test_deterministic_given_the_seed(self):
        a = pa.photometric_augment(self.rgb, np.random.default_rng((1, 2, 3)), pa.DEFAULT_PHOTOMETRIC)
        b = pa.photometric_augment(self.rgb, np.random.default_rng((1, 2, 3)), pa.DEFAULT_PHOTOMETRIC)
        c = pa.photometric_augment(self.rgb, np.random.default_rng((1, 2, 4)), pa.DEFAULT_PHOTOMETRIC)
        self.assertEqual(a.dtype, np.uint8)
        self.assertEqual(a.shape, self.rgb.shape)
        np.testing.assert_array_equal(a, b)
        self.assertFalse(np.array_equal(a, c))

    def test_probability_zero_is_bit_identity(self):
        off = {k: dict(v, p=0.0) for k, v in pa.DEFAULT_PHOTOMETRIC.items()}
        out = pa.photometric_augment(self.rgb, np.random.default_rng(0), off)
        np.testing.assert_array_equal(out, self.rgb)
        np.testing.assert_array_equal(pa.photometric_augment(self.rgb, np.random.default_rng(0), {}),
                                      self.rgb)

    def test_probability_one_changes_every_image(self):
        on = {k: dict(v, p=1.0) for k, v in pa.DEFAULT_PHOTOMETRIC.items()}
        for s in range(5):
            out = pa.photometric_augment(self.rgb, np.random.default_rng(s), on)
            self.assertGreater(float(np.abs(out.astype(int) - self.rgb).mean()), 1.0)

    def test_unknown_op_is_refused(self):
        with self.assertRaises(ValueError):
            pa.photometric_augment(self.rgb, np.random.default_rng(0), {"sharpen": {"p": 1}})


class ShippedConfigs(unittest.TestCase):
    def test_every_config_augment_section_runs(self):
        import glob
        import json
        import os
        paths = sorted(glob.glob(os.path.join(fixtures.TRAIN_DIR, "config_*.json")))
        self.assertGreaterEqual(len(paths), 3)
        with_photometric = 0
        rgb = np.random.default_rng(0).integers(0, 256, (H, W, 3), dtype=np.uint8)
        for p in paths:
            with open(p) as f:
                ph = json.load(f).get("augment", {}).get("photometric")
            if ph:
                with_photometric += 1
                on = {k: dict(v, p=1.0) for k, v in ph.items()}
                out = pa.photometric_augment(rgb, np.random.default_rng(1), on)
                self.assertEqual(out.shape, rgb.shape, p)
        self.assertGreaterEqual(with_photometric, 2)  # config_transfer, config_mixed_example


if __name__ == "__main__":
    unittest.main()
