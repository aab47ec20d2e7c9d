"""One episode on one body: build it, tick it, and write what a run leaves behind.

- :mod:`~embodied_pet.runner.episode`: :class:`Episode`, :func:`build`, :func:`step`,
  :func:`simulate` (in memory), the episode row and ``config.json``'s content.
- :mod:`~embodied_pet.runner.runs`: :func:`run` (an episode into its run folder) and the
  recorders a configuration asks for.
- :mod:`~embodied_pet.runner.folder` (the run folder), :mod:`~embodied_pet.runner.table`
  (``episode.csv``), :mod:`~embodied_pet.runner.figures` (Fig. 4 and Fig. 5),
  :mod:`~embodied_pet.runner.pair` (two bodies side by side, ``compare``).
"""

from embodied_pet.record.watch import Recorder
from embodied_pet.runner.episode import (
    Episode,
    build,
    episode_row,
    failure,
    make_agent,
    make_trace,
    resolved_config,
    simulate,
    step,
)
from embodied_pet.runner.runs import recorders_for, run, write_artifacts

__all__ = ["Episode", "Recorder", "build", "episode_row", "failure", "make_agent", "make_trace",
           "recorders_for", "resolved_config", "run", "simulate", "step", "write_artifacts"]
