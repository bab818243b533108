"""``python -m hfo_sim.report``: see :mod:`hfo_sim.report.cli`."""

from hfo_sim.cli import exit_process
from hfo_sim.report.cli import main

exit_process(main())
