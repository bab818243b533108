"""Load a goalkeeper from a short spec string (the CLI's and the environments' ``keeper``).

``load_keeper(spec)`` accepts:

- ``"agent2d"``: :class:`~scripted_keeper.agent2d.Agent2DKeeper` (the default, HFO's keeper);
- ``"line"``: :class:`~scripted_keeper.simple.LineKeeper`;
- ``"static"``: :class:`~scripted_keeper.simple.StaticKeeper`;
- ``"package.module:ClassName"``: the class is imported from the import path and instantiated
  without arguments;
- ``"path/to/file.py:ClassName"``: the same from a Python file (no import path needed).

A keeper is an object with a string ``name`` and callable ``reset`` and ``act``
(see :mod:`scripted_keeper.base`). Every failure raises
:class:`~scripted_keeper.base.KeeperError` naming the spec. Two kinds:

- a bad spec (unknown name, no such module or file, no such class, not a keeper): the
  error has no cause (``from None``); a module that is not found says whether the
  current directory is on the import path;
- the keeper's own code raised (its module on import, its constructor): the error's
  ``__cause__`` is that exception, as for a keeper that raises in play
  (:class:`hfo_sim.game.HFOGame`); :func:`raised_by_keeper` finds it.

A spec that is not a string raises TypeError.
"""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

from scripted_keeper.agent2d import Agent2DKeeper
from scripted_keeper.base import KeeperError
from scripted_keeper.simple import LineKeeper, StaticKeeper

#: The shipped keepers by name.
KEEPERS = {"agent2d": Agent2DKeeper, "line": LineKeeper, "static": StaticKeeper}

def _one_line(exc: BaseException) -> str:
    """``Type: message`` of an exception on one line."""
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


_ALLOWED = "allowed: 'agent2d', 'line', 'static', 'package.module:ClassName' or 'path/to/file.py:ClassName'"


def is_keeper(obj) -> bool:
    """True when ``obj`` has a string ``name`` and callable ``reset`` and ``act``."""
    return (isinstance(getattr(obj, "name", None), str)
            and callable(getattr(obj, "reset", None))
            and callable(getattr(obj, "act", None)))


def as_keeper(keeper):
    """A keeper object for an environment's ``keeper=`` argument: None (the default keeper) and
    keeper objects are returned as they are, a spec string (``"line"``, ...) is loaded."""
    return load_keeper(keeper) if isinstance(keeper, str) else keeper


def raised_by_keeper(error: BaseException) -> BaseException | None:
    """The exception the keeper's own code raised behind ``error`` (a chain of KeeperErrors), or None
    when ``error`` is about the spec or a command, not an exception of the keeper's code."""
    cause = error.__cause__
    while isinstance(cause, KeeperError):
        cause = cause.__cause__
    return cause


def _import_path_hint(module_name: str, attr: str) -> str:
    on_path = any(os.path.abspath(p or os.curdir) == os.getcwd() for p in sys.path)
    where = ("the import path includes the current directory" if on_path
             else "the current directory is not on the import path")
    return (f"no module {module_name!r} on the import path ({where}); give the file instead, as "
            f"path/to/{module_name.rsplit('.', 1)[-1]}.py:{attr}, or add its folder to PYTHONPATH")


def _import_file(spec: str, filename: str):
    """The module of a keeper file ``filename`` (imported under a name of its own)."""
    import importlib.util

    path = Path(filename).expanduser()
    if not path.is_file():
        raise KeeperError(f"keeper spec {spec!r}: no such file {str(path)!r}") from None
    name = f"keeper_plugin_{path.stem}_{abs(hash(str(path.resolve())))}"
    module_spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module
    try:
        module_spec.loader.exec_module(module)
    except BaseException as exc:
        del sys.modules[name]
        if not isinstance(exc, Exception):
            raise
        raise KeeperError(f"keeper spec {spec!r}: {str(path)!r} raised on import ({_one_line(exc)})") from exc
    return module


def _import_module(spec: str, module_name: str, attr: str):
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name is not None and (module_name == exc.name or module_name.startswith(exc.name + ".")):
            raise KeeperError(f"keeper spec {spec!r}: {_import_path_hint(module_name, attr)}") from None
        raise KeeperError(f"keeper spec {spec!r}: module {module_name!r} failed to import "
                          f"({_one_line(exc)})") from exc
    except Exception as exc:  # errors raised by the module itself
        raise KeeperError(f"keeper spec {spec!r}: module {module_name!r} failed to import "
                          f"({_one_line(exc)})") from exc


def load_keeper(spec: str):
    """A new keeper instance for ``spec`` (see the module docstring); KeeperError naming the spec on failure."""
    if not isinstance(spec, str):
        raise TypeError(f"keeper spec must be a str, got {type(spec).__name__}; {_ALLOWED}")
    name = spec.strip()
    if name in KEEPERS:
        return KEEPERS[name]()
    module_name, sep, attr = name.rpartition(":")
    if not sep or not module_name or not attr:
        raise KeeperError(f"unknown keeper spec {spec!r}; {_ALLOWED}")
    if module_name.endswith(".py") or "/" in module_name or os.sep in module_name:
        module = _import_file(spec, module_name)
    else:
        module = _import_module(spec, module_name, attr)
    obj = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise KeeperError(f"keeper spec {spec!r}: {module_name!r} has no attribute {attr!r}") from None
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
