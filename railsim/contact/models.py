"""Contact model families as Python classes, and the chain that picks them by name.

This is the second, independent path to the point models (Hertz, Hunt-Crossley,
Kalker linear, FASTSIM, Polach) that the tests compare the compiled engine
with; the scenarios, ``railsim contact solve`` and the dynamics use the model
registry (:mod:`railsim.contact.registry`) and the engine kernels.

Normal models (:class:`NormalModel`) turn the contact geometry into a
normal force and a patch; tangential models (:class:`TangentialModel`) turn
the patch and the creepages into creep forces. Each member wraps a plain
numba kernel of its own module (:mod:`~railsim.contact.hertz`,
:mod:`~railsim.contact.kalker`, :mod:`~railsim.contact.fastsim`,
:mod:`~railsim.contact.polach`); :class:`ContactChain` picks one of each by
the names used in scenario and case files, like pvlib's ``ModelChain``.

The patch is handed over as a :class:`Patch` (semi-axes today; room for the
strip description of non-elliptic patches the roadmap's curved-patch and
table models need).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field


from railsim.contact import fastsim as _fastsim
from railsim.contact import hertz as _hertz
from railsim.contact import kalker as _kalker
from railsim.contact import polach as _polach


@dataclass
class Material:
    """Elastic constants shared by wheel and rail (identical steels)."""

    E: float = 210e9  #: Young's modulus [Pa]
    nu: float = 0.28  #: Poisson's ratio [-]

    @property
    def G(self) -> float:
        """Shear modulus [Pa]."""
        return self.E / (2.0 * (1.0 + self.nu))

    @property
    def E_star(self) -> float:
        """Contact modulus E / (2 (1 - nu^2)) [Pa]."""
        return _hertz.contact_modulus(self.E, self.nu)

    @classmethod
    def from_shear(cls, G: float, nu: float) -> "Material":
        return cls(E=_hertz.youngs_from_shear(G, nu), nu=nu)


@dataclass
class Patch:
    """Result of a normal model: the contact patch and its load.

    ``kind`` is ``"ellipse"`` for Hertz; non-elliptic models will add strip
    arrays in ``strips`` (lateral position, half-length, pressure scale).
    """

    N: float  #: normal force [N]
    a: float  #: semi-axis in the rolling direction [m]
    b: float  #: lateral semi-axis [m]
    p_max: float  #: maximum pressure [Pa]
    approach: float  #: approach (penetration) [m]
    kind: str = "ellipse"
    strips: dict = field(default_factory=dict)

    @property
    def area(self) -> float:
        """Patch area [m^2]."""
        return math.pi * self.a * self.b


class NormalModel(ABC):
    """A normal contact model: geometry -> normal force and patch."""

    name: str = ""

    @abstractmethod
    def from_force(self, A: float, B: float, material: Material, N: float) -> Patch:
        """Patch for a given normal force N [N] and curvature sums A, B [1/m]."""

    @abstractmethod
    def from_approach(self, A: float, B: float, material: Material, delta: float,
                      delta_dot: float = 0.0) -> Patch:
        """Patch and force for a given approach delta [m] (penalty contact)."""


class Hertz(NormalModel):
    """Hertz's elliptic contact (:func:`railsim.contact.hertz.hertz`)."""

    name = "hertz"

    def from_force(self, A, B, material, N):
        a, b, p0, d = _hertz.hertz(A, B, material.E_star, N)
        return Patch(N=N, a=a, b=b, p_max=p0, approach=d)

    def from_approach(self, A, B, material, delta, delta_dot=0.0):
        N, a, b, p0 = _hertz.hertz_from_approach(A, B, material.E_star, delta)
        return Patch(N=N, a=a, b=b, p_max=p0, approach=max(delta, 0.0))


class HuntCrossley(Hertz):
    """Hertz stiffness with Hunt-Crossley damping (:func:`railsim.contact.hertz.hunt_crossley`).

    The patch follows the elastic (Hertz) part of the force; the damping adds
    to the normal force only.
    """

    name = "hunt_crossley"

    def __init__(self, restitution: float = 0.9, v_ref: float = 0.1):
        self.restitution = restitution
        self.v_ref = v_ref

    def from_approach(self, A, B, material, delta, delta_dot=0.0):
        p = super().from_approach(A, B, material, delta)
        K = _hertz.hertz_stiffness(A, B, material.E_star)
        p.N = _hertz.hunt_crossley(delta, delta_dot, K, self.restitution, self.v_ref)
        return p


class TangentialModel(ABC):
    """A tangential (creep) model: patch + creepages -> creep forces on the wheel."""

    name: str = ""

    @abstractmethod
    def forces(self, patch: Patch, material: Material, mu: float, xi: float, eta: float,
               phi: float, V: float = 10.0) -> tuple[float, float, float]:
        """Creep forces Fx, Fy [N] and spin moment Mz [N m] in the contact frame."""

    @staticmethod
    def coefficients(patch: Patch, material: Material):
        tab = _kalker.load_kalker_table(require_c33=True).coef
        return _kalker.kalker_coeffs(patch.a, patch.b, material.nu, tab)


class KalkerLinear(TangentialModel):
    """Kalker's linear theory (unbounded by friction)."""

    name = "kalker_linear"

    def forces(self, patch, material, mu, xi, eta, phi, V=10.0):
        c11, c22, c23, c33 = self.coefficients(patch, material)
        return _kalker.kalker_linear(patch.a, patch.b, material.G, c11, c22, c23, c33, xi, eta, phi)


class Fastsim(TangentialModel):
    """Kalker's FASTSIM on an ``nx`` x ``ny`` grid, parabolic or elliptic traction bound."""

    name = "fastsim"

    def __init__(self, nx: int = 20, ny: int = 20, elliptic_bound: bool = False):
        self.nx, self.ny, self.elliptic_bound = int(nx), int(ny), bool(elliptic_bound)

    def forces(self, patch, material, mu, xi, eta, phi, V=10.0):
        c11, c22, c23, _ = self.coefficients(patch, material)
        return _fastsim.fastsim(patch.a, patch.b, material.G, c11, c22, c23, mu, patch.N, xi, eta,
                                phi, self.nx, self.ny, self.elliptic_bound)


class Polach(TangentialModel):
    """Polach's method with friction falling with slip velocity (Polach 1999, 2005)."""

    name = "polach"

    def __init__(self, kA: float = 1.0, kS: float = 1.0, A: float = 1.0, B: float = 0.0):
        self.kA, self.kS, self.A, self.B = kA, kS, A, B

    def forces(self, patch, material, mu, xi, eta, phi, V=10.0):
        c11, c22, c23, c33 = self.coefficients(patch, material)
        return _polach.polach(patch.a, patch.b, material.G, c11, c22, c23, mu, patch.N, xi, eta,
                              phi, V, self.kA, self.kS, self.A, self.B, c33)


NORMAL_MODELS: dict[str, type[NormalModel]] = {m.name: m for m in (Hertz, HuntCrossley)}
TANGENTIAL_MODELS: dict[str, type[TangentialModel]] = {m.name: m for m in (KalkerLinear, Fastsim, Polach)}


class ContactChain:
    """One normal and one tangential model, picked by name.

    Parameters
    ----------
    normal : str
        ``"hertz"`` or ``"hunt_crossley"``.
    tangential : str
        ``"kalker_linear"``, ``"fastsim"`` or ``"polach"``.
    normal_options, tangential_options : dict
        Keyword arguments of the model classes (e.g. ``nx``, ``ny`` for FASTSIM).
    """

    def __init__(self, normal: str = "hertz", tangential: str = "fastsim",
                 normal_options: dict | None = None, tangential_options: dict | None = None):
        if normal not in NORMAL_MODELS:
            raise KeyError(f"unknown normal model '{normal}' (known: {', '.join(NORMAL_MODELS)})")
        if tangential not in TANGENTIAL_MODELS:
            raise KeyError(f"unknown tangential model '{tangential}' "
                           f"(known: {', '.join(TANGENTIAL_MODELS)})")
        self.normal = NORMAL_MODELS[normal](**(normal_options or {}))
        self.tangential = TANGENTIAL_MODELS[tangential](**(tangential_options or {}))

    def solve(self, A: float, B: float, material: Material, *, N: float | None = None,
              delta: float | None = None, delta_dot: float = 0.0, xi: float = 0.0,
              eta: float = 0.0, phi: float = 0.0, mu: float = 0.3, V: float = 10.0) -> dict:
        """Solve one contact: the normal problem from N or delta, then the tangential one.

        Returns a flat dict in SI units (``a, b, p_max, approach, area, N, Fx, Fy,
        Mz, normal_model, tangential_model``).
        """
        if (N is None) == (delta is None):
            raise ValueError("give exactly one of the normal force N and the approach delta")
        if N is not None:
            patch = self.normal.from_force(A, B, material, N)
        else:
            patch = self.normal.from_approach(A, B, material, delta, delta_dot)
        fx, fy, mz = self.tangential.forces(patch, material, mu, xi, eta, phi, V)
        return {"a": patch.a, "b": patch.b, "p_max": patch.p_max, "approach": patch.approach,
                "area": patch.area, "N": patch.N, "Fx": fx, "Fy": fy, "Mz": mz,
                "normal_model": self.normal.name, "tangential_model": self.tangential.name,
                "A": A, "B": B, "xi": xi, "eta": eta, "phi": phi, "mu": mu}


def curvatures_from_semi_axes(a: float, b: float, material: Material, N: float) -> tuple[float, float]:
    """Curvature sums A, B [1/m] of the Hertz problem whose ellipse has semi-axes a, b at force N.

    Inverts Johnson's relations (:mod:`railsim.contact.hertz`): with
    ``k = minor/major`` and ``m = 1 - k^2`` the curvature along the major axis
    is ``A_major = 3 N (K - E) / (2 pi m major^3 E*)`` and the ratio follows
    from the shape relation.
    """
    major, minor = (a, b) if a >= b else (b, a)
    k = minor / major
    m = 1.0 - k * k
    ratio = _hertz._ratio(k)
    a_major = 3.0 * N * _hertz._k_minus_e_over_m(m) / (2.0 * math.pi * major**3 * material.E_star)
    a_minor = ratio * a_major
    return (a_major, a_minor) if a >= b else (a_minor, a_major)
