"""Configuration of the ``railsim contact`` commands (SI units unless a field name says mm).

* :class:`GeometryConfig`: wheelset/track geometry for ``railsim contact geometry``.
* :class:`ContactCase`: one contact problem for ``railsim contact solve``.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import Field, create_model, field_validator, model_validator

from railsim.config.base import is_file, StrictModel
from railsim.contact.registry import (CaseNormalName, CaseTangentialName, ExactOptions,  # noqa: F401
                                      FastsimOptions, NormalName, PolachOptions, TangentialName, options_fields)


def parse_inclination(v) -> float:
    """Rail inclination as an angle [rad] from ``"1:40"``, ``"1/40"``, ``0`` or a number in rad."""
    if isinstance(v, (int, float)):
        if not (0.0 <= float(v) < 0.2):
            raise ValueError("expected an angle in rad between 0 and 0.2, or a ratio like '1:40'")
        return float(v)
    s = str(v).strip()
    m = re.fullmatch(r"1\s*[:/]\s*(\d+(?:\.\d+)?)", s)
    if m:
        n = float(m.group(1))
        if not n >= 5.0:  # 1:5 is 11 degrees; rails are laid at 1:20 or 1:40
            raise ValueError(f"a rail inclination 1:n needs n >= 5 (rails are laid at 1:20 or 1:40), got {v!r}")
        return math.atan(1.0 / n)
    if s in ("0", "none", "vertical"):
        return 0.0
    raise ValueError(f"expected a ratio like '1:40' or an angle in rad, got {v!r}")


class PlacementConfig(StrictModel):
    """Profiles and their placement: a wheelset on a pair of rails."""

    wheel: str = Field("S1002", description="wheel profile: standard name (S1002, MBench_S1002_v3) or file (.prw, .csv, .txt in mm)")
    rail: str = Field("60E1", description="rail profile: standard name (60E1, UIC60, 54E1, MBench_UIC60_v3) or file (.prr, .csv, .txt in mm)")
    wheel_right: str | None = Field(None, description="right wheel profile if different from the left")
    rail_right: str | None = Field(None, description="right rail profile if different from the left")
    nominal_radius_mm: float = Field(460.0, gt=100.0, lt=1000.0, description="wheel radius at the tape circle [mm] (of the left wheel when nominal_radius_right_mm is given)")
    nominal_radius_right_mm: float | None = Field(None, gt=100.0, lt=1000.0, description="right wheel's radius at the tape circle if different from the left [mm] (EN 15302 cases E5-E8: 460 and 459)")
    smoothing_mm: float | None = Field(None, ge=0.0, le=0.5, description="profile smoothing: RMS deviation of the smoothing spline from the profile points [mm]; default: 0 for analytic and SIMPACK profiles (a SIMPACK file's own approx.smooth if set), 0.005 for text/CSV files")
    back_to_back_mm: float = Field(1360.0, gt=1000.0, lt=2000.0, description="distance between the wheels' inner faces [mm]")
    flange_back_mm: float = Field(70.0, gt=0.0, lt=200.0, description="flange back to tape circle [mm] (70 for S1002)")
    gauge_mm: float = Field(1435.0, gt=900.0, lt=2000.0, description="track gauge 14 mm below the top of rail [mm]")
    inclination: float | str = Field("1:40", validate_default=True, description="rail inclination towards the track centre: '1:40', '1:20', 0 or an angle in rad")
    @field_validator("inclination")
    @classmethod
    def _incl(cls, v):
        return parse_inclination(v)

    def resolve_paths(self, base: Path):
        """Make profile file paths relative to the YAML file's folder."""
        upd = {}
        for f in ("wheel", "rail", "wheel_right", "rail_right"):
            v = getattr(self, f)
            if v and is_file(base / v):
                upd[f] = str(base / v)
        return self.model_copy(update=upd)


class GeometryConfig(PlacementConfig):
    """Wheelset on track for the static contact geometry."""

    lateral_range_mm: float = Field(10.0, gt=0.0, le=30.0, description="lateral shifts from -range to +range [mm]")
    step_mm: float = Field(0.1, ge=1e-3, le=2.0, description="step of the lateral shift [mm] (1 um to 2 mm)")
    yaw_mrad: float = Field(0.0, ge=-50.0, le=50.0, description="wheelset yaw (angle of attack) [mrad]")
    conicity_amplitude_mm: float = Field(3.0, gt=0.0, le=20.0, description="amplitude for the EN 15302 equivalent conicity [mm]")
    conicity_convention: Literal["no_roll", "rigid_roll"] = Field("no_roll", description="delta_r used for the equivalent conicity: 'no_roll' (EN 15302: each wheel lowered onto its rail with the axle level; reproduces the standard's reference data) or 'rigid_roll' (the rigid wheelset resting on both rails, rolled)")
    flange_angle_deg: float = Field(45.0, gt=10.0, lt=90.0, description="contact angle from which a contact counts as flange contact [deg] (ends the conicity function)")


class CurvatureGeometry(StrictModel):
    type: Literal["curvatures"]
    A: float = Field(ge=1e-3, le=1e4, description="curvature sum in the rolling plane [1/m] (1e-3 to 1e4: "
                     "radii from 0.1 mm to 1 km)")
    B: float = Field(ge=1e-3, le=1e4, description="curvature sum in the lateral plane [1/m] (1e-3 to 1e4)")


class SemiAxesGeometry(StrictModel):
    type: Literal["semi_axes"]
    a: float = Field(gt=0.0, lt=0.1, description="semi-axis in the rolling direction [m]")
    b: float = Field(gt=0.0, lt=0.1, description="lateral semi-axis [m]")


class ProfileGeometry(GeometryConfig):
    type: Literal["profiles"]
    lateral_shift_mm: float = Field(0.0, ge=-30.0, le=30.0, description="wheelset lateral shift [mm]")
    side: Literal["left", "right"] = Field("left", description="which wheel's contact to solve")


class MaterialConfig(StrictModel):
    """Identical elastic wheel and rail: give E and nu, or G and nu (SI)."""

    E: float | None = Field(None, gt=0.0, description="Young's modulus [Pa]")
    G: float | None = Field(None, gt=0.0, description="shear modulus [Pa]")
    nu: float = Field(0.28, ge=0.0, le=0.5, description="Poisson's ratio")

    @property
    def youngs_modulus(self) -> float:
        """Young's modulus [Pa], from G and nu when G was given (E = 2 G (1 + nu))."""
        return self.E if self.E is not None else 2.0 * self.G * (1.0 + self.nu)

    @model_validator(mode="after")
    def _one_modulus(self):
        if self.E is None and self.G is None:
            self.E = 210e9
        elif self.E is not None and self.G is not None:
            raise ValueError("give either E or G, not both")
        return self


class Creepage(StrictModel):
    xi: float = Field(0.0, description="longitudinal creepage [-]")
    eta: float = Field(0.0, description="lateral creepage [-]")
    phi: float = Field(0.0, description="spin creepage [1/m]")


def model_options(cfg, name: str):
    """The options block of model ``name`` in a configuration (None when the model has none)."""
    return getattr(cfg, name, None)


#: option blocks of every model, one field per model name (from the registry)
ContactModelOptions = create_model("ContactModelOptions", __base__=StrictModel,
                                   **options_fields("normal"), **options_fields("tangential"))


class ContactCase(ContactModelOptions):
    """One wheel-rail contact problem (``railsim contact solve``), SI units."""

    geometry: Annotated[Union[CurvatureGeometry, SemiAxesGeometry, ProfileGeometry],
                        Field(discriminator="type")]
    material: MaterialConfig = MaterialConfig()
    normal_force: float | None = Field(None, gt=0.0, le=1e7, description="normal force [N] (at most 10 MN)")
    approach: float | None = Field(None, gt=0.0, lt=0.005, description="approach (penetration) [m]")
    creepage: Creepage = Creepage()
    friction: float = Field(0.3, gt=0.0, le=2.0, description="friction coefficient mu")
    speed: float = Field(20.0, gt=0.0, le=200.0, description="rolling speed [m/s] (Polach's falling friction; the exact solver's frictional power)")
    normal_model: CaseNormalName = Field("hertz", description="normal model (railsim.contact.registry; 'exact': Kalker's exact theory)")
    tangential_model: CaseTangentialName = Field("fastsim", description="tangential model (railsim.contact.registry; 'exact': Kalker's exact theory)")
    exact: ExactOptions = Field(default_factory=ExactOptions, description="options of the exact solver (normal_model and tangential_model 'exact')")

    @model_validator(mode="after")
    def _force_or_approach(self):
        if (self.normal_force is None) == (self.approach is None):
            raise ValueError("give exactly one of 'normal_force' [N] and 'approach' [m]")
        if (self.normal_model == "exact") != (self.tangential_model == "exact"):
            raise ValueError("the exact solver solves the normal and the tangential problem together: "
                             "set both normal_model and tangential_model to 'exact'")
        return self


class LateralSweep(StrictModel):
    """Lateral shifts from start to stop (inclusive) in steps [mm]."""

    start: float = Field(ge=-30.0, le=30.0, description="first lateral shift [mm]")
    stop: float = Field(ge=-30.0, le=30.0, description="last lateral shift [mm]")
    step: float = Field(gt=0.0, le=10.0, description="step [mm]")

    def values_mm(self) -> list[float]:
        n = int(math.floor((self.stop - self.start) / self.step + 1e-9))
        if n < 0:
            raise ValueError("stop must not be below start")
        if n > 10000:
            raise ValueError(f"{n + 1} lateral shifts: at most 10001")
        return [self.start + i * self.step for i in range(n + 1)]


class WheelsetPlacement(PlacementConfig):
    """The wheelset on its rails: lateral shift(s), yaw, and the vertical load or the pose."""

    lateral_shift_mm: float | list[float] | LateralSweep = Field(
        0.0, description="lateral shift of the wheelset [mm], + left: one value, a list, or {start, stop, step}")
    yaw_mrad: float | list[float] = Field(0.0, description="wheelset yaw [mrad] (+ turns the left end backwards, railsim.frames): one value, or one per lateral shift (the Manchester benchmark's A-2.2 yaws 2.4 mrad per mm)")
    wheel_load: float | list[float] | None = Field(
        None, description="vertical force of each wheel on its rail [N] (one value, or [left, right]); the height and roll are solved")
    height_mm: float | None = Field(None, description="axle centre above the top-of-rail plane [mm] (with roll_mrad instead of wheel_load)")
    roll_mrad: float | None = Field(None, description="wheelset roll [mrad] (with height_mm)")

    @model_validator(mode="after")
    def _load_or_pose(self):
        has_pose = self.height_mm is not None or self.roll_mrad is not None
        if (self.wheel_load is None) == (not has_pose):
            raise ValueError("give either 'wheel_load' [N] or both 'height_mm' and 'roll_mrad'")
        if has_pose and (self.height_mm is None or self.roll_mrad is None):
            raise ValueError("give both 'height_mm' and 'roll_mrad'")
        if self.wheel_load is not None:
            loads = self.wheel_load if isinstance(self.wheel_load, list) else [self.wheel_load]
            if len(loads) not in (1, 2) or any(not (0.0 < q < 1e6) for q in loads):
                raise ValueError("wheel_load: one or two forces between 0 and 1e6 N")
        if isinstance(self.lateral_shift_mm, list) and not (1 <= len(self.lateral_shift_mm) <= 10001):
            raise ValueError("lateral_shift_mm: a list of 1 to 10001 values")
        yaws = self.yaw_mrad if isinstance(self.yaw_mrad, list) else [self.yaw_mrad]
        if any(not (-50.0 <= v <= 50.0) for v in yaws):
            raise ValueError("yaw_mrad: values between -50 and 50 mrad")
        if isinstance(self.yaw_mrad, list) and len(self.yaw_mrad) != len(self.shifts_mm()):
            raise ValueError(f"yaw_mrad: {len(self.yaw_mrad)} values for {len(self.shifts_mm())} lateral shifts "
                             "(one value, or one per shift)")
        return self

    def yaws_mrad(self) -> list[float]:
        """Yaw per lateral shift [mrad]."""
        n = len(self.shifts_mm())
        return list(self.yaw_mrad) if isinstance(self.yaw_mrad, list) else [self.yaw_mrad] * n

    def shifts_mm(self) -> list[float]:
        v = self.lateral_shift_mm
        return v.values_mm() if isinstance(v, LateralSweep) else (list(v) if isinstance(v, list) else [v])

    def loads(self) -> tuple[float, float] | None:
        if self.wheel_load is None:
            return None
        q = self.wheel_load if isinstance(self.wheel_load, list) else [self.wheel_load]
        return (q[0], q[-1])


class WheelsetCase(ContactModelOptions):
    """The wheelset contact problem (``railsim contact solve``, a file with a ``wheelset`` block).

    Both wheels on their rails, every contact solved by the dynamics' kernel, creepages from
    the kinematics (forward speed and the wheelset's angular velocity about its axle).
    """

    wheelset: WheelsetPlacement
    material: MaterialConfig = MaterialConfig()
    friction: float = Field(0.3, gt=0.0, le=2.0, description="friction coefficient mu")
    speed: float = Field(2.0, gt=0.0, le=200.0, description="forward speed V of the wheelset [m/s]")
    angular_velocity: float | list[float] | None = Field(None, description="angular velocity about the axle [rad/s], + rolling forward: one value or one per lateral shift (default from pitch_creepage)")
    pitch_creepage: float = Field(0.0, ge=-1.0, le=1.0, description="1 - omega r0 / V: 0 rolls freely at the nominal radius")
    normal_model: NormalName = Field("hertz", description="normal model (railsim.contact.registry)")
    tangential_model: TangentialName = Field("fastsim", description="tangential model (railsim.contact.registry)")
