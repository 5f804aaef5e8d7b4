"""Zillow Indoor Dataset (ZInD) in its own folder layout: one folder per tour holding
zind_data.json and panos/ (image_path in the JSON is relative to the tour folder).

Every pano of `merger` (floor → complete room → partial room → pano) with is_inside is a sample.
Its layout (layout_visible by default) is in local units with the camera height 1 and z up;
converted exactly as the C++ reader does (panorama/geometry/dataset_layouts.cpp,
parse_zind_layout): m = floor_plan_transformation.scale × scale_meters_per_coordinate[floor],
camera-frame vertices (x_c, z_c) = (−x, y)·m (ZInD's θ = atan2(−x, y)), camera height
camera_height·m, ceiling distance (ceiling_height − camera_height)·m. Targets: layout (bon, cor
from the polygon, layout_targets.py) and the metric pose; no depth or masks. A pano whose ceiling
is not flat (is_ceiling_flat false) has no ceiling plane, so its layout and pose are left out
unless allow_sloped_ceiling; a polygon that some column's ray misses (camera outside it) gives
no layout target.
"""
import json
import os

import numpy as np

from datasets.sample import empty_sample, has_mask, read_rgb
from layout_targets import layout_targets


def zind_panos(tour_dir, layout="layout_visible"):
    """[(image path, plan (N, 2) metres, camera height m, ceiling distance m, flat ceiling)]."""
    with open(os.path.join(tour_dir, "zind_data.json")) as f:
        j = json.load(f)
    out = []
    for floor, rooms in j["merger"].items():
        mpc = float(j["scale_meters_per_coordinate"][floor])
        for partials in rooms.values():
            for panos in partials.values():
                for name, p in panos.items():
                    if not p.get("is_inside", True):
                        continue
                    m = float(p["floor_plan_transformation"]["scale"]) * mpc
                    cam = float(p["camera_height"])
                    v = np.asarray(p[layout]["vertices"], np.float64)
                    plan = np.stack([-v[:, 0] * m, v[:, 1] * m], axis=1)
                    out.append({"pano": name, "image": os.path.join(tour_dir, p["image_path"]),
                                "plan": plan, "camera_height": cam * m,
                                "ceiling_distance": (float(p["ceiling_height"]) - cam) * m,
                                "flat_ceiling": bool(p.get("is_ceiling_flat", True))})
    return out


def list_tours(root, tours=None, partition_file=None, split=None):
    """Tour folders: the named ones, those of ZInD's zind_partition.json split, or every folder
    under root with a zind_data.json."""
    if partition_file:
        with open(partition_file) as f:
            tours = json.load(f)[split]
    if tours is None:
        tours = sorted(n for n in os.listdir(root)
                       if os.path.isfile(os.path.join(root, n, "zind_data.json")))
    dirs = [os.path.join(root, t) for t in tours]
    missing = [d for d in dirs if not os.path.isfile(os.path.join(d, "zind_data.json"))]
    if missing:
        raise ValueError(f"ZInD: no zind_data.json in {missing[:3]}"
                         + (f" and {len(missing) - 3} more" if len(missing) > 3 else ""))
    return dirs


class ZindDataset:
    name = "zind"

    def __init__(self, root, height, tours=None, partition_file=None, split=None,
                 layout="layout_visible", allow_sloped_ceiling=False):
        self.height, self.allow_sloped_ceiling = height, allow_sloped_ceiling
        self.items = []
        found = []
        for d in list_tours(root, tours, partition_file, split):
            found += zind_panos(d, layout)
        # A tour's JSON lists every pano; a partial copy of a tour (some panos/ files absent)
        # is read as what it holds, and says so.
        self.items = [it for it in found if os.path.isfile(it["image"])]
        self.missing_images = len(found) - len(self.items)
        if self.missing_images:
            print(f"ZInD: {self.missing_images} of {len(found)} panos under {root} have no "
                  f"image file; reading the other {len(self.items)}", flush=True)
        if not self.items:
            raise ValueError(f"ZInD: no inside panoramas under {root}")

    def __len__(self):
        return len(self.items)

    def describe(self, j):
        return self.items[j]["image"]

    def load(self, j):
        it = self.items[j]
        s = empty_sample(read_rgb(it["image"], self.height))
        if not (it["flat_ceiling"] or self.allow_sloped_ceiling):
            return s
        present = ["pose"]
        s["pose"] = np.asarray([it["camera_height"], it["ceiling_distance"]], np.float32)
        lay = layout_targets(it["plan"], it["camera_height"], it["ceiling_distance"],
                             2 * self.height)
        if lay is not None:
            s["bon"], s["cor"] = lay
            present.append("layout")
        s["has"] = has_mask(*present)
        return s
