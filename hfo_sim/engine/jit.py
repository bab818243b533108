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
function ... empty"): make it an :func:`alloc_kernel`, or, for a small working array of a
size known when the module is written, take it from :func:`stack_array`. Nothing else
changes: the arithmetic is the same, so results are bit for bit those of plain
``njit(cache=True)``.

- :func:`stack_array`: a working array in the calling kernel's stack frame (no heap
  allocation, no reference count), usable in either kind of kernel. Its contents start
  undefined, like ``np.empty``'s, and it lives until the kernel that called it returns:
  never return it or keep it in a record.
"""

from __future__ import annotations

import math

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

__all__ = ["kernel", "alloc_kernel", "stack_array"]


def kernel(fn):
    """``njit(cache=True)`` without numba's reference counting: for kernels that create and return no array."""
    return njit(cache=True, _nrt=False)(fn)


def alloc_kernel(fn):
    """``njit(cache=True)`` with numba's reference counting: for kernels that create arrays."""
    return njit(cache=True, _nrt=True)(fn)


@intrinsic(prefer_literal=True)
def stack_array(typingctx, shape, dtype):
    """``stack_array(shape, dtype)`` inside a kernel: a C-ordered array like ``np.empty(shape, dtype)``
    in the kernel's stack frame. ``shape``: an int or a tuple of ints, each a module constant (numba
    must see their values when it compiles); ``dtype``: a numpy number type such as ``np.float64``.

    The space is reserved once in the kernel's entry block, so a call in a loop reuses it.
    """
    dims = [shape] if isinstance(shape, types.IntegerLiteral) else list(getattr(shape, "types", ()))
    if not dims or not all(isinstance(d, types.IntegerLiteral) and d.literal_value > 0 for d in dims):
        return None
    dims = [d.literal_value for d in dims]
    dt = dtype.dtype if hasattr(dtype, "dtype") else dtype.instance_type
    arrty = types.Array(dt, len(dims), "C")

    def codegen(context, builder, sig, args):
        lty = context.get_data_type(dt)
        space = cgutils.alloca_once(builder, ir.ArrayType(lty, math.prod(dims)))
        itemsize = context.get_abi_sizeof(lty)
        strides, step = [], itemsize
        for d in reversed(dims):
            strides.insert(0, step)
            step *= d

        def intp(v):
            return context.get_constant(types.intp, v)

        ary = context.make_array(arrty)(context, builder)
        populate_array(ary, data=builder.bitcast(space, lty.as_pointer()),
                       shape=cgutils.pack_array(builder, [intp(d) for d in dims]),
                       strides=cgutils.pack_array(builder, [intp(v) for v in strides]),
                       itemsize=intp(itemsize), meminfo=None)
        return ary._getvalue()

    return arrty(shape, dtype), codegen
