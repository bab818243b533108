"""Benchmark functions, one module per subsystem; `python -m hfo_sim.bench` runs them all."""
