"""Matterport3D equirectangular panoramas (UniFuse's stitching, as PanoFormer uses) from a
PanoFormer-style split list. Depth PNG: uint16, metres = value / 4000, 0 invalid."""
from datasets.depth_list import DepthListDataset

DEPTH_UNITS_PER_METRE = 4000.0


def matterport3d(root, list_file, height, max_depth_m=10.0):
    return DepthListDataset("matterport3d", root, list_file, height, DEPTH_UNITS_PER_METRE,
                            max_depth_m)
