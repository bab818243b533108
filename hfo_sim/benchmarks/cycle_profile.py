"""Where one HFO cycle's time goes (``python -m hfo_sim.bench --only profile``).

:func:`bench_profile` plays the ``sim`` workload (3 attackers with the uniformly random ball
policy v the agent2d goalie, noise on) through :func:`_timed_cycle`, the steps of
:func:`hfo_sim.engine.play.play_cycle` in the same order with the CPU's cycle counter
(``llvm.readcyclecounter``) read between them, and reports each part's share of the
counted time and its µs per cycle and per call; within MOVE and the goalie, the time of
their intercept tables (librcsc InterceptTable, computed on the behaviour's first query)
is shown apart. The counter's rate is taken from the wall
clock of the same run. As a guard against the copy drifting from ``play_cycle``, the same
trials are played by :class:`hfo_sim.game.HFOGame` with the same seeds, and every trial
must end with the same status after the same number of cycles.
"""

from __future__ import annotations

import time

import numpy as np

from hfo_sim.checks import check_int

__all__ = ["bench_profile", "PARTS"]

#: the parts of a cycle, in play_cycle's order (the attackers' actions by the action played): key, what
#: (this module imports numba only when it measures, so the bench's table can read this)
PARTS = (("wm_offense", "the attackers' world models (see messages, lines, last kicker)"),
         ("wm_defense", "the mirrored field and the goalie's world model"),
         ("shoot", "attackers playing SHOOT"), ("pass_near", "attackers playing PASS_NEAR"),
         ("pass_far", "attackers playing PASS_FAR"), ("dribble", "attackers playing DRIBBLE"),
         ("move", "attackers playing MOVE"), ("noop", "attackers playing NOOP"),
         ("goalie", "the goalie (RoleGoalie)"), ("server", "the server (physics, referee)"),
         ("move_intercept", "of MOVE: the movers' intercept tables"),
         ("goalie_intercept", "of the goalie: its intercept table"))


def _kernels():
    """The timed copy of play_cycle, its run-to-decision loop and the counter (compiled on first use, not cached)."""
    from llvmlite import ir
    from numba import njit, types
    from numba.core import cgutils
    from numba.extending import intrinsic

    from hfo_sim.engine import play as P
    from hfo_sim.engine.frame import mirror_into
    from hfo_sim.engine.intercept import freeze_tables, thaw_tables, update_intercept, update_last_kicker
    from hfo_sim.engine.server import server_cycle
    from hfo_sim.engine.state import SIDE_OFFENSE, Field
    from hfo_sim.engine.strategy import update_lines
    from hfo_sim.engine.vision import vision_sense

    @intrinsic
    def _counter(typingctx):
        def codegen(context, builder, signature, args):
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(64), []),
                                                "llvm.readcyclecounter")
            return builder.call(fn, [])
        return types.uint64(), codegen

    @njit
    def timed_cycle(f, m, requested, ticks, calls):
        t0 = _counter()
        n = f.pl.shape[0]
        vision_sense(f)
        for k in range(n):                        # play.update_world_models, in two timed halves
            if f.pl[k].enabled and f.pl[k].side == SIDE_OFFENSE:
                update_lines(f, k)
                update_last_kicker(f, k)
        freeze_tables(f)                          # (commutes with the mirrored half below)
        t1 = _counter()
        mirror_into(f, m)
        for k in range(n):
            if m.pl[k].enabled and m.pl[k].side != SIDE_OFFENSE:
                update_lines(m, k)
                update_last_kicker(m, k)
        t2 = _counter()
        ticks[0] += t1 - t0
        ticks[1] += t2 - t1
        for k in range(f.game.n_off):
            a = P.attacker_action(f, k, requested[k])
            ta = _counter()
            if a == P.MOVE:                       # MOVE's first query computes the table: time it apart
                update_intercept(f, k)
                ticks[10] += _counter() - ta
            P.attacker_act(f, k, a)
            ticks[2 + a] += _counter() - ta
            calls[2 + a] += 1
        t3 = _counter()
        thaw_tables(f)
        freeze_tables(m)
        for k in range(n):
            if m.pl[k].enabled and m.pl[k].goalie:
                update_intercept(m, k)            # RoleGoalie's first query computes it
        ticks[11] += _counter() - t3
        P.defense_act(f, m)
        thaw_tables(m)
        t4 = _counter()
        server_cycle(f)
        t5 = _counter()
        ticks[8] += t4 - t3
        ticks[9] += t5 - t4
        calls[0] += 1

    @njit
    def timed_to_decision(fields, mirrors, requested, ticks, calls):
        f = Field(fields[0][0], fields[1][0], fields[2][0], fields[3][0], fields[4][0], fields[5][0])
        m = Field(mirrors[0][0], mirrors[1][0], mirrors[2][0], mirrors[3][0], mirrors[4][0], mirrors[5][0])
        out = np.empty(f.game.n_off, np.int64)
        moves = np.full(f.game.n_off, P.MOVE, np.int64)
        timed_cycle(f, m, requested, ticks, calls)
        while f.game.status == 0 and P.deciders(f, out) == 0:
            timed_cycle(f, m, moves, ticks, calls)

    return timed_to_decision, njit(lambda: _counter())


def _play(trials, seed, timed=None, ticks=None, calls=None):
    """(status, cycles) of each trial of the sim workload; through ``timed`` when given."""
    from hfo_sim.game import HFOGame

    g = HFOGame(offense=3, seed=seed)
    rng = np.random.default_rng(seed + 1)
    ends = []
    for _ in range(trials):
        g.reset()
        while not g.done:
            actions = [int(a) for a in rng.integers(0, 4, size=len(g.deciders()))]
            if timed is None:
                g.step(actions)
                continue
            req = g._requested_for(dict(zip(g.deciders(), actions)))
            timed(g._fields, g._mirrors, req, ticks, calls)
            g._after_cycle()
        ends.append((g.status.name, g.episode_cycles))
    return ends


def bench_profile(trials: int = 600, seed: int = 0) -> dict:
    """Each part's share of a cycle and its µs per cycle / per call over ``trials`` trials."""
    check_int("trials", trials, 1, type_error=ValueError)
    timed, now = _kernels()
    c0, t0 = now(), time.perf_counter()
    time.sleep(0.2)
    rate = (now() - c0) / (time.perf_counter() - t0)  # counter ticks per second
    ticks = np.zeros(len(PARTS), np.uint64)
    calls = np.zeros(len(PARTS), np.int64)
    _play(2, seed, timed, ticks, calls)               # compiles
    ticks[:] = 0
    calls[:] = 0
    t0 = time.perf_counter()
    ends = _play(trials, seed, timed, ticks, calls)
    wall = time.perf_counter() - t0
    if ends != _play(trials, seed):
        raise RuntimeError("the timed cycle no longer plays as play.play_cycle: update hfo_sim/benchmarks/cycle_profile.py")
    total = float(ticks[:10].sum())                 # parts 10, 11 lie within MOVE and the goalie
    cycles = int(calls[0])
    out = {"profile_cycles": cycles, "profile_trials": trials}
    calls[10] = calls[6]
    for i, (key, _) in enumerate(PARTS):
        n_calls = int(calls[i]) if 2 <= i <= 7 or i == 10 else cycles
        out[f"share_{key}"] = float(ticks[i]) / total
        out[f"us_per_cycle_{key}"] = float(ticks[i]) / rate / cycles * 1e6
        out[f"us_per_call_{key}"] = float(ticks[i]) / rate / max(n_calls, 1) * 1e6
        out[f"calls_{key}"] = n_calls
    out["us_per_cycle_counted"] = total / rate / cycles * 1e6
    out["us_per_cycle_wall"] = wall / cycles * 1e6
    return out
