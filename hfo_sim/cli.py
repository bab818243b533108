"""Command-line plumbing shared by ``hfo_sim.train``, ``hfo_sim.report`` and ``scripted_keeper.evaluate``.

Bad input ends with one line on stderr and exit code 2, never a usage dump or a
traceback: :class:`Parser` raises :class:`UsageError` instead of exiting, and each
``main`` turns it into that line.
"""

from __future__ import annotations

import argparse


class UsageError(ValueError):
    """Bad command-line input: reported as one line, exit code 2."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors raise :class:`UsageError` (``--help`` still exits 0)."""

    def error(self, message):
        raise UsageError(message)


def int_at_least(name: str, minimum: int):
    """An argparse type: an int >= ``minimum``, else a message naming ``name`` and the allowed range."""
    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an int >= {minimum}, got {text!r}") from None
        if v < minimum:
            raise argparse.ArgumentTypeError(f"{name} must be an int >= {minimum}, got {v}")
        return v
    return parse
