"""What every command line shares: one meaning per option name, counts in words, limits in --help."""

from __future__ import annotations

import argparse

import pytest

from hfo_sim import bench, replay, report, train
from hfo_sim.cli import UsageError, check_output_file, int_in_range, plural
from scripted_keeper import evaluate

#: Options that several CLIs have, each with one meaning everywhere.
SHARED = {"--episodes": "episodes", "--seed": "seed", "--attackers": "attackers", "--out": "folder",
          "--record": "record"}


def _visible_options(parser: argparse.ArgumentParser) -> dict[str, str]:
    return {opt: (a.help or "") for a in parser._actions if a.help != argparse.SUPPRESS
            for opt in a.option_strings if opt not in ("-h", "--help")}


def test_an_option_name_means_one_thing_in_every_cli():
    parsers = {"train": train.build_parser(), "evaluate": evaluate.build_parser(), "replay": replay.build_parser(),
               "bench": bench.build_parser(), "report": report.build_parser()}
    seen: dict[str, list[tuple[str, str]]] = {}
    for name, parser in parsers.items():
        for opt, text in _visible_options(parser).items():
            seen.setdefault(opt, []).append((name, text))
    shared = {opt: uses for opt, uses in seen.items() if len(uses) > 1}
    assert set(shared) <= set(SHARED), sorted(shared)
    for opt, uses in shared.items():
        assert all(SHARED[opt] in text.lower() for _, text in uses), (opt, uses)
    # --offense is the keeper harness's attacking policy; train's count of attackers is --attackers
    assert "--offense" not in _visible_options(parsers["train"]) and "--attackers" in _visible_options(parsers["train"])


def test_plural_counts():
    assert [plural(n, "run") for n in (0, 1, 2, 1000)] == ["0 runs", "1 run", "2 runs", "1,000 runs"]
    assert plural(1, "entry", "entries") == "1 entry" and plural(3, "entry", "entries") == "3 entries"


def test_int_in_range_names_the_flag_and_the_limits():
    parse = int_in_range("--runs", 1, 10_000)
    assert parse("7") == 7
    for bad in ("0", "10001", "x"):
        with pytest.raises(argparse.ArgumentTypeError, match=r"--runs must be an int in \[1, 10,000\]"):
            parse(bad)


def test_check_output_file_creates_nothing(tmp_path):
    target = tmp_path / "new" / "deeper" / "team.npz"
    assert check_output_file(target, "--save-agents") == target
    assert not (tmp_path / "new").exists()
    with pytest.raises(UsageError, match="is a folder"):
        check_output_file(f"{tmp_path}/", "--json")
