"""``.npz`` archives without pickle, and the encodings an agent's state needs to fit in one.

No knowledge of any learner: :mod:`learners.agents` builds its ``state_dict()`` from these
helpers and :mod:`learners.persistence` writes and reads the files.

A key set is stored as ``kind`` (0: int keys, 1: tuple-of-int keys), ``len`` (N,) int64
tuple lengths and ``data`` the concatenated ints (:func:`pack_keys`).
"""

from __future__ import annotations

import io
import json
import os

import numpy as np

__all__ = ["read_npz", "npz_bytes", "pack_keys", "unpack_keys", "to_json", "from_json"]


def pack_keys(keys: list) -> dict:
    """``{"kind", "len", "data"}`` arrays holding ``keys`` (all ints, or all tuples of ints)."""
    if keys and all(isinstance(k, int) for k in keys):
        return {"kind": np.int64(0), "len": np.ones(len(keys), dtype=np.int64),
                "data": np.array(keys, dtype=np.int64)}
    for k in keys:
        if not (isinstance(k, tuple) and all(isinstance(v, int) for v in k)):
            raise TypeError(f"only int keys or tuple-of-int keys can be saved, got {k!r}")
    lens = np.array([len(k) for k in keys], dtype=np.int64)
    data = np.fromiter((v for k in keys for v in k), dtype=np.int64, count=int(lens.sum()))
    return {"kind": np.int64(1), "len": lens, "data": data}


def unpack_keys(kind: int, lens: np.ndarray, data: np.ndarray) -> list:
    """The keys :func:`pack_keys` stored."""
    if kind == 0:
        return data.tolist()
    flat = data.tolist()
    out, i = [], 0
    for n in lens.tolist():
        out.append(tuple(flat[i:i + n]))
        i += n
    return out


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return {"__ndarray__": obj.tolist(), "dtype": str(obj.dtype)}
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def _from_jsonable(obj):
    if isinstance(obj, dict):
        if "__ndarray__" in obj:
            return np.array(obj["__ndarray__"], dtype=obj["dtype"])
        return {k: _from_jsonable(v) for k, v in obj.items()}
    return obj


def to_json(obj) -> np.ndarray:
    """``obj`` (dicts, lists, numbers, numpy arrays and ints) as a JSON string array (128-bit ints fit JSON)."""
    return np.array(json.dumps(_jsonable(obj)))


def from_json(value):
    """The object :func:`to_json` stored (numpy arrays restored)."""
    return _from_jsonable(json.loads(str(value)))


def npz_bytes(arrays: dict) -> bytes:
    """The bytes of a compressed ``.npz`` archive of ``arrays``."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def read_npz(path, what: str = ".npz file") -> dict[str, np.ndarray]:
    """Every entry of the ``.npz`` archive at ``path``, read with ``allow_pickle=False``.

    Raises ValueError naming the file and saying it is not a ``what`` when it is missing, is
    not a zip archive of arrays, or holds object (pickled) arrays, which are never loaded;
    numpy's own hint about ``allow_pickle`` is never relayed.
    """
    import zipfile

    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path}: not a {what} (not an .npz archive)")
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except ValueError as exc:
        if "pickle" in str(exc) or "Object arrays" in str(exc):
            raise ValueError(f"{path}: not a {what} (it holds object arrays, which are never loaded)") from None
        raise ValueError(f"{path}: not a readable {what} ({' '.join(str(exc).split())})") from None
    except (OSError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        raise ValueError(f"{path}: not a readable {what} ({type(exc).__name__}: {exc})") from None
