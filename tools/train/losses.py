"""PAGCNet training losses (the paper's choices, issue 7).

- depth: BerHu (reverse Huber, c = 0.2·max|e| over the batch, Laina et al.) + an L1 loss on the
  horizontal and vertical gradients of the depth error (the gradient loss), valid pixels only;
- layout: HorizonNet's L1 on the two boundaries (radians) + BCE on the corner logit against the
  0.96^d target;
- masks: BCE + Dice, for the background and the irregular-region logits alike;
- pose: smooth L1 on (h_c, h_u) in metres.
total = L_depth + λ2·L_layout + λ3·L_seg + λ4·L_pose with λ2..λ4 = 1.0, 0.4, 0.6.
"""
import torch
import torch.nn.functional as F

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


def depth_loss(pred, gt):
    valid = gt > 0
    return berhu(pred, gt, valid) + gradient_loss(pred, gt, valid)


def layout_loss(layout, bon_gt, cor_gt):
    """layout: (B, 3, W) = [corner logit, phi_c, phi_f]."""
    l_bon = F.l1_loss(layout[:, 1:3], bon_gt)
    l_cor = F.binary_cross_entropy_with_logits(layout[:, 0], cor_gt)
    return l_bon + l_cor, l_bon, l_cor


def bce_dice(logit, gt, eps=1.0):
    bce = F.binary_cross_entropy_with_logits(logit, gt)
    p = torch.sigmoid(logit).flatten(1)
    g = gt.flatten(1)
    dice = 1.0 - (2.0 * (p * g).sum(1) + eps) / (p.sum(1) + g.sum(1) + eps)
    return bce + dice.mean()


def seg_loss(z_bg, z_ir, bg, ir):
    return bce_dice(z_bg, bg) + bce_dice(z_ir, ir)


def pose_loss(pose, gt):
    return F.smooth_l1_loss(pose, gt, beta=0.1)


def total_loss(pred, batch, layout_only=False):
    """Returns (total, dict of parts as floats). layout_only: the layout pre-training phase."""
    parts = {}
    l_lay, l_bon, l_cor = layout_loss(pred["layout"], batch["bon"], batch["cor"])
    parts.update(layout=l_lay, bon=l_bon, cor=l_cor)
    if layout_only:
        total = LAMBDA_LAYOUT * l_lay
    else:
        l_d = depth_loss(pred["depth"], batch["depth"])
        l_s = seg_loss(pred["seg_bg"], pred["seg_ir"], batch["bg"], batch["ir"])
        l_p = pose_loss(pred["pose"], batch["pose"])
        parts.update(depth=l_d, seg=l_s, pose=l_p)
        total = l_d + LAMBDA_LAYOUT * l_lay + LAMBDA_SEG * l_s + LAMBDA_POSE * l_p
    parts["total"] = total
    return total, {k: float(v.detach()) for k, v in parts.items()}
