"""The two ways the engine compiles a numba kernel: with or without numba's reference counting.

numba counts references to every array a kernel holds (NRT_incref / NRT_decref, atomic
operations): a kernel taking a :data:`hfo_sim.engine.state.Field` (a tuple of six
arrays) typically increments and decrements all six at every call, and the engine's
behaviours make thousands of such calls per cycle. Kernels that create no array need
none of that: the arrays they read and write belong to their caller (ultimately the
Python :class:`hfo_sim.engine.state.Batch`), which keeps them alive for the whole call.

- :func:`kernel`: ``njit(cache=True)`` without reference counting, for kernels that
  create no array (no ``np.empty``, ``np.zeros``, lists ...) and return none. numba
  passes the setting on to the callees that set none themselves.
- :func:`alloc_kernel`: ``njit(cache=True)`` with reference counting, for kernels that
  create arrays (or receive new ones from a callee); callable from either kind.

A :func:`kernel` that creates an array does not compile (numba: "No implementation of
function ... empty"): make it an :func:`alloc_kernel`. Nothing else changes: the
arithmetic is the same, so results are bit for bit those of plain ``njit(cache=True)``.
"""

from __future__ import annotations

from numba import njit

__all__ = ["kernel", "alloc_kernel"]


def kernel(fn):
    """``njit(cache=True)`` without numba's reference counting: for kernels that create and return no array."""
    return njit(cache=True, _nrt=False)(fn)


def alloc_kernel(fn):
    """``njit(cache=True)`` with numba's reference counting: for kernels that create arrays."""
    return njit(cache=True, _nrt=True)(fn)
