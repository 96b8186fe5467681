"""railsim: railway vehicle dynamics with an in-package wheel-rail contact engine.

Layers (nothing flows back up):

* ``railsim.contact``, ``railsim.track`` kernels: numba functions on floats and
  arrays in SI units, no file/YAML/Exudyn imports.
* ``railsim.profiles``, ``railsim.track.alignment``: set-up code that reads
  profiles and alignments and builds the sampled tables the kernels use.
* ``railsim.config``: pydantic models of the YAML files.
* ``railsim.cli``: the ``railsim`` command, wiring commands to functions.

Frames and sign conventions are fixed once in :mod:`railsim.frames`.
"""

__version__ = "0.1.0"

from railsim._cache import ensure_fresh as _ensure_fresh

_ensure_fresh()  # numba caches follow the sources (railsim/_cache.py)
