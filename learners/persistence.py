"""Saving and loading learners as ``.npz`` files readable with ``allow_pickle=False``.

Fields (format ``hfo_sim.learners.agent``, version 1):

* ``format``, ``version``, ``algorithm`` (``sarsa_lambda`` | ``q_lambda``), ``n_actions``;
* ``params`` and ``representation``: JSON strings (the constructor parameters and ``rep.spec``);
* ``rng_state``: JSON of ``rng.bit_generator.state`` (128-bit ints fit JSON; arrays as lists)
  so a loaded agent continues the same random stream -- ``load_agent(path, rng=...)``
  replaces it with the Generator given;
* the Q function: linear -- ``weights`` (n_features, n_actions); tabular -- ``q_keys``
  (see below) and ``q_rows`` (N, n_actions) float64;
* the counters: ``m_keys`` and ``m_rows`` (N, n_actions) int64 (``n_visit`` is their row sum).

A key set ``X_keys`` is stored as ``X_keys_kind`` (0: int keys, 1: tuple keys),
``X_keys_len`` (N,) int64 tuple lengths and ``X_keys_data`` the concatenated ints.
Traces are not saved: a loaded agent starts as after ``begin_episode()``.
"""

from __future__ import annotations

import json
import os

import numpy as np

__all__ = ["save_agent", "load_agent", "read_npz", "FORMAT", "VERSION"]

FORMAT = "hfo_sim.learners.agent"
VERSION = 1


def _pack_keys(keys: list) -> dict:
    if keys and all(isinstance(k, int) for k in keys):
        return {"kind": np.int64(0), "len": np.ones(len(keys), dtype=np.int64),
                "data": np.array(keys, dtype=np.int64)}
    for k in keys:
        if not (isinstance(k, tuple) and all(isinstance(v, int) for v in k)):
            raise TypeError(f"only int keys or tuple-of-int keys can be saved, got {k!r}")
    lens = np.array([len(k) for k in keys], dtype=np.int64)
    data = np.fromiter((v for k in keys for v in k), dtype=np.int64, count=int(lens.sum()))
    return {"kind": np.int64(1), "len": lens, "data": data}


def _unpack_keys(kind: int, lens: np.ndarray, data: np.ndarray) -> list:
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


def save_agent(agent, path) -> str:
    """Write ``agent`` to ``path`` (``.npz`` appended when missing); returns the path written."""
    path = os.fspath(path)
    if not path.endswith(".npz"):
        path += ".npz"
    arrays = {
        "format": np.array(FORMAT), "version": np.int64(VERSION), "algorithm": np.array(agent.algorithm),
        "n_actions": np.int64(agent.n_actions),
        "params": np.array(json.dumps(agent.params)),
        "representation": np.array(json.dumps(agent.rep.spec)),
        "rng_state": np.array(json.dumps(_jsonable(agent.rng.bit_generator.state))),
    }
    if agent.linear:
        arrays["weights"] = agent.weights
    else:
        keys = list(agent.table)
        for name, val in _pack_keys(keys).items():
            arrays[f"q_keys_{name}"] = val
        arrays["q_rows"] = np.array([agent.table[k] for k in keys], dtype=np.float64).reshape(len(keys), agent.n_actions)
    mkeys = list(agent._m)
    for name, val in _pack_keys(mkeys).items():
        arrays[f"m_keys_{name}"] = val
    arrays["m_rows"] = np.array([agent._m[k] for k in mkeys], dtype=np.int64).reshape(len(mkeys), agent.n_actions)
    np.savez_compressed(path, **arrays)
    return path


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


def _field(z, name: str, path: str):
    if name not in z:
        raise ValueError(f"{path}: missing field {name!r} (not a complete {FORMAT} v{VERSION} file)")
    return z[name]


def load_agent(path, rng: np.random.Generator | None = None):
    """Read an agent written by :func:`save_agent`.

    ``rng=None`` restores the saved bit-generator state (the loaded agent draws exactly what
    the saved one would have drawn next); a Generator given replaces it.
    """
    from .agents import QLambda, SarsaLambda
    from .representation import make_representation

    path = os.fspath(path)
    z = read_npz(path, f"{FORMAT} file")
    fmt = str(_field(z, "format", path))
    if fmt != FORMAT:
        raise ValueError(f"{path}: format {fmt!r} is not {FORMAT!r}")
    version = int(_field(z, "version", path))
    if version != VERSION:
        raise ValueError(f"{path}: version {version} is not supported (expected {VERSION})")
    algorithm = str(_field(z, "algorithm", path))
    classes = {SarsaLambda.algorithm: SarsaLambda, QLambda.algorithm: QLambda}
    if algorithm not in classes:
        raise ValueError(f"{path}: algorithm {algorithm!r} is not one of {sorted(classes)}")
    n_actions = int(_field(z, "n_actions", path))
    params = json.loads(str(_field(z, "params", path)))
    rep = make_representation(json.loads(str(_field(z, "representation", path))))
    if rng is None:
        state = _from_jsonable(json.loads(str(_field(z, "rng_state", path))))
        name = state.get("bit_generator")
        bitgen_cls = getattr(np.random, str(name), None)
        if bitgen_cls is None or not isinstance(bitgen_cls, type) or not issubclass(bitgen_cls, np.random.BitGenerator):
            raise ValueError(f"{path}: unknown bit generator {name!r} in rng_state")
        bitgen = bitgen_cls()
        bitgen.state = state
        rng = np.random.Generator(bitgen)
    try:
        agent = classes[algorithm](n_actions, rep, rng=rng, **params)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: bad saved parameters ({exc})") from None
    if agent.linear:
        w = _field(z, "weights", path)
        if w.shape != agent.weights.shape:
            raise ValueError(f"{path}: weights shape {w.shape} does not match {agent.weights.shape}")
        agent.weights[...] = w
        agent._qc_state = None
    else:
        keys = _unpack_keys(int(_field(z, "q_keys_kind", path)), _field(z, "q_keys_len", path),
                            _field(z, "q_keys_data", path))
        rows = _field(z, "q_rows", path)
        if rows.shape != (len(keys), n_actions):
            raise ValueError(f"{path}: q_rows shape {rows.shape} does not match ({len(keys)}, {n_actions})")
        agent.table.update(zip(keys, rows.tolist()))
    mkeys = _unpack_keys(int(_field(z, "m_keys_kind", path)), _field(z, "m_keys_len", path),
                         _field(z, "m_keys_data", path))
    mrows = _field(z, "m_rows", path)
    if mrows.shape != (len(mkeys), n_actions):
        raise ValueError(f"{path}: m_rows shape {mrows.shape} does not match ({len(mkeys)}, {n_actions})")
    for k, row in zip(mkeys, mrows.tolist()):
        agent._m[k] = row
        agent._n[k] = sum(row)
    return agent
