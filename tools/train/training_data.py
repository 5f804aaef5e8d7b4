"""The training and validation data: one or several sources, mixed by weight, augmented.

A source is anything with __len__, load(j) -> sample dict (datasets/sample.py) and describe(j):
pagc-synth folders (SynthSource) and the real-dataset readers of datasets/. `make_source` builds
one from a config entry (docs/TRAINING.md lists the types and their keys).

MixedDataset item i of epoch e draws everything from numpy's Generator seeded with
(seed, e, i): which source (by weight; a single source, or any set of sources with
in_order=True as validation uses, is walked in order instead, every sample once per epoch),
which sample of it, the roll and flip (synth_dataset.augment), then the photometric ops
(photometric_augment.py). So the data of a run is fixed by its seed, and a resumed run that
restores the epoch and its position in it sees exactly the batches the uninterrupted run would.
"""
import numpy as np
import torch

from datasets.matterport3d import matterport3d
from datasets.matterport_layout import MatterportLayoutDataset
from datasets.stanford2d3d import stanford2d3d
from datasets.structured3d import structured3d
from datasets.zind import ZindDataset
from photometric_augment import photometric_augment
from synth_dataset import augment as geometric_augment
from synth_dataset import list_samples, load_sample, to_tensors


class SynthSource:
    name = "pagc-synth"

    def __init__(self, root):
        self.paths = list_samples(root)
        if not self.paths:
            raise ValueError(f"no pagc-synth samples (sample/meta.json) under {root}")

    def __len__(self):
        return len(self.paths)

    def describe(self, j):
        return self.paths[j]

    def load(self, j):
        return load_sample(self.paths[j])


def make_source(entry, height, resolve):
    """entry: {"type": ..., "weight": w, paths...}; resolve(p) makes a config path absolute."""
    t = entry["type"]
    if t == "pagc-synth":
        return SynthSource(resolve(entry["dir"]))
    if t in ("structured3d", "stanford2d3d", "matterport3d"):
        make = {"structured3d": structured3d, "stanford2d3d": stanford2d3d,
                "matterport3d": matterport3d}[t]
        return make(resolve(entry["root"]), resolve(entry["list"]), height,
                    entry.get("max_depth_m", 10.0))
    if t == "zind":
        part = entry.get("partition")
        return ZindDataset(resolve(entry["root"]), height, tours=entry.get("tours"),
                           partition_file=resolve(part) if part else None,
                           split=entry.get("split"), layout=entry.get("layout", "layout_visible"),
                           allow_sloped_ceiling=entry.get("allow_sloped_ceiling", False))
    if t == "matterport_layout":
        return MatterportLayoutDataset(resolve(entry["root"]), resolve(entry["list"]), height,
                                       image_dir=entry.get("image_dir", "image_up"),
                                       label_dir=entry.get("label_dir", "label_data"),
                                       image_ext=entry.get("image_ext", ".png"))
    raise ValueError(f"unknown data source type {t!r} (pagc-synth, structured3d, stanford2d3d, "
                     f"matterport3d, zind, matterport_layout)")


class MixedDataset(torch.utils.data.Dataset):
    """sources, weights: as above. epoch_size: items per epoch (default: the sources' total).
    geometric: roll + flip; photometric: the photometric_augment config, or None (off; what
    validation uses). cache: keep loaded samples in memory (decoding dominates otherwise).
    in_order: item i is the i-th sample of the sources one after the other (no weights, no
    draw): what validation needs, every sample exactly once."""

    def __init__(self, sources, weights=None, seed=0, epoch_size=None, geometric=True,
                 photometric=None, cache=True, in_order=False):
        if not sources:
            raise ValueError("no data sources")
        self.sources = sources
        w = np.asarray(weights if weights is not None else [1.0] * len(sources), np.float64)
        if len(w) != len(sources) or np.any(w < 0) or w.sum() <= 0:
            raise ValueError(f"source weights {list(w)} must be >= 0, one per source, not all 0")
        self.p = w / w.sum()
        self.seed = seed
        self.in_order = in_order or len(sources) == 1
        self.offsets = np.cumsum([0] + [len(s) for s in sources])
        self.size = int(self.offsets[-1]) if in_order else int(epoch_size or self.offsets[-1])
        self.geometric, self.photometric = geometric, photometric
        self.cache = {} if cache else None
        self.epoch = 0

    def __len__(self):
        return self.size

    def _load(self, k, j):
        if self.cache is None:
            return self.sources[k].load(j)
        if (k, j) not in self.cache:
            self.cache[(k, j)] = self.sources[k].load(j)
        return self.cache[(k, j)]

    def pick(self, i, rng):
        """(source, sample) of item i: in order (one source, or in_order), else by weight."""
        if self.in_order:
            i %= int(self.offsets[-1])
            k = int(np.searchsorted(self.offsets, i, side="right")) - 1
            return k, i - int(self.offsets[k])
        k = int(rng.choice(len(self.sources), p=self.p))
        return k, int(rng.integers(len(self.sources[k])))

    def sample(self, i):
        """Item i of the current epoch as numpy arrays (before to_tensors)."""
        rng = np.random.default_rng((self.seed, self.epoch, i))
        k, j = self.pick(i, rng)
        s = self._load(k, j)
        if self.geometric:
            s = geometric_augment(s, rng)
        if self.photometric:
            s = dict(s, rgb=photometric_augment(s["rgb"], rng, self.photometric))
        return s

    def __getitem__(self, i):
        return to_tensors(self.sample(i))
