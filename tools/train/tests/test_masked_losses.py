"""losses.py with per-sample target masks: with every target present it is the unmasked loss;
a sample without a target has no influence on that term; each term is normalised by the
samples that have it; a term nobody has is 0 and backward still works."""
import unittest

import fixtures  # noqa: F401
from fixtures import require_torch

B, H, W = 4, 8, 16


def make(seed, has=None):
    import torch
    g = torch.Generator().manual_seed(seed)
    r = lambda *s: torch.rand(*s, generator=g)  # noqa: E731
    pred = {"layout": r(B, 3, W) - 0.5, "depth": 1 + 3 * r(B, H, W),
            "seg_bg": r(B, H, W) * 4 - 2, "seg_ir": r(B, H, W) * 4 - 2, "pose": 1 + r(B, 2)}
    for v in pred.values():
        v.requires_grad_(True)
    batch = {"rgb": r(B, 3, H, W), "depth": 1 + 3 * r(B, H, W), "bg": (r(B, H, W) > 0.5).float(),
             "ir": (r(B, H, W) > 0.8).float(), "bon": r(B, 2, W) - 0.5, "cor": r(B, W),
             "pose": 1 + r(B, 2)}
    batch["depth"][:, 0, :3] = 0.0  # some invalid pixels
    if has is not None:
        batch["has"] = torch.tensor(has, dtype=torch.float32)
    return pred, batch


def old_total(pred, batch):
    """The loss before masks (the paper's, every target present), written out here."""
    import torch.nn.functional as F
    from losses import LAMBDA_LAYOUT, LAMBDA_POSE, LAMBDA_SEG, berhu, gradient_loss
    valid = batch["depth"] > 0
    l_d = berhu(pred["depth"], batch["depth"], valid) + gradient_loss(pred["depth"], batch["depth"], valid)
    l_lay = F.l1_loss(pred["layout"][:, 1:3], batch["bon"]) + \
        F.binary_cross_entropy_with_logits(pred["layout"][:, 0], batch["cor"])

    def bce_dice(z, g, eps=1.0):
        import torch
        p = torch.sigmoid(z).flatten(1)
        gg = g.flatten(1)
        return F.binary_cross_entropy_with_logits(z, g) + \
            (1 - (2 * (p * gg).sum(1) + eps) / (p.sum(1) + gg.sum(1) + eps)).mean()
    l_s = bce_dice(pred["seg_bg"], batch["bg"]) + bce_dice(pred["seg_ir"], batch["ir"])
    l_p = F.smooth_l1_loss(pred["pose"], batch["pose"], beta=0.1)
    return l_d + LAMBDA_LAYOUT * l_lay + LAMBDA_SEG * l_s + LAMBDA_POSE * l_p


def subset(d, idx):
    return {k: v[idx] for k, v in d.items()}


@require_torch
class MaskedLosses(unittest.TestCase):
    def test_all_present_equals_unmasked(self):
        from losses import total_loss
        pred, batch = make(0)
        want = float(old_total(pred, batch))
        got_none, parts = total_loss(pred, batch)
        self.assertAlmostEqual(float(got_none), want, places=5)
        got_ones, _ = total_loss(pred, dict(batch, has=__import__("torch").ones(B, 5)))
        self.assertAlmostEqual(float(got_ones), want, places=5)
        self.assertEqual(parts["n_depth"], B)

    def test_missing_targets_have_no_influence_and_normalise_by_present(self):
        from losses import total_loss
        # TARGETS order: depth, bg, ir, layout, pose. Samples 0, 1 depth-only; 2, 3 layout+pose.
        has = [[1, 0, 0, 0, 0], [1, 0, 0, 0, 0], [0, 0, 0, 1, 1], [0, 0, 0, 1, 1]]
        pred, batch = make(1, has)
        _, parts = total_loss(pred, batch)
        # scramble every target a sample does not have: nothing may change
        b2 = dict(batch)
        b2["depth"] = batch["depth"].clone()
        b2["depth"][2:] = 100.0
        b2["bon"] = batch["bon"].clone()
        b2["bon"][:2] = 5.0
        b2["pose"] = batch["pose"].clone()
        b2["pose"][:2] = -7.0
        b2["bg"] = 1 - batch["bg"]
        _, parts2 = total_loss(pred, b2)
        for k in ("depth", "layout", "pose", "seg", "total"):
            self.assertAlmostEqual(parts[k], parts2[k], places=6, msg=k)
        # each term equals the unmasked term on the samples that have it
        from losses import depth_loss, layout_loss, pose_loss
        d_only = subset(batch, slice(0, 2))
        p_d = subset(pred, slice(0, 2))
        self.assertAlmostEqual(parts["depth"], float(depth_loss(p_d["depth"], d_only["depth"])),
                               places=5)
        l_only = subset(batch, slice(2, 4))
        p_l = subset(pred, slice(2, 4))
        self.assertAlmostEqual(parts["layout"], float(layout_loss(p_l["layout"], l_only["bon"],
                                                                   l_only["cor"])[0]), places=5)
        self.assertAlmostEqual(parts["pose"], float(pose_loss(p_l["pose"], l_only["pose"])),
                               places=6)
        self.assertEqual(parts["seg"], 0.0)  # nobody has masks
        self.assertEqual((parts["n_depth"], parts["n_layout"], parts["n_bg"]), (2, 2, 0))

    def test_no_sample_with_a_target_gives_zero_and_finite_gradients(self):
        import torch
        from losses import total_loss
        pred, batch = make(2, [[0, 0, 0, 1, 0]] * B)  # layout only
        total, parts = total_loss(pred, batch)
        self.assertEqual((parts["depth"], parts["seg"], parts["pose"]), (0.0, 0.0, 0.0))
        total.backward()
        for k, v in pred.items():
            self.assertTrue(torch.isfinite(v.grad).all(), k)
        self.assertEqual(float(pred["depth"].grad.abs().sum()), 0.0)
        self.assertEqual(float(pred["pose"].grad.abs().sum()), 0.0)
        self.assertGreater(float(pred["layout"].grad.abs().sum()), 0.0)


if __name__ == "__main__":
    unittest.main()
