"""Command-line plumbing shared by every CLI of the project (train, report, replay, bench, evaluate).

The rules every ``main`` follows (:func:`run_main` applies them):

- bad input: one line on stderr naming what was wrong and what is allowed, exit code 2,
  before anything is written (:class:`Parser` raises :class:`UsageError` instead of
  printing a usage dump);
- Ctrl-C: one line, exit code 130, no traceback;
- ``--help``: exit 0.

A bug in user code (e.g. a keeper plug-in that raises) is not bad input: its traceback is
printed and the exit code is 1; each CLI decides where that applies.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

#: Exit codes shared by every CLI.
EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class UsageError(ValueError):
    """Bad command-line input: reported as one line, exit code 2."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors raise :class:`UsageError` (``--help`` still exits 0)."""

    def error(self, message):
        raise UsageError(message)


def int_in_range(name: str, minimum: int, maximum: int | None = None):
    """An argparse type: an int in [``minimum``, ``maximum``] (no upper limit when None),
    else a message naming ``name`` and the allowed range."""
    allowed = f"an int >= {minimum}" if maximum is None else f"an int in [{minimum}, {maximum:,}]"

    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {allowed}, got {text!r}") from None
        if v < minimum or (maximum is not None and v > maximum):
            raise argparse.ArgumentTypeError(f"{name} must be {allowed}, got {v}")
        return v
    return parse


def int_at_least(name: str, minimum: int):
    """An argparse type: an int >= ``minimum`` (see :func:`int_in_range`)."""
    return int_in_range(name, minimum)


def plural(n: int, word: str, many: str | None = None) -> str:
    """``"1 run"``, ``"2 runs"``, ``"1,000 configurations"``: the count with the word in the right number."""
    return f"{n:,} {word if n == 1 else (many or word + 's')}"


def one_line(text) -> str:
    """``text`` (or an exception's message) with every run of whitespace folded into one space."""
    return " ".join(str(text).split())


def check_output_file(path, flag: str) -> Path:
    """Check before anything runs that a file can be written at ``path`` (given as ``flag``).

    The path must not be a folder and its nearest existing ancestor must be a writable
    folder (missing folders are created later, when the file is written). Raises
    :class:`UsageError` naming the flag and the problem; creates nothing.
    """
    text = os.fspath(path)
    path = Path(path)
    if path.is_dir() or text.endswith(("/", os.sep)):
        raise UsageError(f"{flag} {text} is a folder; give a file name")
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{flag} {path}: {parent} is not a folder, so the file cannot be written")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"{flag} {path}: the folder {parent} is not writable")
    return path


def run_main(prog: str, body, argv=None, interrupted: str = "interrupted") -> int:
    """Run ``body(argv) -> int`` under the shared rules; returns the exit code.

    UsageError: ``prog: error: <one line>``, 2. KeyboardInterrupt: ``prog: <interrupted>``, 130.
    SystemExit (``--help``): its code.
    """
    try:
        return body(argv)
    except SystemExit as exc:        # --help, or a body that exits on purpose
        if isinstance(exc.code, int) or exc.code is None:
            return exc.code or EXIT_OK
        print(f"{prog}: error: {one_line(exc.code)}", file=sys.stderr)
        return EXIT_USAGE
    except UsageError as exc:
        print(f"{prog}: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"{prog}: {interrupted}", file=sys.stderr)
        return EXIT_INTERRUPTED


def exit_process(code: int) -> None:
    """End a CLI process (its ``__main__``) with ``code``; 130 exactly, also after Ctrl-C.

    CPython ends a process by killing itself with SIGINT when a KeyboardInterrupt ever
    escaped code run from a string (as some libraries do while they import), even if the
    program caught it later; the status is then "killed by SIGINT", not 130. After a Ctrl-C
    that was reported (nothing is left to clean up: workers stopped, files closed), the
    process therefore leaves through ``os._exit`` once its output is flushed.
    """
    if code == EXIT_INTERRUPTED:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(code)
    sys.exit(code)
