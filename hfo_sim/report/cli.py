"""``python -m hfo_sim.report RESULTS_DIR [--out DIR] [--zoom-from EPISODE]``."""

from __future__ import annotations

import argparse
import math

from hfo_sim.cli import Parser, UsageError, run_main

from .make import make_report


def _episode(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number; use a training episode >= 0") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; use a training episode >= 0")
    return v


def main(argv=None) -> int:
    """``python -m hfo_sim.report RESULTS_DIR [--out DIR] [--zoom-from EPISODE]``; 0 on success, 2 on bad input."""
    return run_main("hfo_sim.report", _main, argv)


def build_parser() -> Parser:
    parser = Parser(prog="python -m hfo_sim.report",
                    description="Tables, tests and figures of a results folder of hfo_sim.train.")
    parser.add_argument("results_dir", help="the results folder (holds manifest.json and runs/)")
    parser.add_argument("--out", default=None,
                        help="output folder for the report and the tidy CSVs; nothing is then written into "
                             "RESULTS_DIR (default: RESULTS_DIR/report, the tidy CSVs into RESULTS_DIR)")
    parser.add_argument("--zoom-from", type=_episode, default=None, metavar="EPISODE",
                        help="first training episode of the zoomed learning-curve plots")
    return parser


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    try:
        out = make_report(args.results_dir, args.out, zoom_from=args.zoom_from)
    except (ValueError, TypeError, OSError) as exc:
        raise UsageError(str(exc)) from None
    print(out / "summary.md")
    return 0
