"""The one registry of contact models: name, kernel code, options, kernel.

Every normal and tangential model is declared here once. The scenario and
contact-case schemas (:mod:`railsim.config`) take the model names and their
option blocks from it, :func:`model_params` packs the chosen models into the
kernels' parameter vector, and ``railsim contact solve`` and the per-RHS
engine (:mod:`railsim.contact.engine`) run the same kernels with it.

Adding a model: its module with the kernel, a code in
:mod:`railsim.contact.layout`, an entry here (options model and the order in
which its options go into the kernel's parameter block), and the call in the
engine's dispatch on that code (numba dispatches on integer codes).

This module imports no kernel (the kernels are named by dotted path and
imported on demand), so configuration and schema export stay light.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from railsim.config.base import StrictModel
from railsim.contact import layout as L


# --- option models (one per model; field names are the YAML keys) ---------------------------
class NoOptions(StrictModel):
    """The model has no options."""


class HuntCrossleyOptions(StrictModel):
    restitution: float = Field(0.5, gt=0.0, le=1.0, description="coefficient of restitution e at the reference impact velocity")
    v_ref: float = Field(0.1, gt=0.0, le=10.0, description="reference impact velocity [m/s] at which e holds")


class KikPiotrowskiOptions(StrictModel):
    epsilon: float = Field(0.55, gt=0.2, lt=1.0, description="virtual penetration factor (Piotrowski & Kik 2008: 0.55)")
    strips: int = Field(20, ge=4, le=L.MAXSTRIP, description="strips across the patch")
    region_samples: int = Field(41, ge=9, le=L.MAXS_REGION, description="samples of the interpenetration region from the search")
    restitution: float = Field(0.5, gt=0.0, le=1.0, description="Hunt-Crossley damping: coefficient of restitution")
    v_ref: float = Field(0.1, gt=0.0, le=10.0, description="Hunt-Crossley damping: reference impact velocity [m/s]")


class KpecOptions(StrictModel):
    strips: int = Field(20, ge=4, le=L.MAXSTRIP, description="strips across the patch")
    region_samples: int = Field(41, ge=9, le=L.MAXS_REGION, description="samples of the interpenetration region from the search")
    restitution: float = Field(0.5, gt=0.0, le=1.0, description="Hunt-Crossley damping: coefficient of restitution")
    v_ref: float = Field(0.1, gt=0.0, le=10.0, description="Hunt-Crossley damping: reference impact velocity [m/s]")


class CurvedPatchOptions(StrictModel):
    epsilon: float = Field(0.55, gt=0.2, lt=1.0, description="correction factor of seed 000 eq. 6 (patch limits at (1 - eps) delta_max)")
    strips: int = Field(20, ge=4, le=L.MAXSTRIP, description="N_S: strips across the interpenetration region")
    region_samples: int = Field(41, ge=9, le=L.MAXS_REGION, description="samples of the interpenetration region from the search")
    restitution: float = Field(0.5, gt=0.0, le=1.0, description="c_e of seed 000 eq. 11 (factor of the elastic force while the penetration decreases)")
    tolerance_velocity: float = Field(0.01, gt=0.0, le=10.0, description="v0 of seed 000 eq. 11 [m/s]")


class FastsimOptions(StrictModel):
    nx: int = Field(20, ge=2, le=400, description="cells per strip")
    ny: int = Field(20, ge=2, le=400, description="strips of the ellipse (point normal models)")
    elliptic_bound: bool = Field(False, description="Hertzian (elliptic) traction bound instead of Kalker's parabolic one")


class PolachOptions(StrictModel):
    kA: float = Field(1.0, gt=0.0, le=1.0, description="reduction factor in the adhesion area")
    kS: float = Field(1.0, gt=0.0, le=1.0, description="reduction factor in the slip area")
    A: float = Field(1.0, gt=0.0, le=1.0, description="ratio of friction at infinite slip velocity to mu0")
    B: float = Field(0.0, ge=0.0, description="coefficient of exponential friction decrease [s/m]")


class TableOptions(StrictModel):
    file: str | None = Field(None, description="creep table file (.npz written by 'railsim table build'); default: the table shipped with railsim")


class ExactOptions(StrictModel):
    nx: int = Field(48, ge=8, le=400, description="elements of the potential contact area along the rolling direction")
    ny: int = Field(48, ge=8, le=400, description="elements across it")
    margin: float = Field(1.25, ge=1.0, le=4.0, description="potential contact area over the rigid overlap (or Hertz ellipse), per direction")
    tolerance: float = Field(1e-8, gt=0.0, le=1e-2, description="relative convergence tolerance of the normal and tangential solvers")
    max_iter: int = Field(2000, ge=10, le=100000, description="iteration limit of each solver")


@dataclass(frozen=True)
class ModelSpec:
    """One contact model."""

    name: str  #: the name in scenario and case files
    kind: str  #: "normal" or "tangential"
    code: int  #: the kernels' integer code (:mod:`railsim.contact.layout`)
    options: type[StrictModel]  #: its options (the YAML block named after the model)
    kernel_fields: tuple  #: options in the order of the kernel's parameter block (None: unused slot)
    kernel: str  #: dotted path of the kernel ("module:function")
    description: str
    reference: str
    region: bool = False  #: needs the interpenetration region from the search

    def load_kernel(self):
        """The kernel function (imported on demand)."""
        mod, fn = self.kernel.split(":")
        return getattr(importlib.import_module(mod), fn)

    def pack(self, options: StrictModel | dict | None) -> list[float]:
        """The kernel's parameter block (at most 8 floats) from the options."""
        opts = self.options.model_validate(options or {}) if not isinstance(options, self.options) else options
        vals = [0.0 if f is None else float(getattr(opts, f)) for f in self.kernel_fields]
        assert len(vals) <= 8
        return vals


NORMAL_MODELS: dict[str, ModelSpec] = {m.name: m for m in (
    ModelSpec("hertz", "normal", L.N_HERTZ, NoOptions, (), "railsim.contact.hertz:hertz_unit_tabulated",
              "Hertz's elliptic contact as an elastic penalty (no damping)",
              "Johnson, Contact Mechanics (1985) §4.2"),
    ModelSpec("hunt_crossley", "normal", L.N_HUNT_CROSSLEY, HuntCrossleyOptions, ("restitution", "v_ref"),
              "railsim.contact.hertz:hunt_crossley", "Hertz stiffness with Hunt-Crossley damping",
              "Hunt & Crossley, J. Appl. Mech. 42 (1975)"),
    ModelSpec("kik_piotrowski", "normal", L.N_KIK_PIOTROWSKI, KikPiotrowskiOptions,
              ("restitution", "v_ref", "epsilon", "strips"), "railsim.contact.kik_piotrowski:kik_piotrowski_wheel",
              "Kik-Piotrowski non-Hertzian contact on the real profiles (virtual penetration)",
              "Piotrowski & Kik, VSD 46 (2008) 27-48", region=True),
    ModelSpec("kpec", "normal", L.N_KPEC, KpecOptions, ("restitution", "v_ref", None, "strips"),
              "railsim.contact.kik_piotrowski:kik_piotrowski_wheel",
              "Kik-Piotrowski with the virtual penetration factor of the local equivalent Hertz ellipse",
              "Sichani, Enblom & Berg, VSD 52 (2014)", region=True),
    ModelSpec("curved_patch", "normal", L.N_CURVED_PATCH, CurvedPatchOptions,
              ("restitution", "tolerance_velocity", "epsilon", "strips"),
              "railsim.contact.curved_patch:curved_patch_wheel",
              "curved contact patch: strips along the mid-surface, Sun et al. strip forces, vector sum",
              "seed 000 (Railway dynamics with curved contact patch), eqs. 1-11", region=True),
)}

TANGENTIAL_MODELS: dict[str, ModelSpec] = {m.name: m for m in (
    ModelSpec("kalker_linear", "tangential", L.T_KALKER_LINEAR, NoOptions, (),
              "railsim.contact.kalker:kalker_linear", "Kalker's linear theory (unbounded by friction)",
              "Kalker, Three-dimensional elastic bodies in rolling contact (1990)"),
    ModelSpec("fastsim", "tangential", L.T_FASTSIM, FastsimOptions, ("nx", "ny", "elliptic_bound"),
              "railsim.contact.fastsim:fastsim",
              "Kalker's FASTSIM (on the ellipse; strip by strip on non-elliptic patches)",
              "Kalker, VSD 11 (1982) 1-13"),
    ModelSpec("polach", "tangential", L.T_POLACH, PolachOptions, ("kA", "kS", "A", "B"),
              "railsim.contact.polach:polach", "Polach's method with friction falling with slip velocity",
              "Polach, VSD 33 Suppl. (1999); Wear 258 (2005)"),
    ModelSpec("table", "tangential", L.T_TABLE, TableOptions, (), "railsim.contact.creep_table:table_creep",
              "creep table from Kalker's exact theory over a double-elliptic region (Hertz: ellipse; strip "
              "patches: their lateral extent about the contact point as the shape number)",
              "seed 000; Piotrowski, Liu & Bruni, VSD 55 (2017) 875-901 (the table idea)"),
)}

NormalName = Literal[tuple(NORMAL_MODELS)]  # type: ignore[valid-type]
TangentialName = Literal[tuple(TANGENTIAL_MODELS)]  # type: ignore[valid-type]

#: Models too slow for the right-hand side (milliseconds per contact): ``railsim contact solve``
#: only, for the normal and the tangential problem together; not in scenarios.
OFFLINE_MODELS: dict[str, tuple[type[StrictModel], str, str]] = {
    "exact": (ExactOptions, "Kalker's exact theory of steady rolling on a discretised potential contact area "
              "(influence numbers of the half-space, FFT)", "Kalker (1990) Three-dimensional elastic bodies in "
              "rolling contact; Polonsky & Keer, Wear 231 (1999)"),
}
#: names a contact case accepts (the per-RHS models and the offline ones)
CaseNormalName = Literal[tuple(NORMAL_MODELS) + tuple(OFFLINE_MODELS)]  # type: ignore[valid-type]
CaseTangentialName = Literal[tuple(TANGENTIAL_MODELS) + tuple(OFFLINE_MODELS)]  # type: ignore[valid-type]


def options_fields(kind: str) -> dict:
    """Pydantic field definitions ``{model name: (options class, default)}`` of one kind.

    Only models that have options get a block.
    """
    models = NORMAL_MODELS if kind == "normal" else TANGENTIAL_MODELS
    return {m.name: (m.options, Field(default_factory=m.options, description=f"options of '{m.name}': {m.description}"))
            for m in models.values() if m.options is not NoOptions}


def model_params(material, mu: float = 0.3, normal: str = "hertz", tangential: str = "fastsim",
                 normal_options=None, tangential_options=None, b_min: float = 0.1) -> np.ndarray:
    """Pack the model choice and constants into the kernels' parameter vector (layout ``M_*``).

    Parameters
    ----------
    material : railsim.contact.models.Material
        Elastic constants (E [Pa], nu).
    mu : float
        Friction coefficient.
    normal, tangential : str
        Model names (:data:`NORMAL_MODELS`, :data:`TANGENTIAL_MODELS`).
    normal_options, tangential_options : options model or dict, optional
        The models' options (defaults when omitted).
    b_min : float
        Smallest curvature sum used by Hertz [1/m] (conformal contact guard).
    """
    if normal not in NORMAL_MODELS:
        raise KeyError(f"unknown normal model '{normal}' (known: {', '.join(NORMAL_MODELS)})")
    if tangential not in TANGENTIAL_MODELS:
        raise KeyError(f"unknown tangential model '{tangential}' (known: {', '.join(TANGENTIAL_MODELS)})")
    ns, ts = NORMAL_MODELS[normal], TANGENTIAL_MODELS[tangential]
    p = np.zeros(L.NM)
    p[L.M_ESTAR], p[L.M_G], p[L.M_NU], p[L.M_MU], p[L.M_E] = (material.E_star, material.G, material.nu, mu,
                                                               material.E)
    p[L.M_NORMAL] = ns.code
    p[L.M_TANGENTIAL] = ts.code
    p[L.M_BMIN] = b_min
    nb = ns.pack(normal_options)
    tb = ts.pack(tangential_options)
    p[L.M_N0:L.M_N0 + len(nb)] = nb
    p[L.M_T0:L.M_T0 + len(tb)] = tb
    if ns.region:
        nopt = ns.options.model_validate(normal_options or {}) if not isinstance(normal_options, ns.options) \
            else normal_options
        p[L.M_REGIONS] = 1.0
        p[L.M_NSAMP] = nopt.region_samples
    return p


#: stands for the creep table in the kernels' arguments when no table is installed (never read)
_EMPTY_CREEP_TABLE = np.array([5.0, 2, 2, 2, 2, 2, 0.28] + [0.0, 1.0] * 5 + [0.0] * 96)


class ModelTables:
    """The tables the kernels read: Kalker's coefficients, Hertz's unit solution, strip integrals.

    Built on first use (a few milliseconds each) and shared.
    """

    _shared: "ModelTables | None" = None
    _creep: dict = {}

    def __init__(self, creep_table=None):
        from railsim.contact.hertz import unit_table
        from railsim.contact.kalker import load_kalker_table
        from railsim.contact.strip_integrals import influence_table

        self.kcoef = load_kalker_table(require_c33=True).coef
        self.htab = unit_table()
        self.stab = influence_table()
        self.creep_table_path = creep_table
        if creep_table is None:
            # the shipped table when it is there; otherwise an empty one the kernels never read
            # (a 'table' model asks for it through for_options, which refuses the empty one)
            try:
                self.ctab = self.load_creep_table(None)
            except FileNotFoundError:
                self.ctab = _EMPTY_CREEP_TABLE
        else:
            self.ctab = self.load_creep_table(creep_table)

    @classmethod
    def load_creep_table(cls, path=None):
        """The packed creep table of ``path`` (default: the shipped one), read once per file.

        Raises
        ------
        FileNotFoundError, ValueError
            If the file is missing or is not a creep table.
        """
        from pathlib import Path

        from railsim.analysis.creep_table import default_table_path, load_table

        p = Path(path) if path is not None else default_table_path()
        key = str(p.resolve())
        if key not in cls._creep:
            if not p.is_file():
                raise FileNotFoundError(f"creep table {p} not found (build one with 'railsim table build')")
            cls._creep[key] = load_table(p)[0]
        return cls._creep[key]

    @classmethod
    def shared(cls) -> "ModelTables":
        if cls._shared is None:
            cls._shared = cls()
        return cls._shared

    @classmethod
    def for_options(cls, tangential: str, options) -> "ModelTables":
        """The shared tables, or tables with the creep table of a ``table`` model's ``file``."""
        if tangential != "table":
            return cls.shared()
        f = getattr(options, "file", None)
        if f is None:
            t = cls.shared()
            if t.ctab is _EMPTY_CREEP_TABLE:
                cls.load_creep_table(None)  # raises FileNotFoundError naming the file
            return t
        return cls(creep_table=f)

    def args(self):
        """``(kcoef, htab, stab, ctab)`` in the order the kernels take them."""
        return self.kcoef, self.htab, self.stab, self.ctab
