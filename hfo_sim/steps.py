"""Generators of core steps, and the two ways to run them: one at a time or many together.

A *steps generator* plays an episode (or part of one) on a domain core without stepping it
itself: it yields the actions of each ``core.step`` it needs, is sent that step's result
``(reward, done, cycles)``, and returns its own result at the end. :func:`drive` runs one
with ``core.step``; :func:`drive_together` runs many, one core each, giving every round of
their steps to a batched stepper such as :func:`hfo_sim.game.step_games` (one engine call
for all of them). A generator cannot tell which of the two ran it, so both give the same
results.
"""

from __future__ import annotations

__all__ = ["drive", "drive_together"]


def drive(steps, step):
    """Run a steps generator to its end with ``step(actions)``; its return value."""
    try:
        actions = next(steps)
        while True:
            actions = steps.send(step(actions))
    except StopIteration as end:
        return end.value


def drive_together(steps: dict, cores: dict, step_many) -> dict:
    """Run every steps generator of ``steps`` (key -> generator) to its end; key -> its return value.

    ``cores[key]`` is the core that generator plays; each round, the pending steps of all of
    them go to ``step_many(cores, actions)`` in one call.
    """
    ends = {}
    pending = {}
    for key, gen in steps.items():
        try:
            pending[key] = next(gen)
        except StopIteration as end:
            ends[key] = end.value
    while pending:
        keys = list(pending)
        results = step_many([cores[k] for k in keys], [pending[k] for k in keys])
        pending = {}
        for key, result in zip(keys, results):
            try:
                pending[key] = steps[key].send(result)
            except StopIteration as end:
                ends[key] = end.value
    return ends
