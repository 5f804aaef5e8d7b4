"""Minimal safetensors reader/writer (numpy), so nothing depends on the `safetensors` package.

Format: 8-byte little-endian header length N, then N bytes of UTF-8 JSON
{name: {"dtype", "shape", "data_offsets": [begin, end]}, "__metadata__": {str: str}},
then the data. Offsets are relative to the first data byte and the buffers are contiguous,
in header order. The writer pads the header with spaces so the data starts 8-byte aligned and
writes wider dtypes first, so every tensor is aligned to its element size.
"""
import json
import struct
from collections import OrderedDict

import numpy as np

_DT_TO_NP = {
    "F64": np.dtype("<f8"), "F32": np.dtype("<f4"), "F16": np.dtype("<f2"),
    "I64": np.dtype("<i8"), "I32": np.dtype("<i4"), "I16": np.dtype("<i2"), "I8": np.dtype("i1"),
    "U64": np.dtype("<u8"), "U32": np.dtype("<u4"), "U16": np.dtype("<u2"), "U8": np.dtype("u1"),
    "BOOL": np.dtype("?"),
}
_NP_TO_DT = {v: k for k, v in _DT_TO_NP.items()}


def _bf16_to_f32(raw, shape):
    u16 = np.frombuffer(raw, dtype="<u2").astype(np.uint32)
    return (u16 << np.uint32(16)).view(np.float32).reshape(shape)


def read_header(path):
    with open(path, "rb") as f:
        n = struct.unpack("<Q", f.read(8))[0]
        header = json.loads(f.read(n).decode("utf-8"))
    return n, header


def load(path, with_metadata=False):
    """Returns OrderedDict name -> numpy array (BF16 is widened to float32), and the metadata."""
    with open(path, "rb") as f:
        blob = f.read()
    n = struct.unpack("<Q", blob[:8])[0]
    header = json.loads(blob[8:8 + n].decode("utf-8"))
    meta = header.pop("__metadata__", {}) or {}
    base = 8 + n
    out = OrderedDict()
    for name, info in header.items():
        b, e = info["data_offsets"]
        raw = blob[base + b:base + e]
        shape = tuple(info["shape"])
        if info["dtype"] == "BF16":
            out[name] = _bf16_to_f32(raw, shape)
        else:
            out[name] = np.frombuffer(raw, dtype=_DT_TO_NP[info["dtype"]]).reshape(shape).copy()
    return (out, meta) if with_metadata else out


def save(path, tensors, metadata=None):
    """tensors: mapping name -> numpy array (or torch tensor). metadata values must be strings."""
    arrs = []
    for name, a in tensors.items():
        if hasattr(a, "detach"):
            a = a.detach().cpu().numpy()
        a = np.ascontiguousarray(a)
        dt = a.dtype.newbyteorder("<") if a.dtype.byteorder == ">" else a.dtype
        if dt not in _NP_TO_DT:
            raise ValueError(f"{name}: unsupported dtype {a.dtype}")
        arrs.append((name, a.astype(dt, copy=False)))
    # Stable sort by element size (widest first) keeps every tensor aligned to its element size.
    order = sorted(range(len(arrs)), key=lambda i: -arrs[i][1].dtype.itemsize)
    header = OrderedDict()
    if metadata:
        for k, v in metadata.items():
            if not isinstance(v, str):
                raise ValueError(f"__metadata__ value for {k!r} must be a string")
        header["__metadata__"] = OrderedDict(metadata)
    off = 0
    chunks = []
    for i in order:
        name, a = arrs[i]
        raw = a.tobytes()
        header[name] = {"dtype": _NP_TO_DT[a.dtype], "shape": list(a.shape),
                        "data_offsets": [off, off + len(raw)]}
        chunks.append(raw)
        off += len(raw)
    hb = json.dumps(header, separators=(",", ":")).encode("utf-8")
    hb += b" " * ((8 - (8 + len(hb)) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(hb)))
        f.write(hb)
        for c in chunks:
            f.write(c)
