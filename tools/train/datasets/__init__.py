"""Readers for real panorama datasets (one module each), returning synth_dataset.load_sample's
dict plus `has`, the per-sample mask of which targets exist (datasets/sample.py)."""
