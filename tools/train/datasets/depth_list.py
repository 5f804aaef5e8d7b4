"""Depth-only panorama datasets read from PanoFormer's split lists (`rgb_path depth_path` per
line, paths relative to the dataset root). Only depth exists: no masks, layout or pose."""
import os

import numpy as np

from datasets.sample import empty_sample, has_mask, read_depth_png, read_pair_list, read_rgb


class DepthListDataset:
    """units_per_metre: the depth PNG's scale; max_depth_m: farther (and 0) is invalid, as in
    PanoFormer's loaders (10 m); blind_rows_frac: rows at the top and at the bottom whose depth
    is not used (Stanford2D3D's panoramas have no data there)."""

    def __init__(self, name, root, list_file, height, units_per_metre, max_depth_m=10.0,
                 blind_rows_frac=0.0):
        self.name, self.root, self.height = name, root, height
        self.units_per_metre, self.max_depth_m = units_per_metre, max_depth_m
        self.blind_rows = int(height * blind_rows_frac)
        self.pairs = read_pair_list(list_file)

    def __len__(self):
        return len(self.pairs)

    def describe(self, j):
        return os.path.join(self.root, self.pairs[j][0])

    def load(self, j):
        rgb_rel, depth_rel = self.pairs[j]
        rgb = read_rgb(os.path.join(self.root, rgb_rel), self.height)
        depth = read_depth_png(os.path.join(self.root, depth_rel), self.height,
                               self.units_per_metre, self.max_depth_m)
        if self.blind_rows:
            depth[:self.blind_rows] = 0.0
            depth[-self.blind_rows:] = 0.0
        s = empty_sample(rgb)
        s["depth"] = depth
        s["has"] = has_mask("depth") if np.any(depth > 0) else has_mask()
        return s
