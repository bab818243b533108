"""Argument checks shared by the simulator, the environments and the tools (one wording everywhere).

``learners`` and ``advising`` stand alone (they import nothing of ``hfo_sim``) and keep their
own checks.
"""

from __future__ import annotations

import numpy as np

__all__ = ["is_int", "check_int"]


def is_int(value) -> bool:
    """Whether ``value`` is an integer (a Python or numpy int; not a bool)."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def check_int(name: str, value, lo: int | None = None, hi: int | None = None, *, error=ValueError,
              type_error=TypeError, note: str = "") -> int:
    """``value`` as an int if it is one in [``lo``, ``hi``] (either bound may be None).

    A value that is not an int raises ``type_error``, one out of range ``error``; both messages
    read ``"<name> must be an int in [lo, hi]<note>, got ..."`` (``note``, e.g. ``" (cells per
    side)"``, follows the range).
    """
    if lo is None and hi is None:
        allowed = "an int"
    elif hi is None:
        allowed = f"an int >= {lo}"
    elif lo is None:
        allowed = f"an int <= {hi}"
    else:
        allowed = f"an int in [{lo}, {hi}]"
    if not is_int(value):
        raise type_error(f"{name} must be {allowed}{note}, got {type(value).__name__} {value!r}")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise error(f"{name} must be {allowed}{note}, got {value!r}")
    return int(value)
