"""MatterportLayout (Zou et al.'s layout annotation of Matterport3D) in its own folder layout:
image_up/<scene>_<pano>.png (the upright panoramas), label_data/<scene>_<pano>_label.json
(PanoAnnotator JSON) and a split list (mp3d_train.txt: `scene pano` per line).

Converted exactly as the C++ reader does (panorama/geometry/dataset_layouts.cpp,
parse_matterport_layout): layoutPoints.points[].xyz with y up and u = 0.5 + atan2(x, −z)/(2π),
so the camera-frame vertex is (x_c, z_c) = (x, −z); the polygon's order is
layoutWalls.walls[].pointsIdx[0]; the floor is cameraHeight below the camera and the ceiling
layoutHeight − cameraHeight above it. The dataset normalises every room to a 1.6 m camera, so
the heights are not metric: the layout target (angles only) is real, the pose target is not
and is left out.
"""
import json
import os

import numpy as np

from datasets.sample import empty_sample, has_mask, read_pair_list, read_rgb
from layout_targets import layout_targets


def read_matterport_layout(path):
    """(plan (N, 2), camera height, ceiling distance) in the file's (normalised) unit."""
    with open(path) as f:
        j = json.load(f)
    cam = float(j["cameraHeight"])
    pts = [(float(p["xyz"][0]), -float(p["xyz"][2])) for p in j["layoutPoints"]["points"]]
    plan = np.asarray([pts[int(w["pointsIdx"][0])] for w in j["layoutWalls"]["walls"]],
                      np.float64)
    if len(plan) < 3 or not np.all(np.isfinite(plan)):
        raise ValueError(f"MatterportLayout file {path}: fewer than 3 finite walls")
    return plan, cam, float(j["layoutHeight"]) - cam


class MatterportLayoutDataset:
    name = "matterport_layout"

    def __init__(self, root, list_file, height, image_dir="image_up", label_dir="label_data",
                 image_ext=".png"):
        self.height = height
        self.items = []
        for scene, pano in read_pair_list(list_file):
            stem = f"{scene}_{pano}"
            self.items.append((os.path.join(root, image_dir, stem + image_ext),
                               os.path.join(root, label_dir, stem + "_label.json")))

    def __len__(self):
        return len(self.items)

    def describe(self, j):
        return self.items[j][0]

    def load(self, j):
        image, label = self.items[j]
        s = empty_sample(read_rgb(image, self.height))
        plan, cam, ceil = read_matterport_layout(label)
        lay = layout_targets(plan, cam, ceil, 2 * self.height)
        if lay is not None:
            s["bon"], s["cor"] = lay
            s["has"] = has_mask("layout")
        return s
