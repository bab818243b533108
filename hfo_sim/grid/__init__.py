"""hfo_sim/grid."""
