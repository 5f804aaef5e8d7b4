"""Stanford2D3D panoramas (area_N/pano/rgb/*_rgb.png, area_N/pano/depth/*_depth.png) from
PanoFormer's split lists. Depth PNG: uint16, metres = value / 512 (65535 = no data, beyond any
max depth); PanoFormer's loader also leaves the top and bottom 15 % of rows out of the loss (the
panoramas have no data there), and so does this reader."""
from datasets.depth_list import DepthListDataset

DEPTH_UNITS_PER_METRE = 512.0
BLIND_ROWS_FRAC = 0.15


def stanford2d3d(root, list_file, height, max_depth_m=10.0):
    return DepthListDataset("stanford2d3d", root, list_file, height, DEPTH_UNITS_PER_METRE,
                            max_depth_m, blind_rows_frac=BLIND_ROWS_FRAC)
