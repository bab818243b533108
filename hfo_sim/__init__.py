"""hfo_sim: a fast 2D simulator of RoboCup Half Field Offense and a MARL knowledge-sharing toolkit."""
