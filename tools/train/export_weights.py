"""Export a trained reference model as the engine's safetensors (docs/WEIGHTS.md).

Keys are the docs/spec/PAGCNET.md §2 names the model already uses; the TransEn `pos` tables are left out
(the engine computes them, and they are fixed). Float tensors are stored as F16 by default
(the engine widens F16 exactly; halves the file) or F32. Metadata: `pagc.config` (the model
config JSON) and `pagc.training` (steps, time, validation losses). Written to a temporary name,
then renamed, so a reader never sees half a file.
"""
import json
import os

import numpy as np

import pagcnet
import safetensors_io


def export_safetensors(model, path, training_info, dtype="F16"):
    np_dtype = {"F16": np.float16, "F32": np.float32}[dtype]
    tensors = {}
    for k, v in model.state_dict().items():
        if k.endswith("horizon_refine.pos") or k.endswith("num_batches_tracked"):
            continue
        a = v.detach().cpu().float().numpy()
        if dtype == "F16" and np.abs(a).max(initial=0) > 60000:
            raise ValueError(f"{k}: values beyond the F16 range; export with dtype F32")
        tensors[k] = a.astype(np_dtype)
    meta = {"pagc.config": pagcnet.config_json(model.cfg),
            "pagc.training": json.dumps(training_info, separators=(",", ":"))}
    tmp = path + ".tmp"
    safetensors_io.save(tmp, tensors, meta)
    os.replace(tmp, path)
