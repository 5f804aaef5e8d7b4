"""datasets/: each reader on a tiny fixture in that dataset's own folder layout (written here),
and, where ../shared/data holds real samples, on those (ZInD's metric camera height 1.435 m,
MatterportLayout corners against the HorizonNet corner file)."""
import json
import os
import tempfile
import unittest

import numpy as np

import fixtures as fx
from fixtures import require_torch

H = 16


def rect_ranges(W, x0, x1, z0, z1):
    """Closed-form first-hit range of each column in the box [x0, x1] × [z0, z1] (camera inside)."""
    th = 2 * np.pi * (np.arange(W) + 0.5) / W - np.pi
    s, c = np.sin(th), np.cos(th)
    with np.errstate(divide="ignore"):
        tx = np.where(s > 0, x1 / s, np.where(s < 0, x0 / s, np.inf))
        tz = np.where(c > 0, z1 / c, np.where(c < 0, z0 / c, np.inf))
    return np.minimum(tx, tz)


def has_of(*names):
    from datasets.sample import TARGETS
    return [1.0 if t in names else 0.0 for t in TARGETS]


@require_torch
class DepthListReaders(unittest.TestCase):
    """Structured3D (mm), Stanford2D3D (1/512 m, top/bottom 15 % blind), Matterport3D (1/4000 m)."""

    def check(self, make, units, rel_rgb, rel_depth, blind_rows):
        with tempfile.TemporaryDirectory() as root:
            lst = fx.make_depth_list_dataset(root, rel_rgb, rel_depth, units, H)
            ds = make(root, lst, H)
            self.assertEqual(len(ds), 2)
            s = ds.load(1)
            self.assertEqual(s["rgb"].shape, (H, 2 * H, 3))
            self.assertEqual(s["rgb"].dtype, np.uint8)
            self.assertEqual(list(s["has"]), has_of("depth"))
            want = fx.depth_pattern_m(H)
            want[want > 10.0] = 0.0  # beyond PanoFormer's 10 m: invalid
            if blind_rows:
                want[:blind_rows] = 0.0
                want[-blind_rows:] = 0.0
            np.testing.assert_allclose(s["depth"], want, atol=1e-6)
            self.assertEqual(s["depth"].dtype, np.float32)
            for k in ("bg", "ir", "bon", "cor", "pose"):
                self.assertFalse(np.any(s[k]), k)
            # read at half the size: nearest neighbour keeps the metre bands, never blends
            half = make(root, lst, H // 2).load(0)["depth"]
            self.assertEqual(half.shape, (H // 2, H))
            self.assertTrue(set(np.unique(half)) <= {0.0, 1.0, 2.0, 3.0, 4.0})
            bands = [np.median(half[H // 4, b * H // 4:(b + 1) * H // 4]) for b in range(4)]
            self.assertEqual(bands, [1.0, 2.0, 3.0, 4.0])

    def test_structured3d(self):
        from datasets.structured3d import structured3d
        self.check(structured3d, 1000.0,
                   "scene_0000{k}/2D_rendering/4851/panorama/full/rgb_rawlight.png",
                   "scene_0000{k}/2D_rendering/4851/panorama/full/depth.png", 0)

    def test_stanford2d3d(self):
        from datasets.stanford2d3d import stanford2d3d
        self.check(stanford2d3d, 512.0,
                   "area_1/pano/rgb/camera_{k}_office_1_frame_equirectangular_domain_rgb.png",
                   "area_1/pano/depth/camera_{k}_office_1_frame_equirectangular_domain_depth.png",
                   int(H * 0.15))

    def test_matterport3d(self):
        from datasets.matterport3d import matterport3d
        self.check(matterport3d, 4000.0, "17DRP5sb8fy/pano{k}_rgb.png",
                   "17DRP5sb8fy/pano{k}_depth.png", 0)

    def test_bad_list_line(self):
        from datasets.structured3d import structured3d
        with tempfile.TemporaryDirectory() as root:
            lst = os.path.join(root, "bad.txt")
            with open(lst, "w") as f:
                f.write("only_one_field.png\n")
            with self.assertRaisesRegex(ValueError, "bad.txt:1: expected two fields"):
                structured3d(root, lst, H)


@require_torch
class Zind(unittest.TestCase):
    def test_fixture_tour(self):
        from datasets.zind import ZindDataset
        with tempfile.TemporaryDirectory() as root:
            fx.make_zind_tour(root, "0001", H)
            ds = ZindDataset(root, H)
            # pano_3 is not inside and pano_4 has no image: pano_1 and pano_2 remain
            self.assertEqual([it["pano"] for it in ds.items], ["pano_1", "pano_2"])
            self.assertEqual(ds.missing_images, 1)
            s = ds.load(0)
            self.assertEqual(list(s["has"]), has_of("layout", "pose"))
            m = fx.ZIND_SCALE * fx.ZIND_MPC  # 1.5 m per local unit
            np.testing.assert_allclose(s["pose"], [1.0 * m, (fx.ZIND_CEILING_LOCAL - 1.0) * m],
                                       atol=1e-6)
            # camera frame (x_c, z_c) = (-x, y)·m: local x in [-1, 2] -> x_c in [-3, 1.5]
            W = 2 * H
            rho = rect_ranges(W, -2.0 * m, 1.0 * m, -0.5 * m, 1.5 * m)
            np.testing.assert_allclose(s["bon"][1], np.arctan(1.5 / rho), atol=1e-6)
            np.testing.assert_allclose(s["bon"][0], -np.arctan(1.2 / rho), atol=1e-6)
            # θ = atan2(-x, y): the local x = -1 wall (1.5 m away) is on the right (θ = +π/2),
            # the x = +2 wall (3 m) on the left (θ = -π/2)
            right, left = 3 * W // 4, W // 4
            self.assertAlmostEqual(float(np.tan(s["bon"][1][right])), 1.5 / (1.0 * m)
                                   * np.cos(np.pi / W), places=5)
            self.assertAlmostEqual(float(np.tan(s["bon"][1][left])), 1.5 / (2.0 * m)
                                   * np.cos(np.pi / W), places=5)
            self.assertTrue(np.all(s["depth"] == 0) and np.all(s["bg"] == 0))
            # pano_2's ceiling is sloped: no ceiling plane, so no layout or pose unless asked
            self.assertEqual(list(ds.load(1)["has"]), has_of())
            ds2 = ZindDataset(root, H, allow_sloped_ceiling=True)
            self.assertEqual(list(ds2.load(1)["has"]), has_of("layout", "pose"))

    def test_partition_and_tours(self):
        from datasets.zind import ZindDataset
        with tempfile.TemporaryDirectory() as root:
            fx.make_zind_tour(root, "0001", H)
            fx.make_zind_tour(root, "0002", H)
            part = os.path.join(root, "zind_partition.json")
            with open(part, "w") as f:
                json.dump({"train": ["0002"], "val": ["0001"], "test": []}, f)
            ds = ZindDataset(root, H, partition_file=part, split="train")
            self.assertTrue(all("/0002/" in it["image"] for it in ds.items))
            self.assertEqual(len(ZindDataset(root, H)), 4)
            with self.assertRaisesRegex(ValueError, "no zind_data.json"):
                ZindDataset(root, H, tours=["0003"])

    def test_real_sample_tour(self):
        from datasets.zind import ZindDataset
        shared = fx.shared_data_dir()
        if shared is None or not os.path.isdir(os.path.join(shared, "zind_sample_tour_000")):
            print("test_real_sample_tour: SKIPPED, no ../shared/data/zind_sample_tour_000")
            self.skipTest("no ../shared/data/zind_sample_tour_000")
        ds = ZindDataset(shared, 64, tours=["zind_sample_tour_000"])
        self.assertEqual(len(ds), 12)  # the 12 panoramas the folder holds (README.md)
        flat = 0
        for j in range(len(ds)):
            s = ds.load(j)
            self.assertEqual(s["rgb"].shape, (64, 128, 3))
            if not ds.items[j]["flat_ceiling"]:
                continue
            flat += 1
            self.assertEqual(list(s["has"]), has_of("layout", "pose"))
            self.assertAlmostEqual(float(s["pose"][0]), 1.435, delta=5e-4)  # README: 1.435 m
            self.assertTrue(0.5 < float(s["pose"][1]) < 2.0, s["pose"])  # camera to ceiling
            phi_c, phi_f = s["bon"]
            self.assertTrue(np.all(phi_f > 0.1) and np.all(phi_f < np.pi / 2 - 0.05))
            self.assertTrue(np.all(phi_c < -0.1) and np.all(phi_c > -np.pi / 2 + 0.05))
            # both boundaries see the same walls: tan φ_f / tan(-φ_c) = h_c / h_u in every column
            np.testing.assert_allclose(np.tan(phi_f) / np.tan(-phi_c), s["pose"][0] / s["pose"][1],
                                       rtol=1e-4)
        self.assertEqual(flat, 8)


@require_torch
class MatterportLayout(unittest.TestCase):
    def test_fixture(self):
        from datasets.matterport_layout import MatterportLayoutDataset
        from layout_targets import corner_columns
        W = 2 * H
        with tempfile.TemporaryDirectory() as root:
            lst = fx.make_matterport_layout(root, H)
            ds = MatterportLayoutDataset(root, lst, H)
            self.assertEqual(len(ds), 1)
            s = ds.load(0)
            self.assertEqual(list(s["has"]), has_of("layout"))  # normalised heights: no pose
            self.assertFalse(np.any(s["pose"]))
            # (x_c, z_c) = (x, -z): z in [-1, 3] -> z_c in [-3, 1]
            rho = rect_ranges(W, -1.5, 2.0, -3.0, 1.0)
            np.testing.assert_allclose(s["bon"][1], np.arctan(fx.MPL_CAMERA / rho), atol=1e-6)
            np.testing.assert_allclose(s["bon"][0], -np.arctan(
                (fx.MPL_LAYOUT_HEIGHT - fx.MPL_CAMERA) / rho), atol=1e-6)
            # the file's own u = coords[0]: corner column = u·W − 0.5
            with open(os.path.join(root, "label_data", "sceneA_0123abcd_label.json")) as f:
                us = [p["coords"][0] for p in json.load(f)["layoutPoints"]["points"]]
            want = sorted((u * W - 0.5) % W for u in us)
            got = sorted(x % W for x in corner_columns(
                [(x, -z) for x, z in fx.MPL_RECT_XZ], W))
            np.testing.assert_allclose(got, want, atol=1e-9)

    def test_real_layouts_match_their_corner_files(self):
        from datasets.matterport_layout import read_matterport_layout
        from layout_targets import corner_columns, wall_range_per_column
        shared = fx.shared_data_dir()
        rooms = [] if shared is None else sorted(
            d for d in os.listdir(shared) if d.startswith("mp3d_")
            and os.path.isfile(os.path.join(shared, d, "layout_gt_cor.txt")))
        if not rooms:
            print("test_real_layouts_match_their_corner_files: SKIPPED, no ../shared/data/mp3d_*")
            self.skipTest("no ../shared/data/mp3d_* layouts")
        for d in rooms:
            plan, cam, ceil = read_matterport_layout(
                os.path.join(shared, d, "layout_gt_mp3dlayout.json"))
            self.assertAlmostEqual(cam, 1.6)  # the dataset's normalised camera
            cor = np.loadtxt(os.path.join(shared, d, "layout_gt_cor.txt"))  # 1024×512, integer px
            xs = np.sort(corner_columns(plan, 1024) % 1024)
            self.assertLessEqual(float(np.abs(xs - np.sort(cor[1::2, 0])).max()), 1.0, d)
            # floor corner rows: y = H(φ/π + 0.5) − 0.5 with φ = atan(h_c/ρ) at the corner
            rho = np.linalg.norm(plan, axis=1)
            th = np.arctan2(plan[:, 0], plan[:, 1])
            rows = 512 * (np.arctan(cam / rho) / np.pi + 0.5) - 0.5
            order = np.argsort((1024 * (th + np.pi) / (2 * np.pi) - 0.5) % 1024)
            floor_rows = cor[1::2][np.argsort(cor[1::2, 0])][:, 1]
            self.assertLessEqual(float(np.abs(rows[order] - floor_rows).max()), 2.0, d)
            self.assertTrue(np.all(np.isfinite(wall_range_per_column(plan, 256))), d)


if __name__ == "__main__":
    unittest.main()
