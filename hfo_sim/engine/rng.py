"""Each field's own random stream: xoshiro256** (Blackman and Vigna), kept in ``game.rng``.

A field's draws depend only on its own seed, never on the other fields of its batch,
so a field plays the same trial alone or among hundreds. ``seed_stream`` expands a
64-bit seed with splitmix64, as the xoshiro authors recommend.
"""

from __future__ import annotations

import numpy as np

from hfo_sim.engine.jit import kernel

_M1 = np.uint64(0x9E3779B97F4A7C15)
_M2 = np.uint64(0xBF58476D1CE4E5B9)
_M3 = np.uint64(0x94D049BB133111EB)
_S5 = np.uint64(5)
_S7 = np.uint64(7)
_S9 = np.uint64(9)
_S17 = np.uint64(17)
_S45 = np.uint64(45)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_S64 = np.uint64(64)
_INV53 = 1.0 / 9007199254740992.0      # 2**-53


@kernel
def _rotl(x, k):
    return (x << k) | (x >> (_S64 - k))


@kernel
def seed_stream(state, seed):
    """Fill the 4-word ``state`` from ``seed`` (an int in [0, 2**64)) with splitmix64."""
    z = np.uint64(seed)
    for i in range(4):
        z = z + _M1
        x = z
        x = (x ^ (x >> _S30)) * _M2
        x = (x ^ (x >> _S27)) * _M3
        state[i] = x ^ (x >> _S31)


@kernel
def next_u64(state):
    """The next 64-bit word of the stream."""
    result = _rotl(state[1] * _S5, _S7) * _S9
    t = state[1] << _S17
    state[2] ^= state[0]
    state[3] ^= state[1]
    state[1] ^= state[2]
    state[0] ^= state[3]
    state[2] ^= t
    state[3] = _rotl(state[3], _S45)
    return result


@kernel
def uniform(state):
    """A float uniform in [0, 1), 53 random bits."""
    return float(next_u64(state) >> _S11) * _INV53


@kernel
def drand(state, lo, hi):
    """rcssserver's drand(lo, hi): uniform in [lo, hi)."""
    return lo + (hi - lo) * uniform(state)


@kernel
def randint(state, n):
    """An int uniform in [0, n) (n >= 1)."""
    return int(uniform(state) * n) % n
