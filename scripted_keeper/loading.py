"""Load a goalkeeper from a short spec string (the CLI's and the experiment files' ``--keeper``).

``load_keeper(spec)`` accepts:

- ``"agent2d"``: :class:`~scripted_keeper.agent2d.Agent2DKeeper` (the default, HFO's keeper);
- ``"line"``: :class:`~scripted_keeper.simple.LineKeeper`;
- ``"static"``: :class:`~scripted_keeper.simple.StaticKeeper`;
- ``"package.module:ClassName"``: the class is imported and instantiated without arguments.

A keeper is an object with a string ``name`` and callable ``reset`` and ``act``
(see :mod:`scripted_keeper.base`). A module that fails to import, a missing
class, a class whose constructor raises, or an object that is not a keeper raises
:class:`~scripted_keeper.base.KeeperError` naming the spec. A spec that is not a
string raises TypeError.
"""

from __future__ import annotations

import importlib

from scripted_keeper.agent2d import Agent2DKeeper
from scripted_keeper.base import KeeperError
from scripted_keeper.simple import LineKeeper, StaticKeeper

#: The shipped keepers by name.
KEEPERS = {"agent2d": Agent2DKeeper, "line": LineKeeper, "static": StaticKeeper}

def _one_line(exc: BaseException) -> str:
    """``Type: message`` of an exception on one line."""
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


_ALLOWED = "allowed: 'agent2d', 'line', 'static' or 'package.module:ClassName'"


def is_keeper(obj) -> bool:
    """True when ``obj`` has a string ``name`` and callable ``reset`` and ``act``."""
    return (isinstance(getattr(obj, "name", None), str)
            and callable(getattr(obj, "reset", None))
            and callable(getattr(obj, "act", None)))


def load_keeper(spec: str):
    """A new keeper instance for ``spec`` (see the module docstring); KeeperError naming the spec on failure."""
    if not isinstance(spec, str):
        raise TypeError(f"keeper spec must be a str, got {type(spec).__name__}; {_ALLOWED}")
    name = spec.strip()
    if name in KEEPERS:
        return KEEPERS[name]()
    module_name, sep, attr = name.partition(":")
    if not sep or not module_name or not attr:
        raise KeeperError(f"unknown keeper spec {spec!r}; {_ALLOWED}")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # any import failure, including errors raised by the module itself
        raise KeeperError(f"keeper spec {spec!r}: module {module_name!r} failed to import "
                          f"({_one_line(exc)})") from exc
    obj = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError as exc:
            raise KeeperError(f"keeper spec {spec!r}: {module_name!r} has no attribute {attr!r}") from exc
    if not isinstance(obj, type):
        raise KeeperError(f"keeper spec {spec!r}: {attr!r} is not a keeper class (it is of type {type(obj).__name__})")
    try:
        keeper = obj()
    except Exception as exc:
        raise KeeperError(f"keeper spec {spec!r}: {attr}() raised {_one_line(exc)}") from exc
    if not is_keeper(keeper):
        raise KeeperError(f"keeper spec {spec!r}: {attr} is not a keeper "
                          "(needs a str 'name' and methods reset(rng) and act(view))")
    return keeper
