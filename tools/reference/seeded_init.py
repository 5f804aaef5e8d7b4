"""Portable seeded weights for PAGCNet (specified bit-exactly in docs/SEEDED_WEIGHTS.md).

Every tensor of the docs/spec/PAGCNET.md §2 key set (except the TransEn `pos` tables, which are the fixed
sinusoidal tables, and BatchNorm `num_batches_tracked`, which is not emitted) is filled with
    value[i] = float32(a + b·(2u_i − 1)),   u_i = (x_i >> 40)·2⁻²⁴,
    x_i = SplitMix64 output number i+1 of the generator seeded with seed64 XOR FNV1a64(name),
where i is the flat C-order element index and (a, b) come from the rule table RULES below.
"""
import math
import os
import sys
from collections import OrderedDict

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

MASK64 = (1 << 64) - 1
FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
GAMMA = 0x9E3779B97F4A7C15
MIX1 = 0xBF58476D1CE4E5B9
MIX2 = 0x94D049BB133111EB


def fnv1a64(name):
    h = FNV_OFFSET
    for byte in name.encode("utf-8"):
        h ^= byte
        h = (h * FNV_PRIME) & MASK64
    return h


def splitmix64_scalar(state, i):
    """Reference scalar form: output i+1 (i = 0, 1, …) of SplitMix64 started at `state`."""
    z = (state + (i + 1) * GAMMA) & MASK64
    z = ((z ^ (z >> 30)) * MIX1) & MASK64
    z = ((z ^ (z >> 27)) * MIX2) & MASK64
    return z ^ (z >> 31)


def uniform_bits(state, n):
    """x_i for i in [0, n) as uint64 (vectorised splitmix64; numpy uint64 arithmetic wraps)."""
    i = np.arange(1, n + 1, dtype=np.uint64)
    z = np.uint64(state) + i * np.uint64(GAMMA)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(MIX1)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(MIX2)
    return z ^ (z >> np.uint64(31))


def seeded_values(name, shape, seed, a, b):
    n = int(np.prod(shape)) if len(shape) else 1
    state = (seed & MASK64) ^ fnv1a64(name)
    x = uniform_bits(state, n)
    u = (x >> np.uint64(40)).astype(np.float64) * (2.0 ** -24)
    t = 2.0 * u - 1.0                 # exact
    v = a + b * t                     # two float64 roundings (b·t, then a + ·), no FMA
    return v.astype(np.float32).reshape(shape)


# ---------------------------------------------------------------------------- rule table
# Evaluated top to bottom; the first rule whose suffix (and condition) matches wins.
# kind "const": (a, b) as given. kind "fan": a = 0, b = gain·sqrt(3.0 / fan_in),
# fan_in = numel / shape[0]. "bn_bias" matches a `.bias` whose module also has `running_var`.
RULES = [
    # suffix,                          condition,  kind,    a,   b (const) or gain (fan)
    (".norm1.weight",                   None,      "const", 1.0, 0.2),   # LayerNorm γ
    (".norm2.weight",                   None,      "const", 1.0, 0.2),
    (".norm1.bias",                     None,      "const", 0.0, 0.1),   # LayerNorm β
    (".norm2.bias",                     None,      "const", 0.0, 0.1),
    (".running_mean",                   None,      "const", 0.0, 0.1),   # BatchNorm statistics
    (".running_var",                    None,      "const", 1.0, 0.3),
    ("weight",                          "ndim1",   "const", 1.0, 0.2),   # BatchNorm γ
    ("bias",                            "bn_bias", "const", 0.0, 0.1),   # BatchNorm β
    (".dattn.offset_proj.bias",         None,      "const", 0.0, 1.5),   # offsets of ~1.5 px
    (".dattn.offset_proj.weight",       None,      "fan",   0.0, 0.5),
    (".dattn.A_proj.bias",              None,      "const", 0.0, 1.0),   # non-uniform softmax
    (".dattn.A_proj.weight",            None,      "fan",   0.0, 2.0),
    (".dattn.wm_proj.weight",           None,      "fan",   0.0, 0.75),  # residual branch out
    (".mlp.dwconv.0.weight",            None,      "fan",   0.0, 1.5),   # input is GELU'd
    (".mlp.linear2.0.weight",           None,      "fan",   0.0, 1.0),   # residual branch out
    (".4.1.weight",                     None,      "fan",   0.0, 1.5),   # EHC 2nd conv, ReLU'd in
    (".7.weight",                       None,      "fan",   0.0, 1.5),   # EHC h×1 depthwise
    (".fuse.0.weight",                  None,      "fan",   0.0, 1.5),   # EHC fuse 1×1
    (".proj.3.weight",                  None,      "fan",   0.0, 1.5),   # Segmenter 2nd conv
    (".head.2.weight",                  None,      "fan",   0.0, 1.5),   # pose MLP 2nd linear
    ("weight",                          None,      "fan",   0.0, 1.0),   # any other weight
    ("bias",                            None,      "const", 0.0, 0.05),  # any other bias
]


def rule_for(name, shape, keys):
    for suffix, cond, kind, a, bg in RULES:
        if not name.endswith(suffix):
            continue
        if cond == "ndim1" and len(shape) != 1:
            continue
        if cond == "bn_bias" and (name[:-len("bias")] + "running_var") not in keys:
            continue
        if kind == "const":
            return a, bg
        fan_in = int(np.prod(shape)) // int(shape[0])
        return 0.0, bg * math.sqrt(3.0 / fan_in)
    raise KeyError(f"no seeded-init rule for {name}")


def seeded_numpy_state_dict(cfg, seed, decoders=None):
    """OrderedDict name -> float32 numpy array for the docs/spec/PAGCNET.md key set of `cfg`.
    The TransEn `pos` tables are left out (the model computes them)."""
    import pagcnet
    shapes = pagcnet.expected_state_dict_shapes(cfg, decoders or pagcnet.DECODERS, with_pos=False)
    keys = set(shapes)
    out = OrderedDict()
    for name, shape in shapes.items():
        a, b = rule_for(name, shape, keys)
        out[name] = seeded_values(name, shape, seed, a, b)
    return out


def seeded_state_dict(cfg, seed, decoders=None):
    """Same as seeded_numpy_state_dict, as torch tensors (ready for load_pagc_state_dict)."""
    import torch
    return OrderedDict((k, torch.from_numpy(v)) for k, v in
                       seeded_numpy_state_dict(cfg, seed, decoders).items())


def seeded_model(cfg, seed, decoders=None):
    import pagcnet
    m = pagcnet.PAGCNet(cfg, decoders or pagcnet.DECODERS).eval()
    m.load_pagc_state_dict(seeded_state_dict(cfg, seed, decoders), strict=True)
    return m


def state_dict_digest(sd):
    """Order-independent 64-bit digest of a float32 state dict (docs/SEEDED_WEIGHTS.md §5):
    sum over keys of fnv1a64(name) XOR D(name), D = sum_i bits_i·(2i+1), all mod 2^64."""
    total = 0
    for name, t in sd.items():
        a = np.ascontiguousarray(np.asarray(t, dtype=np.float32)).ravel()
        bits = a.view(np.uint32).astype(np.uint64)
        mult = np.arange(a.size, dtype=np.uint64) * np.uint64(2) + np.uint64(1)
        d = int(np.sum(bits * mult, dtype=np.uint64))   # numpy uint64 sums wrap mod 2^64
        total = (total + (fnv1a64(name) ^ d)) & MASK64
    return total


def rules_report(cfg):
    """name, shape, a, b for every key (for docs/tests)."""
    import pagcnet
    shapes = pagcnet.expected_state_dict_shapes(cfg, with_pos=False)
    keys = set(shapes)
    return [(n, s) + rule_for(n, s, keys) for n, s in shapes.items()]


if __name__ == "__main__":
    # Self-check of the scalar and vectorised generator and a few reference values.
    st = 1 ^ fnv1a64("input_proj.proj.0.weight")
    v = uniform_bits(st, 4)
    assert all(int(v[i]) == splitmix64_scalar(st, i) for i in range(4))
    print("fnv1a64('input_proj.proj.0.weight') = 0x%016x" % fnv1a64("input_proj.proj.0.weight"))
    print("first x:", ["0x%016x" % int(t) for t in v])
