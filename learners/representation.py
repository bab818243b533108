"""State representations: observation (floats in [low, high], usually [-1, 1]) -> ``State``.

``State(key, tiles)``: ``key`` is hashable and identifies the discretised state for
the visit counters ``n_visit`` / ``m_visit`` (and for the Q dict of the tabular
learners); ``tiles`` is a tuple of non-negative ints, the active features.

* :class:`Tabular` -- one feature per state; Q lives in a dict ``key -> row``
  (``n_features is None``).  Integer observations are their own key; float
  observations with ``scale`` are rounded: ``key = tuple(round(x * scale))``
  (Spread: relative coordinates divided by the grid size 6, times 6 -> ints).
* :class:`OneDTiles` -- the reference HFO tile coder (docs/learners.md): per feature
  ``n_tiles`` one-dimensional tiles of ``width`` offset by ``offset``; the tuple of
  active tiles is a tabular key (``n_features is None``).
* :class:`TileCoding` -- Sutton-style linear tile coding (Sutton & Barto 2018,
  section 9.5.4; the displacements of Sutton's ``tiles3``) hashed into a table of
  ``memory_size`` weights per action: ``Q(s, a) = sum of w[tile, a]``.

Observations outside ``[low - 1e-9, high + 1e-9]``, NaN, or of the wrong
dimension raise ``ValueError`` naming the dimension and the allowed range; values
within the tolerance are clipped to ``[low, high]``.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Hashable, NamedTuple

import numpy as np

__all__ = ["State", "Tabular", "OneDTiles", "TileCoding", "make_representation", "RANGE_TOLERANCE"]

RANGE_TOLERANCE = 1e-9
"""Observations may exceed ``[low, high]`` by this much (float rounding); they are clipped."""

_MASK64 = (1 << 64) - 1
#: the dtype of native float64 arrays (a singleton: ``a.dtype is _F64`` is the quick form of ``a.dtype == np.float64``
#: for them; another float64 dtype object only takes the slower path)
_F64 = np.dtype(np.float64)


_KERNELS = None


def _kernels():
    """:mod:`learners.kernels` (numba), imported on first use so that importing learners loads no numba."""
    global _KERNELS
    if _KERNELS is None:
        from . import kernels

        _KERNELS = kernels
    return _KERNELS


class State(NamedTuple):
    """A discretised observation: ``key`` for counters / Q dicts, ``tiles`` the active features."""

    key: Hashable
    tiles: tuple[int, ...]


def _splitmix64(x: int) -> int:
    """One step of Vigna's SplitMix64 finaliser on a Python int (mod 2**64)."""
    x = (x + 0x9E3779B97F4A7C15) & _MASK64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK64
    return x ^ (x >> 31)


def int_tuple_hash(values: tuple[int, ...]) -> int:
    """Deterministic (unsalted) 63-bit hash of a tuple of ints, built on SplitMix64."""
    h = len(values)
    for v in values:
        h = _splitmix64(h ^ (v & _MASK64))
    return h >> 1


def _check_range_params(low: float, high: float) -> tuple[float, float]:
    low, high = float(low), float(high)
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"low and high must be finite with low < high, got low={low}, high={high}")
    return low, high


def _check_positive_int(name: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int >= {minimum}, got {type(value).__name__}")
    if value < minimum:
        raise ValueError(f"{name} must be an int >= {minimum}, got {value}")
    return int(value)


def _range_error(d: int, x: float, low: float, high: float) -> ValueError:
    return ValueError(f"observation dim {d} = {x!r} is outside the allowed range [{low}, {high}]")


def _float_vector(obs, n_dims: int, who: str) -> np.ndarray:
    x = np.asarray(obs, dtype=np.float64)
    if x.shape != (n_dims,):
        raise ValueError(f"{who} expects an observation of shape ({n_dims},), got shape {x.shape}")
    return x


class Tabular:
    """One feature per state; Q-values in a dict keyed by ``State.key``.

    ``scale=None``: the observation must be an int or a sequence of ints; ``key`` is the
    int or the tuple of ints.  ``scale`` given: the observation is a float vector in
    ``[low, high]`` and ``key = tuple(int(round(x * scale)))`` (round half to even).
    ``tiles = (index,)``: int observations -- the int itself (a deterministic hash when
    negative); with ``scale`` -- the mixed-radix index ``sum_d (key_d - v_min) * R**(D-1-d)``
    with ``v_min = round(low * scale)``, ``R = round(high * scale) - v_min + 1`` (Spread:
    ``R = 13``); int sequences -- a deterministic 63-bit hash (:func:`int_tuple_hash`).
    ``n_dims`` (optional) fixes the observation length.
    """

    n_features = None
    n_active = 1
    #: at most this many encoded observations are memoised (a float observation's bytes -> State)
    CACHE_SIZE = 1 << 16

    def __init__(self, scale: float | None = None, n_dims: int | None = None, low: float = -1.0, high: float = 1.0):
        if scale is not None:
            if isinstance(scale, bool) or not isinstance(scale, (int, float, np.integer, np.floating)):
                raise TypeError(f"scale must be a positive number or None, got {type(scale).__name__}")
            if not (math.isfinite(scale) and scale > 0):
                raise ValueError(f"scale must be a positive finite number or None, got {scale}")
            scale = float(scale)
        self.scale = scale
        self.n_dims = None if n_dims is None else _check_positive_int("n_dims", n_dims)
        self.low, self.high = _check_range_params(low, high)
        if scale is not None:
            self._vmin = round(self.low * scale)
            self._radix = round(self.high * scale) - self._vmin + 1
        self._cache: dict[bytes, State] = {}   # observation bytes -> State (tabular states are few)

    @property
    def spec(self) -> dict:
        """The dict :func:`make_representation` turns back into this representation."""
        return {"kind": "tabular", "scale": self.scale, "n_dims": self.n_dims, "low": self.low, "high": self.high}

    def encode(self, obs) -> State:
        """Observation -> ``State(key, (index,))``."""
        if isinstance(obs, (int, np.integer)) and not isinstance(obs, bool):
            if self.scale is not None:
                raise TypeError("Tabular with scale expects a float vector, got an int")
            k = int(obs)
            return State(k, (k,) if k >= 0 else (int_tuple_hash((k,)),))
        if self.scale is None:
            x = np.asarray(obs)
            if x.ndim != 1 or not np.issubdtype(x.dtype, np.integer):
                raise TypeError(
                    f"Tabular without scale expects an int or a 1-D sequence of ints, got dtype {x.dtype} shape {x.shape}"
                )
            if self.n_dims is not None and x.shape[0] != self.n_dims:
                raise ValueError(f"Tabular expects {self.n_dims} values, got {x.shape[0]}")
            key = tuple(x.tolist())
            return State(key, (int_tuple_hash(key),))
        if type(obs) is np.ndarray and obs.dtype is _F64:
            raw = obs.tobytes()
            cached = self._cache.get(raw)
            if cached is not None:
                return cached
            state = self._encode_scaled(obs.tolist() if obs.ndim == 1 else obs)
            if len(self._cache) < self.CACHE_SIZE:
                self._cache[raw] = state
            return state
        return self._encode_scaled(np.asarray(obs, dtype=np.float64).tolist())

    def _encode_scaled(self, vals) -> State:
        if not isinstance(vals, list):
            raise ValueError("Tabular with scale expects a 1-D float vector, got a scalar")
        if self.n_dims is not None and len(vals) != self.n_dims:
            raise ValueError(f"Tabular expects an observation of shape ({self.n_dims},), got {len(vals)} values")
        lo, hi, s = self.low - RANGE_TOLERANCE, self.high + RANGE_TOLERANCE, self.scale
        vmin, radix = self._vmin, self._radix
        out = []
        index = 0
        for d, v in enumerate(vals):
            if not (lo <= v <= hi):
                raise _range_error(d, v, self.low, self.high)
            r = round(v * s)
            out.append(r)
            index = index * radix + (r - vmin)
        return State(tuple(out), (index,))


class OneDTiles:
    """The reference HFO tile coder: ``n_tiles`` 1-D tiles per feature (docs/learners.md).

    Tile ``i`` of every feature covers the half-open interval
    ``[low + offset*i, low + offset*i + width)`` (defaults: ``[-1 + 0.2 i, -0.5 + 0.2 i)``),
    the bounds rounded to 12 decimals (so ``0.3`` is the double nearest 0.3, not
    ``-1 + 0.2*4 + 0.5 = 0.30000000000000004``); a value ``x`` activates tile ``i`` iff
    ``lo_i <= x < hi_i``.  With the defaults ``x = -1`` activates tile 0
    only, ``x = +1`` tiles 8 and 9 (tile 9 covers ``[0.8, 1.3)``), every ``x`` in ``[-1, 1]``
    activates 1 to 3 tiles.  The global id of tile ``i`` of feature ``d`` is
    ``d * n_tiles + i``; ``key = tiles =`` the ascending tuple of all active ids
    (12 to 18 ids for 6 features), a tabular key (``n_features is None``).
    """

    n_features = None
    n_active = None

    def __init__(self, n_dims: int = 6, n_tiles: int = 10, width: float = 0.5, offset: float = 0.2,
                 low: float = -1.0, high: float = 1.0):
        self.n_dims = _check_positive_int("n_dims", n_dims)
        self.n_tiles = _check_positive_int("n_tiles", n_tiles)
        self.width, self.offset = float(width), float(offset)
        if not (math.isfinite(self.width) and self.width > 0):
            raise ValueError(f"width must be a positive finite number, got {width}")
        if not (math.isfinite(self.offset) and self.offset > 0):
            raise ValueError(f"offset must be a positive finite number, got {offset}")
        self.low, self.high = _check_range_params(low, high)
        # rounded to 12 decimals: the doubles nearest the decimal bounds (-1 + 0.2 i, -0.5 + 0.2 i)
        self.tile_low = [round(self.low + self.offset * i, 12) for i in range(self.n_tiles)]
        self.tile_high = [round(self.low + self.offset * i + self.width, 12) for i in range(self.n_tiles)]
        if self.offset > self.width or self.tile_high[-1] <= self.high:
            raise ValueError(
                f"tiles must cover [{self.low}, {self.high}] without gaps: need offset <= width and "
                f"low + offset*(n_tiles-1) + width > high, got offset={offset}, width={width}, n_tiles={n_tiles}"
            )
        # the merged bounds cut [low, high] into cells with a constant active set; a value in
        # [bounds[j], bounds[j+1]) activates cells[d][j] (global ids), found with one bisect
        self._bounds = sorted(set(self.tile_low) | set(self.tile_high))
        cells = [tuple(self.active_tiles(0, b)) for b in self._bounds]
        self._dim_cells = [[tuple(d * self.n_tiles + i for i in c) for c in cells] for d in range(self.n_dims)]

    @property
    def spec(self) -> dict:
        return {"kind": "one_d_tiles", "n_dims": self.n_dims, "n_tiles": self.n_tiles, "width": self.width,
                "offset": self.offset, "low": self.low, "high": self.high}

    def active_tiles(self, d: int, x: float) -> range:
        """Indices (0..n_tiles-1) of the tiles of one feature that contain ``x``."""
        return range(bisect_right(self.tile_high, x), bisect_right(self.tile_low, x))

    def encode(self, obs) -> State:
        """Observation (``n_dims`` floats in [low, high]) -> ``State(tiles, tiles)``."""
        if type(obs) is np.ndarray and obs.shape == (self.n_dims,):
            vals = obs.tolist()
        else:
            vals = _float_vector(obs, self.n_dims, "OneDTiles").tolist()
        lo, hi = self.low, self.high
        bounds = self._bounds
        out = []
        for v, cells in zip(vals, self._dim_cells):
            if not (lo <= v <= hi):
                if lo - RANGE_TOLERANCE <= v < lo:
                    v = lo
                elif hi < v <= hi + RANGE_TOLERANCE:
                    v = hi
                else:
                    raise _range_error(self._dim_cells.index(cells), v, lo, hi)
            out += cells[bisect_right(bounds, v) - 1]
        t = tuple(out)
        return State(t, t)


class TileCoding:
    """Linear tile coding over all dims jointly, hashed into ``memory_size`` weights.

    Following Sutton's ``tiles3``: with ``T = n_tilings`` and ``u_d = (x_d - low) / tile_width``
    (tile units), ``q_d = floor(u_d * T)``; tiling ``t`` has coordinates
    ``c_{t,d} = (q_d + t * (2d + 1)) // T`` (the asymmetric displacements 1, 3, 5, ...
    of Miller & Glanz / Sutton & Barto section 9.5.4).  Its tile id is a deterministic
    vector multiply-shift hash (Dietzfelbinger et al. 1997) mapped to the table by Lemire's
    multiply-high range reduction:
    ``h = (t * M_0 + sum_d c_{t,d} * M_{d+1}) mod 2**64``, ``id = ((h >> 32) * memory_size) >> 32``
    with ``M`` odd SplitMix64 constants (:attr:`multipliers`).  Distinct tiles may collide;
    the learners handle a repeated id as a feature of value 2.
    ``n_features = memory_size`` (< 2**32) rows of weights: memory_size * n_actions float64,
    8 B * 2**16 * 5 = 2.6 MB for the defaults and 5 actions.
    ``n_dims=None`` fixes the dimension from the first observation encoded.
    ``key = tiles`` = the tuple of the ``n_tilings`` ids (tiling order).

    Encoded float64 observations are memoised by their bytes (at most :attr:`CACHE_SIZE`; the
    first seen are kept): a grid domain's observations repeat (Predator-Prey on the 5 x 5 torus
    has 255,024 per predator), and the same observation gives the same State object, so the
    learners' counters find their key by identity.
    """

    #: at most this many encoded observations are memoised (a float64 observation's bytes -> State)
    CACHE_SIZE = 1 << 18

    def __init__(self, n_dims: int | None, n_tilings: int = 8, tile_width: float = 0.5, low: float = -1.0,
                 high: float = 1.0, memory_size: int = 2 ** 16):
        self.n_tilings = _check_positive_int("n_tilings", n_tilings)
        self.tile_width = float(tile_width)
        if not (math.isfinite(self.tile_width) and self.tile_width > 0):
            raise ValueError(f"tile_width must be a positive finite number, got {tile_width}")
        self.low, self.high = _check_range_params(low, high)
        self.memory_size = _check_positive_int("memory_size", memory_size, minimum=self.n_tilings)
        if self.memory_size >= 2 ** 32:
            raise ValueError(f"memory_size must be below 2**32, got {memory_size}")
        self.n_features = self.memory_size
        self.n_active = self.n_tilings
        self.n_dims = None
        self._shape = None                         # (n_dims,) once known
        self._cache: dict[bytes, State] = {}
        if n_dims is not None:
            self._setup(_check_positive_int("n_dims", n_dims))

    def _setup(self, n_dims: int) -> None:
        """Fix the observation length (at construction, or from the first observation)."""
        self.n_dims = n_dims
        self._shape = (n_dims,)
        T, D = self.n_tilings, n_dims
        self._scale = T / self.tile_width
        self._disp = (np.arange(T, dtype=np.int64)[:, None] * (2 * np.arange(D, dtype=np.int64) + 1)[None, :])
        self._shift = T.bit_length() - 1 if T & (T - 1) == 0 else None
        mult, h = [], 12345
        for _ in range(D + 1):
            h = _splitmix64(h)
            mult.append(h | 1)
        self.multipliers = tuple(mult)  # M_0 (tiling), M_1 .. M_D (dims): odd 64-bit constants
        self._mult = np.array([m - (1 << 64) if m >= 1 << 63 else m for m in mult[1:]], dtype=np.int64)
        self._tiling_term = (np.arange(T, dtype=np.uint64) * np.uint64(mult[0])).view(np.int64)
        self._mem = np.uint64(self.memory_size)
        self._s32 = np.uint64(32)
        self._ids = np.empty(T, dtype=np.int64)
        self._shift_arg = -1 if self._shift is None else self._shift
        # the arguments of kernels.tile_ids after x
        self._args = (self.low, self.high, self._scale, self._disp, self._shift_arg, self.n_tilings, self._mult,
                      self._tiling_term, self._mem, self._ids)

    @property
    def spec(self) -> dict:
        return {"kind": "tile_coding", "n_dims": self.n_dims, "n_tilings": self.n_tilings,
                "tile_width": self.tile_width, "low": self.low, "high": self.high, "memory_size": self.memory_size}

    def _coords(self, x: np.ndarray) -> np.ndarray:
        q = ((x - self.low) * self._scale).astype(np.int64)  # truncation == floor: x >= low
        c = q + self._disp
        if self._shift is not None:
            c >>= self._shift
        else:
            c //= self.n_tilings
        return c

    def tile_coords(self, obs) -> np.ndarray:
        """The (n_tilings, n_dims) int64 tile coordinates ``c_{t,d}`` of an in-range observation."""
        return self._coords(np.clip(_float_vector(obs, self.n_dims, "TileCoding"), self.low, self.high))

    def encode(self, obs) -> State:
        """Observation (``n_dims`` floats in [low, high]) -> ``State(tiles, tiles)``."""
        if type(obs) is np.ndarray and obs.dtype is _F64 and obs.shape == self._shape:
            raw = obs.tobytes()
            cached = self._cache.get(raw)
            if cached is not None:
                return cached
            state = self._encode(obs)
            if len(self._cache) < self.CACHE_SIZE:
                self._cache[raw] = state
            return state
        if self.n_dims is None:
            shape = np.shape(obs)
            if len(shape) != 1 or shape[0] < 1:
                raise ValueError(f"TileCoding expects a 1-D observation, got shape {shape}")
            self._setup(shape[0])
        return self._encode(_float_vector(obs, self.n_dims, "TileCoding"))

    def _encode(self, x: np.ndarray) -> State:
        """:meth:`encode` of a float64 vector of the right shape, not memoised."""
        args = self._args
        tile_ids = _kernels().tile_ids
        if not tile_ids(x, *args):                # a value outside [low, high], or NaN: nothing was written
            lo, hi = self.low, self.high
            for d, v in enumerate(x.tolist()):
                if not (lo - RANGE_TOLERANCE <= v <= hi + RANGE_TOLERANCE):
                    raise _range_error(d, v, lo, hi)
            tile_ids(np.clip(x, lo, hi), *args)
        t = tuple(self._ids.tolist())
        return State(t, t)

    def tile_ids_reference(self, obs) -> tuple:
        """The tile ids of an in-range observation by the class docstring's formula in numpy (what
        :meth:`encode` computes with :func:`learners.kernels.tile_ids`; the tests compare them)."""
        x = np.clip(_float_vector(obs, self.n_dims, "TileCoding"), self.low, self.high)
        h = (self._coords(x) @ self._mult + self._tiling_term).view(np.uint64)
        return tuple((((h >> self._s32) * self._mem) >> self._s32).tolist())


_KINDS = {"tabular": Tabular, "one_d_tiles": OneDTiles, "tile_coding": TileCoding}


def make_representation(spec: dict, n_dims: int | None = None):
    """Build a representation from a spec dict, e.g. ``{"kind": "tabular", "scale": 6}``,
    ``{"kind": "one_d_tiles"}``, ``{"kind": "tile_coding", "n_tilings": 8, "tile_width": 0.5}``.

    ``n_dims`` (an extension of the contract) supplies the observation length when the
    spec does not name it; a TileCoding without it takes the length of its first observation.
    """
    if not isinstance(spec, dict):
        raise TypeError(f"representation spec must be a dict, got {type(spec).__name__}")
    kw = dict(spec)
    kind = kw.pop("kind", None)
    if kind not in _KINDS:
        raise ValueError(f"representation kind must be one of {sorted(_KINDS)}, got {kind!r}")
    if n_dims is not None and kw.get("n_dims") is None:
        kw["n_dims"] = n_dims
    if kind == "tile_coding" and "n_dims" not in kw:
        kw["n_dims"] = None  # fixed by the first observation
    if kind == "one_d_tiles" and kw.get("n_dims") is None:
        kw.pop("n_dims", None)
    try:
        return _KINDS[kind](**kw)
    except TypeError as exc:
        if "unexpected keyword" in str(exc):
            raise ValueError(f"bad key in {kind} spec: {exc}") from None
        raise
