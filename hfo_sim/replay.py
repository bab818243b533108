"""``python -m hfo_sim.replay FILE.rrd``: replay recorded episodes in the rerun viewer, or list them.

Options:

- ``--list``: print the recorded episodes (index, labels, outcome, cycles, their range on the
  ``cycle`` timeline) read back with rerun's own reader (``rerun.chunk.RrdReader``); no viewer.
- ``--goals``: print the range of every successful episode (GOAL / CAPTURED / COVERED), open
  the viewer and drive it (``rerun.experimental.ViewerClient``): the time panel selects and
  loops over the first goal, the cursor at its start; from a terminal, Enter jumps to the next
  goal. If that API is unavailable, the plain viewer is opened with a blueprint ``.rbl``
  selecting the first goal.
- ``--web``: serve the web viewer (``rerun FILE --web-viewer``) instead of the native one
  (with ``--goals``: plus the ``.rbl`` selecting the first goal).
- ``--screenshot PNG [--at CYCLE]``: render the first goal (3 cycles before its end, or CYCLE)
  in a headless viewer and save it; needs a Vulkan adapter (a GPU, or Mesa's lavapipe:
  ``apt-get install mesa-vulkan-drivers``). How ``docs/replay.png`` was made.

Exit codes: 0 on success, and also when there is no display (neither DISPLAY nor
WAYLAND_DISPLAY is set): then the episodes are listed and the command to view the file
(``rerun FILE.rrd --web-viewer``, or copying it to a machine with a display) is printed,
since nothing is wrong with the file or the request. 2 for bad arguments, a missing or
unreadable file or an ``--at`` outside the recording (one-line error, as every CLI of the
project). 1 when ``--screenshot`` fails: one line saying what to install when there is no
graphics adapter (the viewer's Rust panic is not shown). 130 on Ctrl-C. Otherwise the
viewer's own exit code.

Units: the ``cycle`` timeline counts simulation cycles (HFO, 100 ms each) or steps (grids).
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

from hfo_sim.cli import EXIT_FAILED, Parser, UsageError, exit_process, int_in_range, run_main
from hfo_sim.recording import APPLICATION_ID, SUCCESS_STATUSES, TIMELINE

__all__ = ["RecordingError", "ScreenshotError", "goal_blueprint", "main", "read_entities", "read_episodes", "read_meta", "read_rows",
           "screenshot", "select", "show", "spawn_viewer"]


class RecordingError(ValueError):
    """The file is missing or is not a readable rerun recording of hfo_sim episodes."""


def _reader(path):
    import rerun as rr

    p = Path(path)
    if not p.is_file():
        raise RecordingError(f"no such recording file: {p}")
    try:
        with warnings.catch_warnings():      # a file without footer (writer killed) is read by a full scan
            warnings.simplefilter("ignore")
            reader = rr.chunk.RrdReader(str(p))
            recs = reader.recordings()
    except Exception as e:  # rerun raises its own exception types for bad files
        raise RecordingError(f"{p} is not a readable .rrd file ({_first_line(e)})") from None
    if not recs:
        raise RecordingError(f"{p} holds no recording (only blueprints)")
    return reader, recs[0]


def _chunks(path, content: str | None = None, is_static: bool | None = None):
    """The recording's chunks, optionally only those of one entity (``content``) or of one kind.

    Uses the file's manifest (``RrdReader.store()``: chunks load on demand, so reading the
    ``/episodes`` rows of a large file is cheap) and falls back to a full scan for a file
    without one (e.g. a recording whose writer was killed before ``close()``).
    """
    reader, store = _reader(path)
    try:
        try:
            stream = reader.store(store=store).stream()
        except Exception:
            stream = reader.stream(store=store)
        if content is not None or is_static is not None:
            stream = stream.filter(content=content, is_static=is_static)
        for ch in stream:
            yield ch
    except RecordingError:
        raise
    except Exception as e:
        raise RecordingError(f"{path} is damaged ({_first_line(e)})") from None


def _first_line(e: Exception) -> str:
    text = str(e).strip()
    return f"{type(e).__name__}: {text.splitlines()[0]}" if text else type(e).__name__


def _unwrap(v):
    if isinstance(v, list):
        return v[0] if len(v) == 1 else v
    return v


def read_rows(path, entity: str) -> list[dict]:
    """Every temporal row logged to ``entity`` (e.g. ``/world/ball``), as dicts of column -> value.

    Columns are the timelines (``cycle``, ``episode_cycle``, ``episode``) and the components
    (e.g. ``Points2D:positions``: a list of [x, y] in view coordinates, y negated).
    Rows are sorted by the ``cycle`` timeline.
    """
    ent = entity if entity.startswith("/") else "/" + entity
    rows = []
    for ch in _chunks(path, content=ent, is_static=False):
        if ch.entity_path != ent:
            continue
        d = ch.to_record_batch().to_pydict()
        d.pop("rerun.controls.RowId", None)
        keys = list(d)
        for j in range(ch.num_rows):
            rows.append({k: d[k][j] for k in keys})
    rows.sort(key=lambda r: r.get(TIMELINE, 0))
    return rows


def read_entities(path) -> dict[str, int]:
    """Entity path -> number of temporal rows (static-only entities map to 0)."""
    out: dict[str, int] = {}
    for ch in _chunks(path):
        out.setdefault(ch.entity_path, 0)
        if not ch.is_static:
            out[ch.entity_path] += ch.num_rows
    return out


def read_episodes(path) -> list[dict]:
    """The recorded episodes (the ``/episodes`` rows), sorted by index: labels, outcome, start, end, cycles."""
    eps = [{k: _unwrap(v) for k, v in r.items() if k != TIMELINE} for r in read_rows(path, "/episodes")]
    eps.sort(key=lambda e: e.get("index", 0))
    return eps


def read_meta(path) -> dict:
    """The file's static ``/meta`` values: domain ("hfo", "predator-prey", "spread"), n_agents, size,
    success (the status of a successful episode; absent in files written before it was kept)."""
    for ch in _chunks(path, content="/meta", is_static=True):
        if ch.entity_path == "/meta":
            d = ch.to_record_batch().to_pydict()
            return {k: _unwrap(v[0]) for k, v in d.items() if k != "rerun.controls.RowId"}
    raise RecordingError(f"{path} is not an hfo_sim recording (no /meta entity)")


def success_episodes(path, eps: list[dict]) -> list[dict]:
    """The episodes of ``eps`` (read from ``path``) that ended in the file's success status."""
    try:
        success = read_meta(path).get("success")
    except RecordingError:
        success = None
    wanted = SUCCESS_STATUSES if success is None else {success}
    return [e for e in eps if e.get("outcome") in wanted]


def goal_blueprint(meta: dict, start: int, end: int):
    """The default layout of the file's domain with the time panel selecting (and looping over) [start, end]."""
    from hfo_sim.recording import grid_blueprint, hfo_blueprint

    if meta.get("domain") == "hfo":
        return hfo_blueprint(int(meta.get("n_agents", 3)), selection=(start, end))
    return grid_blueprint(int(meta.get("size", 10)), selection=(start, end))


def _format(e: dict) -> str:
    skip = ("index", "outcome", "start", "end", "cycles")
    labels = " ".join(f"{k}={v}" for k, v in e.items() if k not in skip)
    return (f"{e.get('index', '?'):>5}  {e.get('outcome', '?'):<20} {e.get('cycles', '?'):>6}  "
            f"cycle {e.get('start', '?')}..{e.get('end', '?')}  {labels}")


def _print_list(path, eps: list[dict]) -> None:
    print(f"{path}: {len(eps)} recorded episode(s)")
    if eps:
        print(f"{'index':>5}  {'outcome':<20} {'cycles':>6}  range on the 'cycle' timeline, labels")
    for e in eps:
        print(_format(e))


def _viewer_cmd(path, extra: list[str], web: bool) -> list[str]:
    cmd = [sys.executable, "-m", "rerun", str(path), *extra]
    if web:
        cmd.append("--web-viewer")
    return cmd


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def spawn_viewer(headless: bool = False):
    """A rerun viewer process driven through ``rerun.experimental.ViewerClient`` (on a free port)."""
    import shutil

    from rerun.experimental import ViewerClient

    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    return ViewerClient.spawn(headless=headless, port=_free_port(), hide_welcome_screen=True, executable_path=exe)


def show(client, path, timeout: float = 10.0):
    """Open the recording in the viewer and make it the shown one; returns its store id."""
    import time

    client.open([str(Path(path).resolve())])
    deadline = time.monotonic() + timeout
    while True:
        state = client.get_state()
        if state.active_recording is not None and not state.loading:
            break
        if time.monotonic() > deadline:
            raise RecordingError(f"the viewer did not load {path} within {timeout:.0f} s")
        time.sleep(0.1)
    rec = next(r for r in state.recordings if r.store_id == state.active_recording)
    client.set_location(rec.location)
    return rec.store_id


def select(client, store, start: int, end: int, cycle: int | None = None, play_state: str = "playing") -> None:
    """Select (and loop over) cycles [start, end] in the viewer's time panel and put the cursor at ``cycle``."""
    bp = client.get_blueprint(store_id=store).blueprint
    panel = bp.setdefault("/time_panel", {}).setdefault("TimePanelBlueprint", {})
    panel.update({"timeline": TIMELINE, "time_selection": {"min": int(start), "max": int(end)},
                  "loop_mode": "Selection"})
    client.set_blueprint(bp, store_id=store)
    client.set_time(TIMELINE, sequence=int(start if cycle is None else cycle), play_state=play_state,
                    recording=store)


def _jump_through_goals(client, store, goals: list[dict], interactive: bool) -> None:
    print(f"viewer: {getattr(client, 'url', '?')}")
    for k, g in enumerate(goals):
        select(client, store, g["start"], g["end"])
        print(f"goal {k + 1}/{len(goals)}: episode index {g.get('index')}, cycle {g['start']}..{g['end']}")
        if not interactive or k == len(goals) - 1:
            return
        try:
            answer = input("Enter: next goal, q: stop > ")
        except (EOFError, KeyboardInterrupt):
            print()
            return
        if answer.strip().lower().startswith("q"):
            return


#: What a headless viewer prints when it finds no usable graphics adapter (wgpu / egui panics).
NO_ADAPTER_SIGNS = ("No graphics adapter", "render context", "adapter", "wgpu", "Vulkan", "vulkan")
#: What to install when there is none.
VULKAN_HINT = ("--screenshot needs a Vulkan adapter: a GPU with its driver, or Mesa's lavapipe software "
               "renderer (apt-get install mesa-vulkan-drivers)")


class ScreenshotError(RuntimeError):
    """The headless viewer could not render (no graphics adapter) or did not answer."""


@contextlib.contextmanager
def _child_stderr_to(path):
    """Processes started inside this block write their stderr to ``path`` (fd 2 is swapped meanwhile),
    so a viewer's Rust panic is kept out of the terminal and can be read back."""
    sys.stderr.flush()
    saved = os.dup(2)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        os.dup2(fd, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(fd)


def viewer_failure(log: str, exc: BaseException) -> str:
    """One line saying why a headless viewer failed, from its stderr ``log`` and the client's error."""
    panic = next((ln.strip() for ln in log.splitlines() if "panicked" in ln), "")
    detail = panic or next((ln.strip() for ln in log.splitlines() if "ERROR" in ln), "") or _first_line(exc)
    detail = " ".join(detail.split())
    said = f"{log}\n{exc}"
    if any(sign in said for sign in NO_ADAPTER_SIGNS) and (panic or "adapter" in said):
        return f"the headless viewer found no usable graphics adapter ({detail}); {VULKAN_HINT}"
    return f"the headless viewer failed ({detail}); {VULKAN_HINT} and a working rerun installation"


def screenshot_target(eps: list[dict], goals: list[dict], cycle: int | None) -> dict | None:
    """The episode a screenshot shows: the one whose cycles hold ``cycle``, else (no cycle, or one between
    episodes) the first goal, else the first episode; None when nothing is recorded."""
    if cycle is not None:
        for e in eps:
            if int(e["start"]) <= cycle <= int(e["end"]):
                return e
    return goals[0] if goals else (eps[0] if eps else None)


def screenshot(path, out, cycle: int | None = None, width: int = 1920, height: int = 1080) -> int:
    """Render the recording at ``cycle`` (default: 3 cycles before the first goal's end), its episode
    selected in the time panel (:func:`screenshot_target`), in a headless
    viewer and save a PNG to ``out``; returns the cycle shown. Needs a Vulkan adapter (a GPU or
    Mesa's lavapipe software rasterizer); without one ScreenshotError says so in one line (the
    viewer's own output, a Rust panic, is not shown)."""
    import time

    eps = read_episodes(path)
    target = screenshot_target(eps, success_episodes(path, eps), cycle)
    if target is None:
        raise RecordingError(f"{path} holds no recorded episode")
    if cycle is None:
        cycle = max(int(target["start"]), int(target["end"]) - 3)
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "viewer.log"
        client = None
        try:
            with _child_stderr_to(log):
                client = spawn_viewer(headless=True)
            store = show(client, path)
            select(client, store, target["start"], target["end"], cycle, play_state="paused")
            time.sleep(1.0)                     # let the viewer settle on the new time before painting
            client.save_screenshot(str(Path(out).resolve()))
        except Exception as exc:
            raise ScreenshotError(viewer_failure(log.read_text(errors="replace") if log.exists() else "",
                                                 exc)) from None
        finally:
            if client is not None:
                try:
                    client.quit()
                except Exception:             # the viewer is already gone
                    pass
    return int(cycle)


def _check_at(at: int | None, screenshot_path, eps: list[dict]) -> None:
    """``--at`` needs ``--screenshot`` and a cycle within the recording's ``cycle`` timeline."""
    if at is None:
        return
    if not screenshot_path:
        raise UsageError("--at CYCLE sets the cycle of --screenshot; give --screenshot PNG too")
    last = max((int(e.get("end", 0)) for e in eps), default=0)
    if at > last:
        raise UsageError(f"--at {at} is past the recording's end: the 'cycle' timeline runs 0..{last}")


def build_parser():
    p = Parser(prog="python -m hfo_sim.replay",
               description="Replay recorded episodes in the rerun viewer, or list them.")
    p.add_argument("file", help="a .rrd recording written by hfo_sim.recording")
    p.add_argument("--list", action="store_true", help="print the recorded episodes and exit (no viewer)")
    p.add_argument("--goals", action="store_true",
                   help="print the goal episodes' ranges; open the viewer on the first and step through them")
    p.add_argument("--web", action="store_true", help="serve the web viewer instead of the native one")
    p.add_argument("--screenshot", metavar="PNG", default=None,
                   help="render the first goal in a headless viewer and save it as PNG (needs Vulkan, e.g. lavapipe)")
    p.add_argument("--at", type=int_in_range("--at", 0), default=None, metavar="CYCLE",
                   help="with --screenshot: the cycle to show, 0 to the recording's last (on the 'cycle' "
                        "timeline; --list prints each episode's range), its episode selected; default: 3 "
                        "before the first goal's end")
    return p


def main(argv=None) -> int:
    """The CLI; returns the exit code (see the module docstring)."""
    return run_main("hfo_sim.replay", _main, argv)


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    try:
        eps = read_episodes(args.file)
        meta = read_meta(args.file)
    except RecordingError as e:
        raise UsageError(str(e)) from None
    _check_at(args.at, args.screenshot, eps)
    if args.list:
        _print_list(args.file, eps)
        return 0
    if args.screenshot:
        try:
            at = screenshot(args.file, args.screenshot, args.at)
        except ScreenshotError as e:
            print(f"hfo_sim.replay: error: screenshot failed: {e}", file=sys.stderr)
            return EXIT_FAILED
        print(f"{args.screenshot}: cycle {at} of {args.file}")
        return 0
    goals = success_episodes(args.file, eps)
    if args.goals:
        print(f"{args.file}: {len(goals)} goal episode(s) of {len(eps)}")
        for e in goals:
            print(_format(e))
    headless = not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if headless and not args.web:
        if not args.goals:
            _print_list(args.file, eps)
        print(f"no display (DISPLAY / WAYLAND_DISPLAY unset): view the file with\n"
              f"  rerun {args.file} --web-viewer\n"
              f"(or `python -m hfo_sim.replay {args.file} --web`), or copy it to a machine with a display")
        return 0
    if not (args.goals and goals):
        return subprocess.call(_viewer_cmd(args.file, [], args.web))
    g = goals[0]
    with tempfile.TemporaryDirectory() as tmp:
        rbl = str(Path(tmp) / "goals.rbl")
        goal_blueprint(meta, int(g["start"]), int(g["end"])).save(APPLICATION_ID, rbl)
        if not args.web:
            client = None
            try:
                client = spawn_viewer()
                store = show(client, args.file)
            except Exception as e:           # the experimental viewer API failed: plain viewer + blueprint
                print(f"(viewer control unavailable: {type(e).__name__}; opening the first goal's selection)")
                if client is not None:
                    try:
                        client.quit()
                    except Exception:
                        pass
            else:
                _jump_through_goals(client, store, goals, sys.stdin.isatty())
                return 0
        return subprocess.call(_viewer_cmd(args.file, [rbl], args.web))


if __name__ == "__main__":
    try:
        exit_process(main())
    except BrokenPipeError:           # e.g. `--list | head`: the reader left, nothing is wrong
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
