"""``railsim replay``: a Rerun recording of a results file (rerun is imported lazily).

Modules, one job each:

* :mod:`railsim.replay.decoder`: the fast MCAP decoder (field numbers from the schema) and
  :func:`read_for_replay`;
* :mod:`railsim.replay.scene`: what is drawn, from the run's vehicle and track descriptions;
* :mod:`railsim.replay.geometry`: track frames, rail and wheel meshes, strip-patch surfaces;
* :mod:`railsim.replay.contact_view`: the 2D contact views of the leading wheelset;
* :mod:`railsim.replay.style`: colours and scales;
* :mod:`railsim.replay.blueprint`: the layout of the viewer;
* :mod:`railsim.replay.recording`: :func:`replay`, the logging.
"""

from __future__ import annotations

from railsim.replay.decoder import read_for_replay
from railsim.replay.recording import ReplayReport, replay

__all__ = ["ReplayReport", "read_for_replay", "replay"]
