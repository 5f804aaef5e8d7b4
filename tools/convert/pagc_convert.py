#!/usr/bin/python3
"""Convert a PyTorch checkpoint (official PanoFormer, or a full PAGCNet one) to the
.safetensors file the pagc engine loads (docs/spec/PAGCNET.md §2), with `pagc.config` metadata.

    /usr/bin/python3 tools/convert/pagc_convert.py IN.pth -o OUT.safetensors [options]

- unwraps {"model": …} / {"state_dict": …} / {"model_state_dict": …} / {"net": …} and strips
  "module." prefixes;
- infers the config from the shapes (embed_dim, depths, heads, mlp_ratio, img_h, layout_dim,
  transen layers/ffn, pose_hidden); flags override what shapes cannot tell;
- checks the key set against the one docs/spec/PAGCNET.md gives for that config and refuses (exit 2)
  unknown or missing keys unless --drop-unknown / --allow-missing;
- converts F16/BF16/F64 to F32, drops num_batches_tracked, folds nothing.
Exit codes: 0 written, 2 refused (the message says why), 1 other errors.
"""
import argparse
import json
import os
import re
import sys
from collections import OrderedDict

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "reference"))
import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402

STAGES = pagcnet.STAGE_NAMES
WRAPPERS = ("model", "state_dict", "model_state_dict", "net", "network")


class Refused(Exception):
    """The input cannot be converted as asked (exit code 2)."""


# ----------------------------------------------------------------------------- loading

def _to_numpy(v):
    import torch
    if torch.is_tensor(v):
        t = v.detach().cpu()
        if t.dtype in (torch.float16, torch.bfloat16, torch.float64):
            t = t.float()
        return t.numpy()
    return np.asarray(v)


def load_state_dict(path):
    """Returns (OrderedDict name -> numpy, metadata dict or {})."""
    if path.endswith(".safetensors"):
        sd, meta = safetensors_io.load(path, with_metadata=True)
        return OrderedDict((k, v) for k, v in sd.items()), meta
    import torch
    obj = torch.load(path, map_location="cpu")
    for _ in range(3):                           # nested wrappers, e.g. {"model": {"state_dict": …}}
        if isinstance(obj, dict) and not any(torch.is_tensor(v) for v in obj.values()):
            inner = next((obj[k] for k in WRAPPERS if isinstance(obj.get(k), dict)), None)
            if inner is None:
                break
            obj = inner
    if hasattr(obj, "state_dict") and not isinstance(obj, dict):
        obj = obj.state_dict()
    if not isinstance(obj, dict):
        raise Refused(f"{path}: not a state dict (got {type(obj).__name__})")
    sd = OrderedDict()
    for k, v in obj.items():
        if not torch.is_tensor(v):
            continue                              # e.g. an epoch counter beside the weights
        if k.startswith("module."):
            k = k[len("module."):]
        sd[k] = _to_numpy(v)
    if not sd:
        raise Refused(f"{path}: no tensors found")
    return sd, {}


# ----------------------------------------------------------------------------- inference

def _count(sd, pattern):
    idx = [int(m.group(1)) for k in sd for m in [re.match(pattern, k)] if m]
    return max(idx) + 1 if idx else 0


def infer_config(sd, base=None):
    """Config from the shapes (starting from `base`, e.g. a pagc.config found in the file).
    Returns (cfg, notes, decoders)."""
    cfg = pagcnet.make_config(**(base or {})) if base else pagcnet.make_config()
    notes = []
    if "input_proj.proj.0.weight" not in sd:
        raise Refused("input_proj.proj.0.weight not found: not a PanoFormer/PAGCNet state dict")
    C = int(sd["input_proj.proj.0.weight"].shape[0])
    cfg["embed_dim"] = C
    dims = pagcnet.stage_dims(C)
    for i, st in enumerate(STAGES):
        n = _count(sd, re.escape(st) + r"\.blocks\.(\d+)\.")
        if n == 0:
            raise Refused(f"no blocks found for stage {st}")
        cfg["depths"][i] = n
        a = sd.get(f"{st}.blocks.0.dattn.A_proj.weight")
        if a is not None:
            if a.shape[0] % 9:
                raise Refused(f"{st}.blocks.0.dattn.A_proj.weight has {a.shape[0]} rows, "
                              "not a multiple of 9")
            cfg["heads"][i] = int(a.shape[0]) // 9
        l1 = sd.get(f"{st}.blocks.0.mlp.linear1.0.weight")
        if i == 0 and l1 is not None:
            cfg["mlp_ratio"] = float(l1.shape[0]) / dims[0]
    decoders = []
    if any(k.startswith(("seg_bg.", "seg_ir.")) for k in sd):
        decoders.append("seg")
    for dec in ("layout", "pose"):
        if not any(k.startswith(dec + ".") for k in sd):
            continue
        decoders.append(dec)
        f = sd.get(f"{dec}.decoder.fuse.0.weight")
        if f is not None:
            cfg["layout_dim"] = int(f.shape[0])
        k0 = sd.get(f"{dec}.decoder.ghc_lst.0.7.weight")
        if k0 is not None:
            cfg["img_h"] = 4 * int(k0.shape[2])
        else:
            pos = sd.get(f"{dec}.horizon_refine.pos")
            if pos is not None:
                cfg["img_h"] = 2 * int(pos.shape[2])
        nl = _count(sd, re.escape(dec) + r"\.horizon_refine\.transen\.layers\.(\d+)\.")
        if nl:
            cfg["transen"]["layers"] = nl
        l1 = sd.get(f"{dec}.horizon_refine.transen.layers.0.linear1.weight")
        if l1 is not None:
            cfg["transen"]["ffn"] = int(l1.shape[0])
        if dec == "pose" and "pose.head.0.weight" in sd:
            cfg["pose_hidden"] = int(sd["pose.head.0.weight"].shape[0])
    # layout and pose share one layout_dim / transen / img_h in the config: check they agree.
    if "layout" in decoders and "pose" in decoders:
        for a, b in (("layout.decoder.fuse.0.weight", "pose.decoder.fuse.0.weight"),
                     ("layout.decoder.ghc_lst.0.7.weight", "pose.decoder.ghc_lst.0.7.weight"),
                     ("layout.horizon_refine.transen.layers.0.linear1.weight",
                      "pose.horizon_refine.transen.layers.0.linear1.weight")):
            if a in sd and b in sd and sd[a].shape != sd[b].shape:
                raise Refused(f"layout and pose decoders disagree: {a} {list(sd[a].shape)} vs "
                              f"{b} {list(sd[b].shape)}")
    if not ({"layout", "pose"} & set(decoders)):
        notes.append("img_h not implied by the weights (no layout/pose decoder): "
                     f"{cfg['img_h']} written, the backbone runs at any valid size")
    if "layout" in decoders or "pose" in decoders:
        notes.append("transen.heads cannot be read from the shapes (packed in_proj): "
                     f"{cfg['transen']['heads']} assumed unless --transen-heads says otherwise")
    return cfg, notes, decoders


# ----------------------------------------------------------------------------- conversion

def convert(sd, meta, args):
    base = None
    if meta.get("pagc.config"):
        base = json.loads(meta["pagc.config"])
    cfg, notes, decoders = infer_config(sd, base)
    implied_h = cfg["img_h"] if ({"layout", "pose"} & set(decoders)) else None
    if args.img_h is not None:
        if implied_h is not None and args.img_h != implied_h:
            raise Refused(f"--img-h {args.img_h} contradicts the decoders, whose EHC kernels "
                          f"imply img_h {implied_h}")
        cfg["img_h"] = args.img_h
    if args.transen_heads is not None:
        cfg["transen"]["heads"] = args.transen_heads
    if args.input_norm is not None:
        cfg["input_norm"] = args.input_norm
    try:
        pagcnet.validate_config(cfg)
    except ValueError as e:
        raise Refused(f"inferred config is not valid: {e}")

    expected = pagcnet.expected_state_dict_shapes(cfg, tuple(decoders))
    if "layout" in decoders:                     # docs/spec/PAGCNET.md: pred_bon/pred_cor bias optional
        expected["layout.modalities.0.pred_bon.bias"] = (2,)
        expected["layout.modalities.0.pred_cor.bias"] = (1,)
    optional = {k for k in expected if k.endswith("horizon_refine.pos")
                or k.startswith("layout.modalities.0.pred_")}
    optional = {k for k in optional if not k.endswith(".weight")}
    dropped_nbt = [k for k in sd if k.endswith("num_batches_tracked")]
    present = OrderedDict((k, v) for k, v in sd.items() if not k.endswith("num_batches_tracked"))
    unknown = [k for k in present if k not in expected]
    missing = [k for k in expected if k not in present and k not in optional]
    bad_shape = [(k, list(v.shape), list(expected[k])) for k, v in present.items()
                 if k in expected and tuple(v.shape) != tuple(expected[k])]

    print("config: " + pagcnet.config_json(cfg))
    for n in notes:
        print("note: " + n)
    if not decoders:
        print("backbone only: depth decoder only")
    else:
        print("decoders: depth + " + ", ".join(decoders))
    if dropped_nbt:
        print(f"dropped {len(dropped_nbt)} num_batches_tracked entries")
    if bad_shape:
        for k, got, exp in bad_shape:
            print(f"error: {k}: shape {got}, expected {exp} for this config", file=sys.stderr)
        raise Refused(f"{len(bad_shape)} tensors have shapes that do not fit the inferred config")
    if unknown:
        print(f"{len(unknown)} unknown keys (not in docs/spec/PAGCNET.md's key set for this config):",
              file=sys.stderr)
        for k in unknown:
            print(f"  unknown: {k} {list(present[k].shape)}", file=sys.stderr)
    if missing:
        print(f"{len(missing)} missing keys:", file=sys.stderr)
        for k in missing:
            print(f"  missing: {k} {list(expected[k])}", file=sys.stderr)
    if unknown and not args.drop_unknown:
        raise Refused(f"{len(unknown)} unknown keys; pass --drop-unknown to leave them out")
    if missing and not args.allow_missing:
        raise Refused(f"{len(missing)} missing keys; pass --allow-missing to write the file "
                      "without them")

    out = OrderedDict()
    for k, v in present.items():
        if k not in expected:
            continue
        if v.dtype.kind != "f":
            raise Refused(f"{k}: dtype {v.dtype} is not floating point")
        out[k] = np.ascontiguousarray(v, dtype=np.float32)
    md = {"pagc.config": pagcnet.config_json(cfg),
          "pagc.decoders": ",".join(decoders) if decoders else "backbone only",
          "pagc.source": os.path.basename(args.input)}
    for k, v in meta.items():                    # keep other string metadata of a safetensors input
        if k not in md and isinstance(v, str):
            md[k] = v
    safetensors_io.save(args.output, out, md)
    n = sum(v.size for v in out.values())
    print(f"wrote {args.output}: {len(out)} tensors, {n:,} values (F32)")
    return cfg


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("input", help=".pth/.pt checkpoint (or .safetensors to re-check/re-tag)")
    ap.add_argument("-o", "--output", required=True, help="output .safetensors")
    ap.add_argument("--img-h", type=int, help="model input height (W = 2H); required to agree "
                    "with the layout/pose decoders when they exist")
    ap.add_argument("--transen-heads", type=int, help="TransEn attention heads (default 8)")
    ap.add_argument("--input-norm", choices=("imagenet", "none"),
                    help="input normalisation the weights were trained with (default imagenet)")
    ap.add_argument("--drop-unknown", action="store_true", help="leave unknown keys out")
    ap.add_argument("--allow-missing", action="store_true", help="write even with keys missing")
    args = ap.parse_args(argv)
    try:
        sd, meta = load_state_dict(args.input)
        convert(sd, meta, args)
    except Refused as e:
        print(f"pagc_convert: refused: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError, RuntimeError) as e:
        print(f"pagc_convert: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
