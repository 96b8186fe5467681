"""Former home of the replay (split by job into the modules of :mod:`railsim.replay`).

Kept only for ``railsim.plots``, which imports :func:`read_for_replay` from here; import it from
:mod:`railsim.replay` instead. To be removed once nothing imports this module.
"""

from railsim.replay.decoder import read_for_replay  # noqa: F401

__all__ = ["read_for_replay"]
