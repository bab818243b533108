"""libstdc++'s ``std::sort`` (GCC >= 4.9, ``bits/stl_algo.h``) as numba kernels: the order agent2d's sorts give.

``std::sort`` is an unstable introsort (median-of-three pivot, a final insertion sort, a
heap sort past the depth limit), so elements that compare equal come out in an order that
depends on the algorithm; the agents' searches keep the first of equals, so the order
matters. :func:`std_sort_indices` sorts an index array by two keys, lexicographically:
``i`` comes before ``j`` when ``keys[i] < keys[j]``, or they are equal and
``keys2[i] < keys2[j]`` (a single-key comparator passes zeros as ``keys2``). Used by the
short dribble generator (``CooperativeAction::DistCompare``) and the kick table
(``KickTable::TableCmp``: speed descending, then power ascending).
"""

from __future__ import annotations

import numpy as np

from hfo_sim.engine.jit import alloc_kernel, kernel

__all__ = ["std_sort_indices"]

SORT_THRESHOLD = 16              # libstdc++ _S_threshold


@kernel
def _less(keys, keys2, i, j):
    """The comparator: element i before element j."""
    return keys[i] < keys[j] or (keys[i] == keys[j] and keys2[i] < keys2[j])


@kernel
def _heap_adjust(keys, keys2, order, first, hole, length, value):
    """libstdc++ std::__adjust_heap + __push_heap on order[first:first+length] (max-heap by the keys)."""
    top = hole
    second = hole
    while second < (length - 1) // 2:
        second = 2 * (second + 1)
        if _less(keys, keys2, order[first + second], order[first + second - 1]):
            second -= 1
        order[first + hole] = order[first + second]
        hole = second
    if (length & 1) == 0 and second == (length - 2) // 2:
        second = 2 * (second + 1)
        order[first + hole] = order[first + second - 1]
        hole = second - 1
    parent = (hole - 1) // 2
    while hole > top and _less(keys, keys2, order[first + parent], value):
        order[first + hole] = order[first + parent]
        hole = parent
        parent = (hole - 1) // 2
    order[first + hole] = value


@kernel
def _heap_sort(keys, keys2, order, first, last):
    """libstdc++ std::__partial_sort(first, last, last): make_heap then sort_heap (introsort's fallback)."""
    length = last - first
    if length >= 2:
        parent = (length - 2) // 2
        while True:
            _heap_adjust(keys, keys2, order, first, parent, length, order[first + parent])
            if parent == 0:
                break
            parent -= 1
    while last - first > 1:
        last -= 1
        value = order[last]
        order[last] = order[first]
        _heap_adjust(keys, keys2, order, first, 0, last - first, value)


@kernel
def _move_median_to_first(keys, keys2, order, result, a, b, c):
    """libstdc++ std::__move_median_to_first."""
    ia = order[a]
    ib = order[b]
    ic = order[c]
    if _less(keys, keys2, ia, ib):      # a < b: the median is b, c or a
        s = b if _less(keys, keys2, ib, ic) else (c if _less(keys, keys2, ia, ic) else a)
    else:                                # b <= a: the median is a, c or b
        s = a if _less(keys, keys2, ia, ic) else (c if _less(keys, keys2, ib, ic) else b)
    order[result], order[s] = order[s], order[result]


@kernel
def _unguarded_partition(keys, keys2, order, first, last, pivot):
    """libstdc++ std::__unguarded_partition around the element at ``pivot``."""
    ip = order[pivot]
    while True:
        while _less(keys, keys2, order[first], ip):
            first += 1
        last -= 1
        while _less(keys, keys2, ip, order[last]):
            last -= 1
        if not first < last:
            return first
        order[first], order[last] = order[last], order[first]
        first += 1


@kernel
def _unguarded_linear_insert(keys, keys2, order, last):
    """libstdc++ std::__unguarded_linear_insert."""
    value = order[last]
    nxt = last - 1
    while _less(keys, keys2, value, order[nxt]):
        order[last] = order[nxt]
        last = nxt
        nxt -= 1
    order[last] = value


@kernel
def _insertion_sort(keys, keys2, order, first, last):
    """libstdc++ std::__insertion_sort."""
    if first == last:
        return
    for i in range(first + 1, last):
        if _less(keys, keys2, order[i], order[first]):
            value = order[i]
            for j in range(i, first, -1):
                order[j] = order[j - 1]
            order[first] = value
        else:
            _unguarded_linear_insert(keys, keys2, order, i)


@alloc_kernel
def std_sort_indices(keys, keys2, order, n):
    """libstdc++ std::sort of order[0:n] by (keys, keys2) lexicographically (introsort, then the final insertion sort).

    The source sorts the dribble candidates with ``std::sort`` and
    ``CooperativeAction::DistCompare`` (squared distance to the goal); equal keys keep the
    order this unstable algorithm gives them, which matters because the chain search keeps
    the first of equally valued candidates. The recursion of ``__introsort_loop`` is run with
    an explicit stack (the segments are disjoint, so the order of processing does not matter).
    Choice: the GCC >= 4.9 variant (median of first + 1, middle, last - 1 moved to first).
    """
    if n <= 1:
        return
    depth = 0
    m = n
    while m > 1:       # std::__lg(n)
        m >>= 1
        depth += 1
    stack_first = np.empty(64, dtype=np.int64)
    stack_last = np.empty(64, dtype=np.int64)
    stack_depth = np.empty(64, dtype=np.int64)
    sp = 0
    stack_first[0] = 0
    stack_last[0] = n
    stack_depth[0] = 2 * depth
    sp = 1
    while sp > 0:
        sp -= 1
        first = stack_first[sp]
        last = stack_last[sp]
        limit = stack_depth[sp]
        while last - first > SORT_THRESHOLD:
            if limit == 0:
                _heap_sort(keys, keys2, order, first, last)
                break
            limit -= 1
            mid = first + (last - first) // 2
            _move_median_to_first(keys, keys2, order, first, first + 1, mid, last - 1)
            cut = _unguarded_partition(keys, keys2, order, first + 1, last, first)
            stack_first[sp] = cut
            stack_last[sp] = last
            stack_depth[sp] = limit
            sp += 1
            last = cut
    if n > SORT_THRESHOLD:
        _insertion_sort(keys, keys2, order, 0, SORT_THRESHOLD)
        for i in range(SORT_THRESHOLD, n):
            _unguarded_linear_insert(keys, keys2, order, i)
    else:
        _insertion_sort(keys, keys2, order, 0, n)
