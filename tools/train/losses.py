"""PAGCNet training losses (the paper's choices, issue 7).

- depth: BerHu (reverse Huber, c = 0.2·max|e| over the batch, Laina et al.) + an L1 loss on the
  horizontal and vertical gradients of the depth error (the gradient loss), valid pixels only;
- layout: HorizonNet's L1 on the two boundaries (radians) + BCE on the corner logit against the
  0.96^d target;
- masks: BCE + Dice, for the background and the irregular-region logits alike;
- pose: smooth L1 on (h_c, h_u) in metres.
total = L_depth + λ2·L_layout + λ3·L_seg + λ4·L_pose with λ2..λ4 = 1.0, 0.4, 0.6.

Mixed data (datasets/sample.py): batch["has"] (B, len(TARGETS)) says which targets each sample
has. Each term is computed over the samples that have its target only and normalised by them
(the depth terms by their valid pixels, the others by the number of such samples), so a batch
of half depth-only, half layout-only samples gives each term the same scale as a batch where
every sample has it. A term no sample of the batch has is 0 (still on the graph, so backward
works); parts["n_<target>"] says how many samples had each target.
"""
import torch
import torch.nn.functional as F

from datasets.sample import TARGETS

LAMBDA_LAYOUT = 1.0
LAMBDA_SEG = 0.4
LAMBDA_POSE = 0.6


def berhu(pred, gt, valid):
    e = (pred - gt).abs()[valid]
    if e.numel() == 0:
        return pred.sum() * 0.0
    c = (0.2 * e.max()).detach().clamp_min(1e-6)
    l2 = (e * e + c * c) / (2.0 * c)
    return torch.where(e <= c, e, l2).mean()


def gradient_loss(pred, gt, valid):
    """L1 of the error's finite differences along x (circular: the seam is continuous) and y."""
    e = pred - gt
    vx = valid & torch.roll(valid, -1, dims=-1)
    dx = (torch.roll(e, -1, dims=-1) - e).abs()
    vy = valid[..., 1:, :] & valid[..., :-1, :]
    dy = (e[..., 1:, :] - e[..., :-1, :]).abs()
    n = vx.sum() + vy.sum()
    if n == 0:
        return pred.sum() * 0.0
    return (dx[vx].sum() + dy[vy].sum()) / n


def depth_loss(pred, gt, has=None):
    """has: (B,) bool, the samples with depth (None: all)."""
    valid = gt > 0
    if has is not None:
        valid = valid & has.view(-1, *([1] * (gt.dim() - 1)))
    return berhu(pred, gt, valid) + gradient_loss(pred, gt, valid)


def masked_mean(per_sample, has):
    """Mean of per_sample (B,) over the samples with has (B,) bool; 0 on the graph if none."""
    if has is None:
        return per_sample.mean()
    m = has.to(per_sample.dtype)
    n = m.sum()
    if n == 0:
        return per_sample.sum() * 0.0
    return (per_sample * m).sum() / n


def layout_loss(layout, bon_gt, cor_gt, has=None):
    """layout: (B, 3, W) = [corner logit, phi_c, phi_f]; has: (B,) bool or None."""
    l_bon = masked_mean((layout[:, 1:3] - bon_gt).abs().mean((1, 2)), has)
    bce = F.binary_cross_entropy_with_logits(layout[:, 0], cor_gt, reduction="none")
    l_cor = masked_mean(bce.mean(1), has)
    return l_bon + l_cor, l_bon, l_cor


def bce_dice_per_sample(logit, gt, eps=1.0):
    bce = F.binary_cross_entropy_with_logits(logit, gt, reduction="none").flatten(1).mean(1)
    p = torch.sigmoid(logit).flatten(1)
    g = gt.flatten(1)
    dice = 1.0 - (2.0 * (p * g).sum(1) + eps) / (p.sum(1) + g.sum(1) + eps)
    return bce + dice


def bce_dice(logit, gt, eps=1.0, has=None):
    return masked_mean(bce_dice_per_sample(logit, gt, eps), has)


def seg_loss(z_bg, z_ir, bg, ir, has_bg=None, has_ir=None):
    return bce_dice(z_bg, bg, has=has_bg) + bce_dice(z_ir, ir, has=has_ir)


def pose_loss(pose, gt, has=None):
    per = F.smooth_l1_loss(pose, gt, beta=0.1, reduction="none").mean(1)
    return masked_mean(per, has)


def target_masks(batch):
    """{target name: (B,) bool} from batch["has"]; all True when the batch has no "has"."""
    B = batch["rgb"].shape[0]
    has = batch.get("has")
    if has is None:
        has = torch.ones(B, len(TARGETS), device=batch["rgb"].device)
    return {t: has[:, k] > 0.5 for k, t in enumerate(TARGETS)}


def total_loss(pred, batch, layout_only=False):
    """Returns (total, dict of parts as floats). layout_only: the layout pre-training phase.
    parts also holds n_<target>: how many samples of the batch had that target."""
    m = target_masks(batch)
    parts = {}
    l_lay, l_bon, l_cor = layout_loss(pred["layout"], batch["bon"], batch["cor"], m["layout"])
    parts.update(layout=l_lay, bon=l_bon, cor=l_cor)
    if layout_only:
        total = LAMBDA_LAYOUT * l_lay
    else:
        l_d = depth_loss(pred["depth"], batch["depth"], m["depth"])
        l_s = seg_loss(pred["seg_bg"], pred["seg_ir"], batch["bg"], batch["ir"], m["bg"], m["ir"])
        l_p = pose_loss(pred["pose"], batch["pose"], m["pose"])
        parts.update(depth=l_d, seg=l_s, pose=l_p)
        total = l_d + LAMBDA_LAYOUT * l_lay + LAMBDA_SEG * l_s + LAMBDA_POSE * l_p
    parts["total"] = total
    out = {k: float(v.detach()) for k, v in parts.items()}
    for t, mask in m.items():
        out["n_" + t] = int(mask.sum())
    return total, out
