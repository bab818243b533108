"""The field engine: the soccer server, the referee and the agents' behaviours as numba kernels over batches of fields.

Layers, each importing only those above it:

- :mod:`~hfo_sim.engine.jit` (how a kernel is compiled: with or without numba's reference
  counting), :mod:`~hfo_sim.engine.params` (the server's parameters), :mod:`~hfo_sim.engine.state`
  (the record arrays of a batch of fields), :mod:`~hfo_sim.engine.rng` (each field's
  random stream), :mod:`~hfo_sim.engine.geom` (angles, geometric series),
  :mod:`~hfo_sim.engine.stdsort` (libstdc++'s ``std::sort``), :mod:`~hfo_sim.engine.features`
  (HFO's six high-level features);
- the server: :mod:`~hfo_sim.engine.server` (commands, motion, collisions, stamina),
  :mod:`~hfo_sim.engine.referee` (HFO's end checks), :mod:`~hfo_sim.engine.trial`
  (HFO's trial reset);
- what agents know and command: :mod:`~hfo_sim.engine.player_type`,
  :mod:`~hfo_sim.engine.world`;
- the behaviours of librcsc and agent2d built on them.
"""
