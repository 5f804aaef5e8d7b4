"""training_data.MixedDataset and batch_stream.BatchStream: mixing by weight, every draw fixed by
the seed, validation unaugmented, and a stream restored from its state continuing exactly."""
import tempfile
import unittest

import numpy as np

import fixtures as fx
from fixtures import require_torch

H = 16


class FakeSource:
    """n samples whose depth value says which source and sample they are."""

    def __init__(self, tag, n):
        from datasets.sample import empty_sample, has_mask
        self.name, self.n, self.tag = f"fake{tag}", n, tag
        self._empty, self._has = empty_sample, has_mask

    def __len__(self):
        return self.n

    def describe(self, j):
        return f"{self.name}[{j}]"

    def load(self, j):
        rng = np.random.default_rng((self.tag, j))
        s = self._empty(rng.integers(0, 256, (H, 2 * H, 3), dtype=np.uint8))
        s["depth"][:] = 100 * self.tag + j + 1
        s["has"] = self._has("depth")
        return s


@require_torch
class Mixing(unittest.TestCase):
    def test_weights_set_the_share(self):
        from training_data import MixedDataset
        ds = MixedDataset([FakeSource(1, 5), FakeSource(2, 50)], [3.0, 1.0], seed=0,
                          epoch_size=4000, geometric=False)
        tags = [ds.pick(i, np.random.default_rng((0, 0, i)))[0] for i in range(4000)]
        # binomial, n 4000, p 0.75: σ = 0.007; 4σ
        self.assertAlmostEqual(float(np.mean(np.asarray(tags) == 0)), 0.75, delta=0.03)
        self.assertEqual(len(ds), 4000)

    def test_one_source_is_walked_in_order_and_mixing_is_seeded(self):
        from training_data import MixedDataset
        one = MixedDataset([FakeSource(1, 6)], geometric=False)
        self.assertEqual(len(one), 6)
        self.assertEqual([int(one.sample(i)["depth"][0, 0]) for i in range(6)],
                         [101, 102, 103, 104, 105, 106])
        a = MixedDataset([FakeSource(1, 5), FakeSource(2, 5)], seed=3, photometric={
            "noise": {"p": 1.0, "gaussian_std": [0.05, 0.05], "shot": [0, 0]}})
        b = MixedDataset([FakeSource(1, 5), FakeSource(2, 5)], seed=3, photometric={
            "noise": {"p": 1.0, "gaussian_std": [0.05, 0.05], "shot": [0, 0]}})
        for i in range(10):
            x, y = a[i], b[i]
            for k in x:
                self.assertTrue(bool((x[k] == y[k]).all()), k)
        a.epoch = 1  # a new epoch draws anew
        self.assertFalse(all(bool((a[i]["rgb"] == b[i]["rgb"]).all()) for i in range(10)))

    def test_in_order_visits_every_sample_once(self):
        from training_data import MixedDataset
        val = MixedDataset([FakeSource(1, 3), FakeSource(2, 2)], [5.0, 1.0], geometric=False,
                           in_order=True, epoch_size=99)
        self.assertEqual(len(val), 5)
        self.assertEqual([int(val.sample(i)["depth"][0, 0]) for i in range(5)],
                         [101, 102, 103, 201, 202])

    def test_validation_is_not_augmented(self):
        from training_data import MixedDataset
        src = FakeSource(1, 3)
        val = MixedDataset([src], geometric=False, photometric=None)
        for i in range(3):
            np.testing.assert_array_equal(val.sample(i)["rgb"], src.load(i)["rgb"])

    def test_pagc_synth_alone_matches_the_classic_dataset(self):
        """Without photometric ops, MixedDataset over one pagc-synth folder gives the very
        tensors SynthDataset gave (same roll/flip draws), so old configs train as before."""
        import subprocess
        from synth_dataset import SynthDataset
        from training_data import MixedDataset, SynthSource
        synth = fx.require_synth(self)
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([synth, "--out", d, "--seed", "5", "--count", "3", "--height", "32",
                            "--quiet"], check=True)
            old = SynthDataset(d, seed=9)
            new = MixedDataset([SynthSource(d)], seed=9)
            for e in (0, 1):
                old.epoch = new.epoch = e
                for i in range(3):
                    x, y = old[i], new[i]
                    for k in x:
                        self.assertTrue(bool((x[k] == y[k]).all()), (e, i, k))


@require_torch
class Configs(unittest.TestCase):
    def test_example_config_names_known_source_types(self):
        import json
        import os
        from training_data import make_source
        with open(os.path.join(fx.TRAIN_DIR, "config_mixed_example.json")) as f:
            data = json.load(f)["data"]
        types = {e["type"] for e in data["sources"] + data["val_sources"]}
        self.assertEqual(types, {"pagc-synth", "structured3d", "stanford2d3d", "matterport3d",
                                 "zind", "matterport_layout"})
        with self.assertRaisesRegex(ValueError, "unknown data source type"):
            make_source({"type": "suncg"}, H, lambda p: p)


@require_torch
class Stream(unittest.TestCase):
    def test_restored_state_continues_exactly(self):
        from batch_stream import BatchStream
        from training_data import MixedDataset

        def ds():
            return MixedDataset([FakeSource(1, 4), FakeSource(2, 3)], seed=1, photometric={
                "jpeg": {"p": 0.5, "quality": [20, 90]}})
        full = BatchStream(ds(), 2, seed=5, device="cpu")
        want = [next(full) for _ in range(9)]  # crosses two epoch ends (7 items, batch 2)
        part = BatchStream(ds(), 2, seed=5, device="cpu")
        for _ in range(4):
            next(part)
        resumed = BatchStream(ds(), 2, seed=5, device="cpu", **part.state())
        got = [next(part) for _ in range(5)]
        got_r = [next(resumed) for _ in range(5)]
        for a, b, c in zip(want[4:], got, got_r):
            for k in a:
                self.assertTrue(bool((a[k] == b[k]).all()) and bool((a[k] == c[k]).all()), k)
        self.assertEqual(resumed.state(), part.state())


if __name__ == "__main__":
    unittest.main()
