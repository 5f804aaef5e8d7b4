#!/usr/bin/python3
"""Write a PAGCNet .safetensors model as the PyTorch checkpoint a training script would save:
the reference model (pagcnet.py) built from the file's `pagc.config`, the weights loaded into it
with load_state_dict(strict=True), then `torch.save(model.state_dict())`, so the .pth holds what
a real one holds (BatchNorm num_batches_tracked, the TransEn `pos` buffers, torch's own key
order), optionally wrapped the way DataParallel training scripts save it.

    /usr/bin/python3 tools/reference/export_pth.py IN.safetensors -o OUT.pth [--wrap state_dict] [--module-prefix]

Used by the converter round-trip test (tests/test_converter_roundtrip.cpp).
"""
import argparse
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pagcnet  # noqa: E402
import safetensors_io  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("weights")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--wrap", default="", help='put the state_dict under this key, e.g. "state_dict"')
    ap.add_argument("--module-prefix", action="store_true", help='prefix every key with "module."')
    a = ap.parse_args()
    tensors, meta = safetensors_io.load(a.weights, with_metadata=True)
    cfg = pagcnet.make_config(**json.loads(meta["pagc.config"]))
    model = pagcnet.PAGCNet(cfg)
    own = model.state_dict()
    # The file may leave out what the model recomputes (TransEn pos) or never reads (counters).
    sd = {k: torch.from_numpy(v) for k, v in tensors.items()}
    for k, v in own.items():
        if k not in sd and (k.endswith("num_batches_tracked") or k.endswith(".pos")):
            sd[k] = v
    model.load_state_dict(sd, strict=True)
    out = model.state_dict()
    if a.module_prefix:
        out = type(out)(("module." + k, v) for k, v in out.items())
    torch.save({a.wrap: out} if a.wrap else out, a.output)
    print(f"wrote {a.output}: {len(out)} tensors")


if __name__ == "__main__":
    main()
