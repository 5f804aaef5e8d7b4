"""train.py end to end on a tiny network and tiny real-dataset fixtures (Structured3D depth-only
mixed with ZInD layout + pose, photometric augmentation on): a run stopped at step 2 and
resumed to step 4 ends with exactly the weights of an uninterrupted 4-step run, and the losses
saw both kinds of sample. About 30 s on 2 CPU threads."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import fixtures as fx
from fixtures import require_torch

H = 32  # the tiny network's input height; the fixtures are read (resized) at it

TINY_CONFIG = {
    "model": {"img_h": H, "embed_dim": 8, "layout_dim": 32,
              "transen": {"layers": 1, "heads": 2, "ffn": 32}, "pose_hidden": 16,
              "depths": [1] * 9},
    "augment": {"geometric": True, "photometric": {
        "colour_jitter": {"p": 0.8, "brightness": 0.3, "contrast": 0.3, "saturation": 0.3,
                          "hue": 0.04},
        "noise": {"p": 0.5, "gaussian_std": [0.0, 0.02], "shot": [0.0, 0.01]},
        "jpeg": {"p": 0.5, "quality": [30, 95]},
        "erasing": {"p": 0.5, "max_count": 2, "area": [0.01, 0.03], "aspect": [0.5, 2.0],
                    "fill": ["noise", "mean"]}}},
    "train": {"hours": 1.0, "batch": 2, "lr": 4e-4, "weight_decay": 0.0, "clip_grad": 1.0,
              "layout_pretrain_frac": 0.25, "seed": 7, "log_every": 1,
              "checkpoint_minutes": 1000},
    "export": {"dtype": "F32"},
}


@require_torch
class Resume(unittest.TestCase):
    def run_train(self, cfg_path, out, *extra):
        cmd = [sys.executable, os.path.join(fx.TRAIN_DIR, "train.py"), "--config", cfg_path,
               "--out", out, "--steps", "4", "--device", "cpu", "--threads", "2", *extra]
        print("  $", " ".join(cmd), flush=True)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout[-2000:] + r.stderr[-4000:])
        return r.stdout

    def test_stop_and_resume_equals_uninterrupted(self):
        import torch
        with tempfile.TemporaryDirectory() as tmp:
            s3d = os.path.join(tmp, "structured3d")
            lst = fx.make_depth_list_dataset(
                s3d, "scene_0000{k}/2D_rendering/1/panorama/full/rgb_rawlight.png",
                "scene_0000{k}/2D_rendering/1/panorama/full/depth.png", 1000.0, H, n=4)
            zind = os.path.join(tmp, "zind")
            for t in ("0001", "0002"):
                fx.make_zind_tour(zind, t, H)
            cfg = dict(TINY_CONFIG, data={
                "sources": [
                    {"type": "structured3d", "root": s3d, "list": lst, "weight": 1.0},
                    {"type": "zind", "root": zind, "weight": 1.0}],
                "val_sources": [
                    {"type": "zind", "root": zind, "tours": ["0001"]},
                    {"type": "structured3d", "root": s3d, "list": lst}],
                "epoch_size": 6})
            cfg_path = os.path.join(tmp, "tiny.json")
            with open(cfg_path, "w") as f:
                json.dump(cfg, f)
            straight, split = os.path.join(tmp, "straight"), os.path.join(tmp, "split")
            self.run_train(cfg_path, straight)
            self.run_train(cfg_path, split, "--stop-at-step", "2")
            ck2 = torch.load(os.path.join(split, "checkpoint.pt"))
            self.assertEqual(ck2["step"], 2)
            self.assertEqual(ck2["data"], {"epoch": 0, "pos": 4})
            out = self.run_train(cfg_path, split, "--resume")
            self.assertIn("resumed at step 2", out)
            a = torch.load(os.path.join(straight, "checkpoint.pt"))
            b = torch.load(os.path.join(split, "checkpoint.pt"))
            self.assertEqual((a["step"], b["step"]), (4, 4))
            self.assertEqual(a["data"], b["data"])
            diff = max(float((a["model"][k].float() - b["model"][k].float()).abs().max())
                       for k in a["model"])
            self.assertLessEqual(diff, 1e-6)  # measured 0: the same batches, the same steps
            # the mixed batches reached the losses with their masks
            steps = [json.loads(line) for line in open(os.path.join(straight, "train_log.jsonl"))]
            counts = [r["targets"] for r in steps if r.get("event") == "step"]
            self.assertEqual(len(counts), 4)
            self.assertGreater(sum(c["n_depth"] for c in counts), 0)
            self.assertGreater(sum(c["n_layout"] for c in counts), 0)
            self.assertEqual(sum(c["n_bg"] for c in counts), 0)  # neither dataset has masks
            ckpt = [r for r in steps if r.get("event") == "checkpoint"][-1]
            self.assertIn("exported_val", ckpt)
            self.assertGreater(ckpt["val"]["n_pose"], 0)
            self.assertTrue(os.path.isfile(os.path.join(split, "model.safetensors")))


if __name__ == "__main__":
    unittest.main()
