"""Tiny datasets in each real dataset's own folder layout, written by the tests into a temp dir
(synthetic content; no dataset file is copied). Also the shared test set-up: import paths,
the torch check and where ../shared/data is."""
import json
import os
import sys
import unittest

import numpy as np
from PIL import Image

TRAIN_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(os.path.dirname(TRAIN_DIR))
sys.path.insert(0, os.path.join(ROOT, "tools", "reference"))
sys.path.insert(0, TRAIN_DIR)


def have_torch():
    try:
        import torch  # noqa: F401
        return True
    except ImportError:
        return False


def require_torch(case):
    """Class decorator: skip, saying why, when this python has no torch."""
    if have_torch():
        return case
    print(f"{case.__name__}: SKIPPED, {sys.executable} has no torch (use /usr/bin/python3)")
    return unittest.skip(f"{sys.executable} has no torch")(case)


def shared_data_dir():
    """../shared/data beside the project ($PAGC_SHARED_DIR/data under ctest), or None."""
    base = os.environ.get("PAGC_SHARED_DIR", os.path.join(ROOT, "..", "shared"))
    d = os.path.join(base, "data")
    return d if os.path.isdir(d) else None


def synth_binary():
    """pagc-synth: $PAGC_SYNTH, $PAGC_BINARY_DIR/bin or <root>/build/bin; None if absent."""
    cands = [os.environ.get("PAGC_SYNTH")]
    if os.environ.get("PAGC_BINARY_DIR"):
        cands.append(os.path.join(os.environ["PAGC_BINARY_DIR"], "bin", "pagc-synth"))
    cands.append(os.path.join(ROOT, "build", "bin", "pagc-synth"))
    for c in cands:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def require_synth(test):
    """pagc-synth's path. Under ctest (PAGC_BINARY_DIR set) a missing binary fails the test
    (the build should have made it); run by hand, the test skips and says why."""
    synth = synth_binary()
    if synth is not None:
        return synth
    why = ("no pagc-synth binary ($PAGC_SYNTH, $PAGC_BINARY_DIR/bin, build/bin): "
           "cmake --build build --target pagc_synth")
    if os.environ.get("PAGC_BINARY_DIR"):
        test.fail(why)
    print(f"{test.id()}: SKIPPED, {why}")
    test.skipTest(why)


def write_rgb(path, H, seed=0):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    rng = np.random.default_rng(seed)
    Image.fromarray(rng.integers(0, 256, (H, 2 * H, 3), dtype=np.uint8)).save(path)


def write_depth_u16(path, values):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    Image.fromarray(np.asarray(values, np.uint16)).save(path)


def depth_pattern_m(H):
    """A depth map in metres: 1..4 m in column bands, one invalid (0) pixel, one beyond 10 m."""
    d = np.tile(np.repeat(np.asarray([1.0, 2.0, 3.0, 4.0]), H // 2), (H, 1)).astype(np.float64)
    d[1, 1] = 0.0
    d[2, 2] = 12.0
    return d


def make_depth_list_dataset(root, rel_rgb, rel_depth, units_per_metre, H, n=2, list_name="train.txt"):
    """Writes n rgb/depth pairs at the relative paths (formatted with k) and the list file."""
    lines = []
    for k in range(n):
        r, d = rel_rgb.format(k=k), rel_depth.format(k=k)
        write_rgb(os.path.join(root, r), H, seed=k)
        write_depth_u16(os.path.join(root, d), np.round(depth_pattern_m(H) * units_per_metre))
        lines.append(f"{r} {d}")
    path = os.path.join(root, list_name)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


# ZInD fixture: one floor, local units with the camera height 1; m = scale * mpc = 1.5.
ZIND_SCALE, ZIND_MPC = 0.5, 3.0
ZIND_RECT_LOCAL = [[-1.0, -0.5], [2.0, -0.5], [2.0, 1.5], [-1.0, 1.5]]  # (x, y), camera at 0
ZIND_CEILING_LOCAL = 1.8


def zind_pano(image_path, vertices, flat=True, inside=True):
    lay = {"vertices": vertices, "doors": [], "windows": [], "openings": []}
    return {"camera_height": 1.0, "ceiling_height": ZIND_CEILING_LOCAL, "image_path": image_path,
            "floor_plan_transformation": {"scale": ZIND_SCALE, "rotation": 30.0,
                                          "translation": [4.0, -2.0]},
            "is_inside": inside, "is_primary": True, "is_ceiling_flat": flat,
            "layout_raw": lay, "layout_visible": lay, "layout_complete": lay}


def make_zind_tour(root, tour, H):
    """Tour with pano_1 (the rectangle), pano_2 (sloped ceiling), pano_3 (not inside) and
    pano_4 (listed, no image file). Returns the tour folder."""
    d = os.path.join(root, tour)
    panos = {}
    for k, (flat, inside, image) in enumerate([(True, True, True), (False, True, True),
                                                (True, False, True), (True, True, False)], 1):
        rel = f"panos/floor_01_partial_room_01_pano_{k}.jpg"
        if image:
            os.makedirs(os.path.join(d, "panos"), exist_ok=True)
            rng = np.random.default_rng(k)
            Image.fromarray(rng.integers(0, 256, (H, 2 * H, 3), dtype=np.uint8)).save(
                os.path.join(d, rel), quality=95)
        panos[f"pano_{k}"] = zind_pano(rel, ZIND_RECT_LOCAL, flat, inside)
    j = {"scale_meters_per_coordinate": {"floor_01": ZIND_MPC},
         "merger": {"floor_01": {"complete_room_01": {"partial_room_01": panos}}},
         "redraw": {}, "floorplan_to_redraw_transformation": {}}
    with open(os.path.join(d, "zind_data.json"), "w") as f:
        json.dump(j, f)
    return d


# MatterportLayout fixture: a rectangle in the annotation's frame (y up, camera at 1.6).
MPL_CAMERA, MPL_LAYOUT_HEIGHT = 1.6, 2.9
MPL_RECT_XZ = [(2.0, -1.0), (2.0, 3.0), (-1.5, 3.0), (-1.5, -1.0)]


def make_matterport_layout(root, H, scene="sceneA", pano="0123abcd"):
    stem = f"{scene}_{pano}"
    write_rgb(os.path.join(root, "image_up", stem + ".png"), H)
    pts = []
    for x, z in MPL_RECT_XZ:
        u = 0.5 + np.arctan2(x, -z) / (2 * np.pi)  # the dataset's own coords[0]
        pts.append({"coords": [float(u % 1.0), 0.5], "id": 0, "xyz": [x, 0.0, z]})
    walls = [{"id": 0, "pointsIdx": [k, (k + 1) % 4], "normal": [0, 0, 0],
              "planeEquation": [0, 0, 0, 0], "width": 1.0} for k in range(4)]
    j = {"cameraHeight": MPL_CAMERA, "layoutHeight": MPL_LAYOUT_HEIGHT,
         "layoutObj2ds": {"num": 0, "obj2ds": []},
         "layoutPoints": {"num": 4, "points": pts}, "layoutWalls": {"num": 4, "walls": walls},
         "panoId": pano}
    os.makedirs(os.path.join(root, "label_data"), exist_ok=True)
    with open(os.path.join(root, "label_data", stem + "_label.json"), "w") as f:
        json.dump(j, f)
    lst = os.path.join(root, "mp3d_train.txt")
    with open(lst, "w") as f:
        f.write(f"{scene} {pano}\n")
    return lst
