"""Extra validation run on the exported model at every checkpoint.

train.py calls `validate_exported` after each model.safetensors is written and logs what it
returns under "exported_val" in the checkpoint record (and in pagc.training of the next export).
It returns {} for now: this is the place for scoring on real photos (e.g. the ZInD panoramas of
../shared/data with the engine), which needs only the exported file's path.
"""


def validate_exported(model_path, step, cfg, device):
    """model_path: the exported .safetensors; cfg: the training config. Returns a dict of
    JSON-serialisable numbers (empty: nothing extra to report)."""
    return {}
