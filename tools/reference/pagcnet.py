"""PyTorch reference of PAGCNet as docs/spec/PAGCNET.md defines it.

Written from the specs (docs/spec/PAGCNET.md, docs/spec/PANOFORMER.md), not from the official code. State-dict keys
are those of docs/spec/PAGCNET.md §2, so official PanoFormer checkpoints and PAGCNet exports load with
strict=True (see `PAGCNet.load_pagc_state_dict` for the two tolerated omissions: BatchNorm
`num_batches_tracked`, and the TransEn `pos` table, which is recomputed when absent).

Layout of activations between backbone modules: tokens (B, H*W, C), row-major over (h, w), as in
the official code; every conv converts to (B, C, H, W) and back.

`forward(rgb)` takes RGB in [0, 1], shape (1, 3, H, W), and returns a dict of every stage
(float32 tensors, batch dim removed): backbone stages in HWC, depth/seg in HW, 1-D decoder
intermediates in (C, W).
"""
import copy
import json
import math

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from refpoints import reference_points

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)

DEFAULT_CONFIG = {
    "img_h": 512,
    "embed_dim": 32,
    "depths": [2] * 9,
    "heads": [1, 2, 4, 8, 16, 16, 8, 4, 2],
    "mlp_ratio": 4.0,
    "input_norm": "imagenet",
    "layout_dim": 1024,
    "transen": {"layers": 1, "heads": 8, "ffn": 2048},
    "pose_hidden": 256,
}

# Fixed by HoHoNet's modules (not config): Upsample1D output width and EHC width scales.
UPSAMPLE1D_CH = 256
EHC_SCALES = (1, 2, 4, 8)
DECODERS = ("seg", "layout", "pose")


def make_config(**overrides):
    """DEFAULT_CONFIG with overrides (transen may be given partially)."""
    cfg = copy.deepcopy(DEFAULT_CONFIG)
    for k, v in overrides.items():
        if k not in cfg:
            raise KeyError(f"unknown config field {k!r}")
        if k == "transen":
            cfg["transen"].update(v)
        else:
            cfg[k] = copy.deepcopy(v)
    validate_config(cfg)
    return cfg


def validate_config(cfg):
    if cfg["img_h"] % 32 != 0 or cfg["img_h"] < 32:
        raise ValueError(f"img_h must be a positive multiple of 32, got {cfg['img_h']}")
    if len(cfg["depths"]) != 9 or len(cfg["heads"]) != 9:
        raise ValueError("depths and heads must have 9 entries")
    C = cfg["embed_dim"]
    for i, m in enumerate(cfg["heads"]):
        if stage_dims(C)[i] % m:
            raise ValueError(f"stage {i}: {stage_dims(C)[i]} channels not divisible by {m} heads")
    if cfg["layout_dim"] % cfg["transen"]["heads"]:
        raise ValueError("layout_dim must be divisible by transen.heads")
    if cfg["input_norm"] not in ("imagenet", "none"):
        raise ValueError("input_norm must be 'imagenet' or 'none'")


def config_json(cfg):
    return json.dumps(cfg, separators=(",", ":"))


def stage_dims(C):
    """Channels of the 9 block stages: enc0..3, bottleneck, dec0..3 (dec_i sees the concat)."""
    return [C, 2 * C, 4 * C, 8 * C, 16 * C, 16 * C, 8 * C, 4 * C, 2 * C]


STAGE_NAMES = ["encoderlayer_0", "encoderlayer_1", "encoderlayer_2", "encoderlayer_3", "conv",
               "decoderlayer_0", "decoderlayer_1", "decoderlayer_2", "decoderlayer_3"]


# ----------------------------------------------------------------------------- helpers

def tokens_to_chw(x, h, w):
    b, l, c = x.shape
    return x.transpose(1, 2).reshape(b, c, h, w)


def chw_to_tokens(x):
    b, c, h, w = x.shape
    return x.reshape(b, c, h * w).transpose(1, 2)


def pad_circw_zeroh(x, p=1):
    """Circular padding of p columns (W), then zero padding of p rows (H). x: (B, C, H, W)."""
    x = torch.cat([x[..., -p:], x, x[..., :p]], dim=-1)
    return F.pad(x, (0, 0, p, p))


def pano_upsample_w(x, s):
    """HoHoNet pano_upsample_w: 1-column circular halo, interpolate width ×s
    (align_corners=False), crop s columns each side. x: (B, C, W) or (B, C, H, W)."""
    if s == 1:
        return x
    x = torch.cat([x[..., -1:], x, x[..., :1]], dim=-1)
    if x.dim() == 3:
        x = F.interpolate(x, scale_factor=s, mode="linear", align_corners=False)
    else:
        x = F.interpolate(x, scale_factor=(1, s), mode="bilinear", align_corners=False)
    return x[..., s:-s]


class _GeluFunction(torch.autograd.Function):
    """Exact (erf) GELU with its derivative written out. torch 1.13's CPU GELU backward
    (Debian 12's python3-torch) returns wrong values when grad_output is strided unlike the
    input: in InputProj the tokens' permute hands it an NHWC gradient, and the result was off by
    up to 1e10, so every training step's gradient norm was garbage (and 16 % non-finite).
    Plain elementwise ops are stride-correct, so the derivative is spelled out here."""

    @staticmethod
    def forward(ctx, x):
        ctx.save_for_backward(x)
        return F.gelu(x)

    @staticmethod
    def backward(ctx, g):
        (x,) = ctx.saved_tensors
        cdf = 0.5 * (1.0 + torch.erf(x * (1.0 / math.sqrt(2.0))))
        pdf = torch.exp(-0.5 * x * x) * (1.0 / math.sqrt(2.0 * math.pi))
        return g * (cdf + x * pdf)


class GELU(nn.Module):
    """nn.GELU's forward (no parameters, so state-dict names are unchanged) with a backward that
    is correct for any gradient layout (see _GeluFunction)."""

    def forward(self, x):
        return _GeluFunction.apply(x)


class BatchNormEval(nn.Module):
    """BatchNorm with eps 1e-5 and no num_batches_tracked buffer: running statistics in eval
    mode (what the engine folds into the conv), batch statistics + momentum 0.1 updates while
    training (tools/train)."""

    def __init__(self, c):
        super().__init__()
        self.weight = nn.Parameter(torch.ones(c))
        self.bias = nn.Parameter(torch.zeros(c))
        self.register_buffer("running_mean", torch.zeros(c))
        self.register_buffer("running_var", torch.ones(c))

    def forward(self, x):
        return F.batch_norm(x, self.running_mean, self.running_var, self.weight, self.bias,
                            training=self.training, momentum=0.1, eps=1e-5)


class CircPadW(nn.Module):
    """Circular padding of p columns (the last dim), nothing else."""

    def __init__(self, p):
        super().__init__()
        self.p = p

    def forward(self, x):
        return torch.cat([x[..., -self.p:], x, x[..., :self.p]], dim=-1)


def circw_conv2d(cin, cout, k=3, p=1):
    """HoHoNet wrap_lr_pad on a Conv2d: circular pad p columns, then the conv with padding
    (p, 0), i.e. zero rows. Index 1 holds the conv, hence the `.1.weight` names."""
    return nn.Sequential(CircPadW(p), nn.Conv2d(cin, cout, k, padding=(p, 0), bias=False))


def circw_conv1d(cin, cout, k=3, p=1):
    """wrap_lr_pad on a Conv1d: circular pad p, then the conv with padding 0."""
    return nn.Sequential(CircPadW(p), nn.Conv1d(cin, cout, k, padding=0, bias=False))


# ----------------------------------------------------------------------------- backbone

class PanoSelfAttention(nn.Module):
    """PSA (docs/spec/PANOFORMER.md §2.4): 9 fixed spherical reference points + learned (row, col)
    offsets, softmax weights over the 9 points per head, bilinear sampling of k_proj(x)."""

    def __init__(self, c, heads):
        super().__init__()
        self.c, self.m = c, heads
        self.q_proj = nn.Linear(c, c)
        self.k_proj = nn.Linear(c, c)
        self.offset_proj = nn.Linear(c, heads * 9 * 2)
        self.A_proj = nn.Linear(c, heads * 9)
        self.wm_proj = nn.Linear(c, c)

    def forward(self, x, h, w, ref):
        """x: (B, L, C) layer-normed tokens; ref: (H, W, 9, 2) float32 (row, col) pixels."""
        b, l, c = x.shape
        m, dk = self.m, c // self.m
        q = self.q_proj(x)
        off = self.offset_proj(q).view(b, h, w, m, 9, 2)
        a = F.softmax(self.A_proj(q).view(b, l, m, 9), dim=-1)
        v = self.k_proj(x)
        # value map per head: (B*M, dk, H, W)
        vmap = v.view(b, h, w, m, dk).permute(0, 3, 4, 1, 2).reshape(b * m, dk, h, w)
        p = ref.view(1, h, w, 1, 9, 2) + off                         # (B, H, W, M, 9, 2)
        gx = 2.0 * p[..., 1] / max(w - 1, 1) - 1.0
        gy = 2.0 * p[..., 0] / max(h - 1, 1) - 1.0
        grid = torch.stack([gx, gy], dim=-1)                         # grid_sample wants (x, y)
        grid = grid.permute(0, 3, 1, 2, 4, 5).reshape(b * m, h * w, 9, 2)
        s = F.grid_sample(vmap, grid, mode="bilinear", padding_mode="zeros",
                          align_corners=False)                       # (B*M, dk, L, 9)
        aw = a.permute(0, 2, 1, 3).reshape(b * m, 1, l, 9)
        o = (s * aw).sum(-1)                                         # (B*M, dk, L)
        o = o.view(b, m, dk, l).permute(0, 3, 1, 2).reshape(b, l, c)
        return self.wm_proj(o)


class LeFF(nn.Module):
    """Linear → GELU → depthwise 3×3 (circular W, zero H) → GELU → Linear."""

    def __init__(self, c, hidden):
        super().__init__()
        self.linear1 = nn.Sequential(nn.Linear(c, hidden), GELU())
        self.dwconv = nn.Sequential(nn.Conv2d(hidden, hidden, 3, padding=0, groups=hidden),
                                    GELU())
        self.linear2 = nn.Sequential(nn.Linear(hidden, c))

    def forward(self, x, h, w):
        b, _, _ = x.shape
        y = self.linear1(x).view(b, h, w, -1)
        # Pad in HWC and hand the conv a channels-last view (4× faster on CPU, same maths).
        y = torch.cat([y[:, :, -1:], y, y[:, :, :1]], dim=2)      # circular W
        y = F.pad(y, (0, 0, 0, 0, 1, 1))                         # zero H
        y = self.dwconv(y.permute(0, 3, 1, 2))
        y = y.permute(0, 2, 3, 1).reshape(b, h * w, -1)
        return self.linear2(y)


class PanoformerBlock(nn.Module):
    def __init__(self, c, heads, mlp_ratio):
        super().__init__()
        self.norm1 = nn.LayerNorm(c)
        self.dattn = PanoSelfAttention(c, heads)
        self.norm2 = nn.LayerNorm(c)
        self.mlp = LeFF(c, int(c * mlp_ratio))

    def forward(self, x, h, w, ref, taps=None):
        n1 = self.norm1(x)
        a = self.dattn(n1, h, w, ref)
        y = x + a
        n2 = self.norm2(y)
        f = self.mlp(n2, h, w)
        out = y + f
        if taps is not None:
            taps.update(norm1=n1, psa=a, norm2=n2, leff=f, out=out)
        return out


class BasicPanoformerLayer(nn.Module):
    def __init__(self, c, depth, heads, mlp_ratio):
        super().__init__()
        self.blocks = nn.ModuleList([PanoformerBlock(c, heads, mlp_ratio) for _ in range(depth)])

    def forward(self, x, h, w, ref, taps0=None):
        for i, blk in enumerate(self.blocks):
            x = blk(x, h, w, ref, taps0 if i == 0 else None)
        return x


class InputProj(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.proj = nn.Sequential(nn.Conv2d(cin, cout, 3, stride=2, padding=0), GELU())

    def forward(self, x):                      # x: (B, 3, H, W) → tokens
        return chw_to_tokens(self.proj(pad_circw_zeroh(x)))


class Downsample(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv = nn.Sequential(nn.Conv2d(cin, cout, 4, stride=2, padding=0))

    def forward(self, x, h, w):
        return chw_to_tokens(self.conv(pad_circw_zeroh(tokens_to_chw(x, h, w))))


class Upsample(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.deconv = nn.Sequential(nn.ConvTranspose2d(cin, cout, 2, stride=2))

    def forward(self, x, h, w):
        return chw_to_tokens(self.deconv(tokens_to_chw(x, h, w)))


class OutputProj(nn.Module):
    """nearest ×2 → Conv3×3 with zero padding 1 on both axes, no activation."""

    def __init__(self, cin, cout):
        super().__init__()
        self.proj = nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1))

    def forward(self, x, h, w):
        y = F.interpolate(tokens_to_chw(x, h, w), scale_factor=2, mode="nearest")
        return self.proj(y)                    # (B, 1, 2h, 2w)


# ----------------------------------------------------------------------------- decoders

class Segmenter(nn.Module):
    """RGCNet Segmenter: nearest ×2 → Conv3×3 (zero pad) → BN → ReLU → Conv3×3 → 1 logit."""

    def __init__(self, c):
        super().__init__()
        self.proj = nn.Sequential(nn.Conv2d(c, c, 3, padding=1), BatchNormEval(c), nn.ReLU(),
                                  nn.Conv2d(c, 1, 3, padding=1))

    def forward(self, x_chw):
        return self.proj(F.interpolate(x_chw, scale_factor=2, mode="nearest"))


class PanoUpsampleW(nn.Module):
    def __init__(self, s):
        super().__init__()
        self.s = s

    def forward(self, x):
        return pano_upsample_w(x, self.s)


class EHC(nn.Module):
    """HoHoNet EfficientHeightReduction on pool_0..3 (c_i, h_i), width scales 1, 2, 4, 8."""

    def __init__(self, cs, hs, out_ch):
        super().__init__()
        lst = []
        for c, h, s in zip(cs, hs, EHC_SCALES):
            q = c // 4
            lst.append(nn.Sequential(
                circw_conv2d(c, q), BatchNormEval(q), nn.ReLU(), PanoUpsampleW(s),
                circw_conv2d(q, q), BatchNormEval(q), nn.ReLU(),
                nn.Conv2d(q, q, (h, 1), groups=q, bias=False)))
        self.ghc_lst = nn.ModuleList(lst)
        self.fuse = nn.Sequential(nn.Conv2d(sum(c // 4 for c in cs), out_ch, 1, bias=False),
                                  BatchNormEval(out_ch), nn.ReLU())

    def forward(self, feats):
        branches = [f(x) for f, x in zip(self.ghc_lst, feats)]          # (B, c/4, 1, W/4)
        y = self.fuse(torch.cat(branches, dim=1)).squeeze(2)             # (B, D, W/4)
        return y, [b.squeeze(2) for b in branches]


def sinusoidal_pos(d, length):
    """HoHoNet TransEn positional table (1, d, length), float32 arithmetic as torch does it:
    channel 2i = sin(p·exp(2i·(−ln 10000/d))), channel 2i+1 = cos(same)."""
    position = torch.arange(length, dtype=torch.float32).unsqueeze(1)
    div = torch.exp(torch.arange(0, d, 2, dtype=torch.float32) * (-math.log(10000.0) / d))
    pe = torch.zeros(length, d)
    pe[:, 0::2] = torch.sin(position * div)
    pe[:, 1::2] = torch.cos(position * div)
    return pe.t().unsqueeze(0).contiguous()


class MultiheadSelfAttention(nn.Module):
    """PyTorch MultiheadAttention parameter names (packed in_proj q, k, v; out_proj)."""

    def __init__(self, d, heads):
        super().__init__()
        self.d, self.h = d, heads
        self.in_proj_weight = nn.Parameter(torch.empty(3 * d, d))
        self.in_proj_bias = nn.Parameter(torch.zeros(3 * d))
        self.out_proj = nn.Linear(d, d)

    def forward(self, x):                      # x: (B, L, D)
        B, L, d = x.shape
        hd = d // self.h
        qkv = F.linear(x, self.in_proj_weight, self.in_proj_bias)
        q, k, v = qkv.split(d, dim=-1)
        q = q.view(B, L, self.h, hd).transpose(1, 2) * (1.0 / math.sqrt(hd))
        k = k.view(B, L, self.h, hd).transpose(1, 2)
        v = v.view(B, L, self.h, hd).transpose(1, 2)
        att = F.softmax(torch.matmul(q, k.transpose(-1, -2)), dim=-1)
        o = torch.matmul(att, v).transpose(1, 2).reshape(B, L, d)
        return self.out_proj(o)


class PreNormEncoderLayer(nn.Module):
    def __init__(self, d, heads, ffn):
        super().__init__()
        self.self_attn = MultiheadSelfAttention(d, heads)
        self.linear1 = nn.Linear(d, ffn)
        self.linear2 = nn.Linear(ffn, d)
        self.norm1 = nn.LayerNorm(d)
        self.norm2 = nn.LayerNorm(d)

    def forward(self, x):                      # x: (B, L, D)
        x = x + self.self_attn(self.norm1(x))
        return x + self.linear2(F.relu(self.linear1(self.norm2(x))))


class TransEnStack(nn.Module):
    def __init__(self, d, heads, ffn, layers):
        super().__init__()
        self.layers = nn.ModuleList([PreNormEncoderLayer(d, heads, ffn) for _ in range(layers)])

    def forward(self, x):
        for layer in self.layers:
            x = layer(x)
        return x


class TransEn(nn.Module):
    """HoHoNet TransEn, pre-norm, with the fixed sinusoidal table `pos` (1, D, W/4)."""

    def __init__(self, d, length, heads, ffn, layers):
        super().__init__()
        self.register_buffer("pos", sinusoidal_pos(d, length))
        self.transen = TransEnStack(d, heads, ffn, layers)

    def forward(self, x):                      # x: (B, D, L) → (B, D, L)
        x = (x + self.pos).transpose(1, 2)     # (B, L, D)
        return self.transen(x).transpose(1, 2)


def upsample1d(cin, cout):
    """HoHoNet Upsample1D: pano_upsample_w(4) → Conv1d k3 circular, no bias → BN → ReLU."""
    return nn.Sequential(PanoUpsampleW(4), circw_conv1d(cin, cout), BatchNormEval(cout), nn.ReLU())


class LayoutModality(nn.Module):
    """pred_bon / pred_cor, Conv1d k1. HoHoNet's layout config has no bias (last_bias False);
    docs/spec/PAGCNET.md allows one: `PAGCNet.load_pagc_state_dict` adds the biases when a state dict
    carries them."""

    def __init__(self, c, bias=False):
        super().__init__()
        self.pred_bon = nn.Conv1d(c, 2, 1, bias=bias)
        self.pred_cor = nn.Conv1d(c, 1, 1, bias=bias)


class LayoutDecoder(nn.Module):
    def __init__(self, cs, hs, cfg):
        super().__init__()
        d, te = cfg["layout_dim"], cfg["transen"]
        L = cfg["img_h"] * 2 // 4
        self.decoder = EHC(cs, hs, d)
        self.horizon_refine = TransEn(d, L, te["heads"], te["ffn"], te["layers"])
        # Names emb_shared_latent.{1.1,2}: index 0 is the (parameter-free) width upsample.
        self.emb_shared_latent = upsample1d(d, UPSAMPLE1D_CH)
        self.modalities = nn.ModuleList([LayoutModality(UPSAMPLE1D_CH)])

    def forward(self, feats, out=None, prefix="layout"):
        """feats: pool_0..3 (B, c_i, h_i, w_i). Returns (B, 3, W): [corner, phi_c, phi_f];
        `out` (batch 1) receives the intermediates."""
        e, br = self.decoder(feats)
        t = self.horizon_refine(e)
        u = self.emb_shared_latent(t)
        if out is not None:
            for i, b in enumerate(br):
                out[f"{prefix}_ehc_branch{i}"] = b[0]
            out[f"{prefix}_ehc"] = e[0]
            out[f"{prefix}_transen"] = t[0]
            out[f"{prefix}_upsample1d"] = u[0]
        mod = self.modalities[0]
        bon = mod.pred_bon(u)
        cor = mod.pred_cor(u)
        return torch.cat([cor, bon], dim=1)


class PoseDecoder(nn.Module):
    def __init__(self, cs, hs, cfg):
        super().__init__()
        d, te = cfg["layout_dim"], cfg["transen"]
        L = cfg["img_h"] * 2 // 4
        self.decoder = EHC(cs, hs, d)
        self.horizon_refine = TransEn(d, L, te["heads"], te["ffn"], te["layers"])
        self.head = nn.Sequential(nn.Linear(d, cfg["pose_hidden"]), nn.ReLU(),
                                  nn.Linear(cfg["pose_hidden"], 2))

    def forward(self, feats, out=None, prefix="pose"):
        """Returns (B, 2): [h_c, h_u]; `out` (batch 1) receives the intermediates."""
        e, br = self.decoder(feats)
        t = self.horizon_refine(e)
        pooled = t.mean(dim=2)                              # (B, D)
        if out is not None:
            for i, b in enumerate(br):
                out[f"{prefix}_ehc_branch{i}"] = b[0]
            out[f"{prefix}_ehc"] = e[0]
            out[f"{prefix}_transen"] = t[0]
            out[f"{prefix}_pooled"] = pooled[0]
        return self.head(pooled)


# ----------------------------------------------------------------------------- PAGCNet

class PAGCNet(nn.Module):
    def __init__(self, cfg=None, decoders=DECODERS):
        super().__init__()
        cfg = copy.deepcopy(cfg or DEFAULT_CONFIG)
        validate_config(cfg)
        self.cfg = cfg
        self.decoders = tuple(d for d in DECODERS if d in decoders)
        C, H = cfg["embed_dim"], cfg["img_h"]
        dims, depths, heads, r = stage_dims(C), cfg["depths"], cfg["heads"], cfg["mlp_ratio"]
        self.input_proj = InputProj(3, C)
        self.output_proj = OutputProj(2 * C, 1)
        for i in range(4):
            setattr(self, f"encoderlayer_{i}", BasicPanoformerLayer(dims[i], depths[i], heads[i], r))
            setattr(self, f"dowsample_{i}", Downsample(dims[i], 2 * dims[i]))
        self.conv = BasicPanoformerLayer(dims[4], depths[4], heads[4], r)
        # upsample_i: ConvT from the previous stage's width to half the next decoder's width.
        ups_in = [16 * C, 16 * C, 8 * C, 4 * C]
        ups_out = [8 * C, 4 * C, 2 * C, C]
        for i in range(4):
            setattr(self, f"upsample_{i}", Upsample(ups_in[i], ups_out[i]))
            setattr(self, f"decoderlayer_{i}",
                    BasicPanoformerLayer(dims[5 + i], depths[5 + i], heads[5 + i], r))
        # Reference points per level (plain attributes, not state), made on first use.
        self._refs = {}
        cs = [2 * C, 4 * C, 8 * C, 16 * C]
        hs = [H // 4, H // 8, H // 16, H // 32]
        if "seg" in self.decoders:
            self.seg_bg = Segmenter(2 * C)
            self.seg_ir = Segmenter(2 * C)
        if "layout" in self.decoders:
            self.layout = LayoutDecoder(cs, hs, cfg)
        if "pose" in self.decoders:
            self.pose = PoseDecoder(cs, hs, cfg)

    # -- weights
    def load_pagc_state_dict(self, sd, strict=True):
        """load_state_dict that ignores BatchNorm num_batches_tracked and fills a missing
        TransEn `pos` with the sinusoidal table. Returns load_state_dict's result."""
        sd = {k: (v if torch.is_tensor(v) else torch.from_numpy(np.ascontiguousarray(v)))
              for k, v in sd.items() if not k.endswith("num_batches_tracked")}
        if "layout" in self.decoders:
            mod = self.layout.modalities[0]
            for n in ("pred_bon", "pred_cor"):
                conv = getattr(mod, n)
                if f"layout.modalities.0.{n}.bias" in sd and conv.bias is None:
                    conv.bias = nn.Parameter(torch.zeros(conv.out_channels))
        for name, buf in self.named_buffers():
            if name.endswith("horizon_refine.pos") and name not in sd:
                sd[name] = buf.clone()
        return self.load_state_dict(sd, strict=strict)

    def ref(self, h, w):
        if (h, w) not in self._refs:
            self._refs[(h, w)] = torch.from_numpy(reference_points(h, w))
        return self._refs[(h, w)]

    def normalise(self, rgb):
        if self.cfg["input_norm"] == "imagenet":
            m = torch.tensor(IMAGENET_MEAN, dtype=torch.float32).view(1, 3, 1, 1)
            s = torch.tensor(IMAGENET_STD, dtype=torch.float32).view(1, 3, 1, 1)
            return (rgb - m) / s
        return rgb

    @torch.no_grad()
    def forward(self, rgb, stages=True):
        """rgb: (1, 3, H, W) float32 in [0, 1]. Returns a dict of outputs (and stages)."""
        b, _, H, W = rgb.shape
        if b != 1:
            raise ValueError(f"expected (1, 3, H, 2H) with H a multiple of 32, got {tuple(rgb.shape)}")
        out = {}
        pred = self.predict(rgb, out if stages else None)
        out["depth"] = pred["depth"][0]
        for k in ("seg_bg", "seg_ir", "layout", "pose"):
            if k in pred:
                out[k] = pred[k][0]
        if not stages:
            out = {k: v for k, v in out.items() if k in ("input", "depth", "seg_bg", "seg_ir",
                                                         "layout", "pose")}
        return {k: v.contiguous() for k, v in out.items()}

    def predict(self, rgb, stages=None):
        """Batched forward with autograd (training and batch inference). rgb: (B, 3, H, W) in
        [0, 1]. Returns depth (B, H, W), seg_bg / seg_ir logits (B, H, W), layout (B, 3, W),
        pose (B, 2) for the decoders present. `stages` (a dict, batch 1 only) receives every
        stage tensor, named as in tests/data/README.md."""
        b, _, H, W = rgb.shape
        if W != 2 * H or H % 32:
            raise ValueError(f"expected (B, 3, H, 2H) with H a multiple of 32, got {tuple(rgb.shape)}")
        if self.decoders and H != self.cfg["img_h"]:
            raise ValueError(f"decoders are tied to img_h={self.cfg['img_h']}, got H={H}")
        out = stages
        keep = (lambda k, t: out.__setitem__(k, t[0].reshape(hw[0], hw[1], -1))) \
            if out is not None else (lambda k, t: None)
        x = self.normalise(rgb.float())
        if out is not None:
            out["input"] = x[0].permute(1, 2, 0).contiguous()
        h, w = H // 2, W // 2
        hw = (h, w)
        y = self.input_proj(x)
        keep("input_proj", y)
        skips, pools = [], []
        for i in range(4):
            hw = (h, w)
            taps = {} if (i == 0 and out is not None) else None
            y = getattr(self, f"encoderlayer_{i}")(y, h, w, self.ref(h, w), taps)
            if taps:
                for k, t in taps.items():
                    keep(f"enc0_blk0_{k}", t)
            keep(f"encoderlayer_{i}", y)
            skips.append(y)
            y = getattr(self, f"dowsample_{i}")(y, h, w)
            h, w = h // 2, w // 2
            hw = (h, w)
            keep(f"dowsample_{i}", y)
            pools.append(tokens_to_chw(y, h, w))
        y = self.conv(y, h, w, self.ref(h, w))
        keep("conv", y)
        for i in range(4):
            y = getattr(self, f"upsample_{i}")(y, h, w)
            h, w = h * 2, w * 2
            hw = (h, w)
            keep(f"upsample_{i}", y)
            y = torch.cat([y, skips[3 - i]], dim=-1)
            y = getattr(self, f"decoderlayer_{i}")(y, h, w, self.ref(h, w))
            keep(f"decoderlayer_{i}", y)
        fhat = y
        d = self.output_proj(fhat, h, w)                    # (B, 1, H, W)
        if out is not None:
            out["output_proj"] = d[0].permute(1, 2, 0).contiguous()   # (H, W, 1)
        pred = {"depth": d[:, 0]}
        if "seg" in self.decoders:
            f = tokens_to_chw(fhat, h, w)
            pred["seg_bg"] = self.seg_bg(f)[:, 0]
            pred["seg_ir"] = self.seg_ir(f)[:, 0]
        if "layout" in self.decoders:
            pred["layout"] = self.layout(pools, out)
        if "pose" in self.decoders:
            pred["pose"] = self.pose(pools, out)
        return pred


def expected_state_dict_shapes(cfg, decoders=DECODERS, with_pos=True):
    """Ordered {key: shape} of the docs/spec/PAGCNET.md §2 key set for a config (no num_batches_tracked)."""
    m = PAGCNet(cfg, decoders)
    shapes = {k: tuple(v.shape) for k, v in m.state_dict().items()}
    if not with_pos:
        shapes = {k: s for k, s in shapes.items() if not k.endswith("horizon_refine.pos")}
    return shapes


def image_to_tensor(img_u8):
    """uint8 HWC RGB → (1, 3, H, W) float32 in [0, 1] (x / 255 in float32)."""
    t = torch.from_numpy(np.array(img_u8, dtype=np.uint8, copy=True)).float() / 255.0
    return t.permute(2, 0, 1).unsqueeze(0).contiguous()
