"""The PAGCNet reference model, initialised for training.

Initialisation follows the modules the network is built from: PanoFormer's `_init_weights`
(Linear weights trunc-normal std 0.02, biases 0; LayerNorm 1/0), PyTorch defaults for convs.
Output biases start where the targets are, so the first steps do not spend themselves on
offsets: HorizonNet's boundary init (phi_c -0.478 rad, phi_f +0.425 rad) on `pred_bon` (which
then carries a bias, as docs/spec/PAGCNET.md §2 allows), a low corner prior on `pred_cor`, a typical indoor
range on the depth output and typical heights on the pose head.
"""
import torch
import torch.nn as nn

import pagcnet

DEPTH_INIT_M = 3.0
POSE_INIT_M = (1.5, 1.2)
CORNER_INIT_LOGIT = -2.0
BON_INIT_RAD = (-0.478, 0.425)


def build_model(model_cfg):
    cfg = pagcnet.make_config(**model_cfg)
    m = pagcnet.PAGCNet(cfg)
    for mod in m.modules():
        if isinstance(mod, nn.Linear):
            nn.init.trunc_normal_(mod.weight, std=0.02)
            if mod.bias is not None:
                nn.init.zeros_(mod.bias)
        elif isinstance(mod, nn.LayerNorm):
            nn.init.ones_(mod.weight)
            nn.init.zeros_(mod.bias)
    for blk_name, blk in m.named_modules():
        if isinstance(blk, pagcnet.MultiheadSelfAttention):
            nn.init.xavier_uniform_(blk.in_proj_weight)
            nn.init.zeros_(blk.in_proj_bias)
    with torch.no_grad():
        m.output_proj.proj[0].bias.fill_(DEPTH_INIT_M)
        mod = m.layout.modalities[0]
        mod.pred_bon = nn.Conv1d(mod.pred_bon.in_channels, 2, 1, bias=True)
        mod.pred_cor = nn.Conv1d(mod.pred_cor.in_channels, 1, 1, bias=True)
        for conv in (mod.pred_bon, mod.pred_cor):
            conv.weight.mul_(0.1)
        mod.pred_bon.bias.copy_(torch.tensor(BON_INIT_RAD))
        mod.pred_cor.bias.fill_(CORNER_INIT_LOGIT)
        m.pose.head[2].bias.copy_(torch.tensor(POSE_INIT_M))
    return m
