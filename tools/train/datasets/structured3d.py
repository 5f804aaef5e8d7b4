"""Structured3D panoramas (full/rgb_rawlight.png + full/depth.png per room view) from a
PanoFormer-style split list. Depth PNG: uint16 millimetres (metres = value / 1000), 0 invalid."""
from datasets.depth_list import DepthListDataset

DEPTH_UNITS_PER_METRE = 1000.0


def structured3d(root, list_file, height, max_depth_m=10.0):
    return DepthListDataset("structured3d", root, list_file, height, DEPTH_UNITS_PER_METRE,
                            max_depth_m)
