"""Compiled inner loops of the linear learners (numba), each equal bit for bit to the numpy code it replaces.

The numpy formulas they replace stay beside their callers (:meth:`learners.TileCoding.tile_ids_reference`;
the comments at the calls in :mod:`learners.agents`), and ``tests/test_learner_kernels.py`` compares
kernel and numpy on random inputs. Every loop runs in the order numpy's does, so the float results
are the same:

- :func:`tile_ids`: the hashed tile ids of one observation (integer arithmetic modulo 2**64);
- :func:`q_sum`: ``Q(s, .) = sum over the active tiles of w[tile, .]``, added tile by tile from the
  first (numpy's ``take(...).sum(axis=0)`` reduces the rows in that order);
- :func:`trace_step`: the new visit's entries appended to the trace buffer, ``w[idx] += step * coef``
  entry by entry in buffer order (``np.add.at``), then the decay of the coefficients and the count
  of entries that fell below the threshold.

Imported on first use, so that importing the toolkit does not load numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_S32 = np.uint64(32)


@njit(cache=True)
def tile_ids(x, low, high, scale, disp, shift, n_tilings, mult, tiling_term, mem, out):
    """Fill ``out`` (n_tilings int64) with the ids of ``x`` (n_dims floats) in [0, mem); True when done.

    ``q_d = floor((x_d - low) * scale)``, ``c_{t,d} = (q_d + disp[t, d]) >> shift`` (or ``// n_tilings``
    when ``shift < 0``), ``h_t = tiling_term[t] + sum_d c_{t,d} * mult[d]`` (mod 2**64),
    ``id_t = ((h_t >> 32) * mem) >> 32``. Returns False, writing nothing, when a value is outside
    [low, high] or NaN (the caller checks the tolerance and clips).
    """
    n_t, n_d = disp.shape
    for d in range(n_d):
        if not (x[d] >= low and x[d] <= high):
            return False
    for t in range(n_t):
        out[t] = tiling_term[t]                     # h_t, summed in place (int64 wraps as mod 2**64)
    for d in range(n_d):
        q = np.int64((x[d] - low) * scale)          # truncation == floor: x >= low
        for t in range(n_t):
            c = q + disp[t, d]
            if shift >= 0:
                c = c >> shift
            else:
                c = c // n_tilings
            out[t] += c * mult[d]
    for t in range(n_t):
        out[t] = np.int64(((np.uint64(out[t]) >> _S32) * mem) >> _S32)
    return True


@njit(cache=True)
def q_sum(weights, tiles, out):
    """``out[a] = sum_t weights[tiles[t], a]``, the rows added in tile order from the first."""
    n_a = weights.shape[1]
    first = tiles[0]
    for a in range(n_a):
        out[a] = weights[first, a]
    for t in range(1, len(tiles)):
        row = tiles[t]
        for a in range(n_a):
            out[a] += weights[row, a]


@njit(cache=True)
def trace_step(wflat, tidx, coef, t0, t1, tiles, a, n_actions, step, decay, thr):
    """Append the visit of (tiles, a), then update the weights and decay the traces.

    Entries ``t1 .. t1 + len(tiles)`` become ``(tile * n_actions + a, 1.0)`` (the buffers have room);
    then ``wflat[tidx[i]] += step * coef[i]`` for every live entry in buffer order (``np.add.at``)
    and, when ``decay > 0``, ``coef *= decay``. Returns how many leading entries fell below ``thr``
    after the decay (the coefficients are non-decreasing, so they form a prefix); 0 when ``decay``
    is 0 (the caller clears the buffer).
    """
    end = t1
    for j in range(len(tiles)):
        tidx[end] = tiles[j] * n_actions + a
        coef[end] = 1.0
        end += 1
    for i in range(t0, end):
        wflat[tidx[i]] += step * coef[i]
    if decay == 0.0:
        return 0
    for i in range(t0, end):
        coef[i] *= decay
    dead = 0
    for i in range(t0, end):
        if coef[i] < thr:
            dead += 1
        else:
            break
    return dead
