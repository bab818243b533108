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
  of entries that fell below the threshold;
- :func:`td_update`: a linear learner's whole ``update`` (Q(s', .), Q(s, a), the target, Watkins' cut,
  delta, then :func:`trace_step`), the Python lines of :meth:`learners.agents._TDLambda.update`;
- :func:`greedy`: the argmax of Q(s, .), the tied actions as a bit mask;
- :func:`act_update`: :func:`greedy` then :func:`td_update` in one call (``act`` then ``update``).

Imported on first use, so that importing the toolkit does not load numba.
"""

from __future__ import annotations

import math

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
    if decay == 0.0:
        for i in range(t0, end):
            wflat[tidx[i]] += step * coef[i]
        return 0
    # one pass: each entry's add (in buffer order, with its coefficient before the decay), then its decay;
    # the entries below thr after the decay are a prefix (the coefficients are non-decreasing)
    dead = 0
    alive = False
    for i in range(t0, end):
        wflat[tidx[i]] += step * coef[i]
        c = coef[i] * decay
        coef[i] = c
        if not alive:
            if c < thr:
                dead += 1
            else:
                alive = True
    return dead


@njit(cache=True)
def td_update(weights, wflat, tidx, coef, t0, t1, tiles, a, tiles_next, a_next, reward, gk, lam, watkins,
              step_size, thr):
    """One linear TD(lambda) step of :meth:`learners.agents._TDLambda.update`, its Python lines in one call.

    ``Q(s', .)`` and ``Q(s, a)`` as :func:`q_sum` adds them (tile order from the first);
    ``target = max_b Q(s', b)`` (Python's ``max``: the first maximal value) when ``watkins``, else
    ``Q(s', a_next)``; ``decay = gk * lam``, 0 (Watkins' cut) when ``Q(s', a_next) < target``;
    ``delta = reward + gk * target - Q(s, a)``; then :func:`trace_step` with ``step_size * delta``
    on the live entries ``t0 .. t1`` (the buffers have room for the new ones). Returns the live
    entries after it, ``(t0, t1)``: the ones below ``thr`` dropped, none left after a cut.
    """
    n_a = weights.shape[1]
    first = tiles_next[0]
    q_an = weights[first, a_next]
    for t in range(1, len(tiles_next)):
        q_an += weights[tiles_next[t], a_next]
    decay = gk * lam
    if watkins:
        target = weights[first, 0]
        for t in range(1, len(tiles_next)):
            target += weights[tiles_next[t], 0]
        for b in range(1, n_a):
            v = weights[first, b]
            for t in range(1, len(tiles_next)):
                v += weights[tiles_next[t], b]
            if v > target:
                target = v
        if q_an != target:
            decay = 0.0
    else:
        target = q_an
    q_sa = weights[tiles[0], a]
    for t in range(1, len(tiles)):
        q_sa += weights[tiles[t], a]
    delta = reward + gk * target - q_sa
    dead = trace_step(wflat, tidx, coef, t0, t1, tiles, a, n_a, step_size * delta, decay, thr)
    t1 += len(tiles)
    t0 += dead
    if decay == 0.0 or t0 == t1:
        return 0, 0
    return t0, t1


@njit(cache=True)
def _argmax(weights, tiles):
    """``(best, mask, same)`` of ``Q(s, .)`` (:func:`q_sum`'s sums): the first largest action, the bit mask of
    the actions equal to it, and whether those are all the same double (False when +0.0 and -0.0 tie);
    ``best = -1`` when a value is NaN or there are more than 62 actions."""
    n_a = weights.shape[1]
    if n_a > 62:
        return -1, 0, False
    best = -1
    top = 0.0
    mask = 0
    same = True
    first = tiles[0]
    for b in range(n_a):
        v = weights[first, b]
        for t in range(1, len(tiles)):
            v += weights[tiles[t], b]
        if v != v:
            return -1, 0, False
        if best < 0 or v > top:
            best, top, mask, same = b, v, 1 << b, True
        elif v == top:
            mask |= 1 << b
            if math.copysign(1.0, v) != math.copysign(1.0, top):
                same = False
    return best, mask, same


@njit(cache=True)
def greedy(weights, tiles):
    """The greedy action on ``Q(s, .)`` (:func:`q_sum`'s sums): the unique largest ``a``, or ``-mask`` when
    several tie for the largest (bit ``b`` of ``mask`` set for each tied ``b``; the caller breaks the tie),
    or -1 when a value is NaN or there are more than 62 actions (the caller uses the Python list)."""
    best, mask, _ = _argmax(weights, tiles)
    if best < 0 or mask == 1 << best:
        return best
    return -mask


@njit(cache=True)
def act_update(weights, wflat, tidx, coef, t0, t1, tiles, a, tiles_next, a_next, reward, gk, lam, watkins,
               step_size, thr):
    """:func:`td_update` with ``a_next`` the greedy action in ``s'`` when ``a_next < 0`` (:func:`greedy`, on the
    weights before the update). Returns ``(a_next, t0, t1)``.

    When several actions tie for the largest ``Q(s', .)`` the update is the same whichever of them is
    taken (``a_next`` enters only through ``Q(s', a_next)``, equal for all of them, and Watkins' cut,
    which none of them makes), so it is made and ``-mask`` returned for the caller to pick one;
    unless the tied values differ in the sign of a zero, or one is NaN: then nothing is updated and
    -1 returned (``t0, t1`` as given), for the caller to do it.
    """
    if a_next < 0:
        best, mask, same = _argmax(weights, tiles_next)
        if best < 0 or not same:
            return -1, t0, t1
        a_next = best if mask == 1 << best else -mask
    else:
        best = a_next
    t0, t1 = td_update(weights, wflat, tidx, coef, t0, t1, tiles, a, tiles_next, best, reward, gk, lam, watkins,
                       step_size, thr)
    return a_next, t0, t1
