"""The wheel-rail contact engine.

Kernels (pure numba functions, SI units, no file/YAML/Exudyn imports):
:mod:`~railsim.contact.search` (online contact search and interpenetration regions),
:mod:`~railsim.contact.hertz` (Hertz, Hunt-Crossley),
:mod:`~railsim.contact.kik_piotrowski` (Kik-Piotrowski, KPEC),
:mod:`~railsim.contact.curved_patch` (seed 000's curved patch),
:mod:`~railsim.contact.strip_integrals` (Sun et al. / KP influence integrals),
:mod:`~railsim.contact.kalker` (Kalker's linear theory and coefficients),
:mod:`~railsim.contact.fastsim`, :mod:`~railsim.contact.polach`,
:mod:`~railsim.contact.creepage`, and :mod:`~railsim.contact.engine`
(search + normal + tangential for one wheelset per call). Field layouts and
model codes: :mod:`~railsim.contact.layout` (plain constants).

Set-up and objects: :mod:`~railsim.contact.registry` (the model registry),
:mod:`~railsim.contact.geometry` (profiles placed on a wheelset and track,
static geometry, equivalent conicity) and :mod:`~railsim.contact.models`
(model classes and :class:`ContactChain`).

Importing this package does no work: the names below are loaded on first use,
so ``from railsim.contact import layout`` stays cheap.
"""

_LAZY = {
    "WheelsetGeometry": "railsim.contact.geometry",
    "equivalent_conicity": "railsim.contact.geometry",
    "equivalent_conicity_harmonic": "railsim.contact.geometry",
    "ContactChain": "railsim.contact.models",
    "Material": "railsim.contact.models",
}

__all__ = list(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'railsim.contact' has no attribute {name!r}")
