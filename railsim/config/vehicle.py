"""Vehicle files: rigid bodies, wheelsets and suspension elements (pydantic, extra="forbid").

Vehicle frame (used for every position in the file): x forward from the vehicle centre,
y to the left, z up from the top-of-rail plane, all in metres; the vehicle starts with
this frame on the track frame at its initial station. SI units throughout
(kg, kg m^2, N/m, N s/m, N m/rad).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import Field, field_validator, model_validator

from railsim.config.base import StrictModel, load_model

Vec3 = tuple[float, float, float]
Vec6 = tuple[float, float, float, float, float, float]
#: a principal moment of inertia [kg m^2]: positive (a zero one divides the equations of motion by zero)
Inertia = Annotated[float, Field(gt=0.0, le=1e7)]
Inertia3 = tuple[Inertia, Inertia, Inertia]
#: a body mass [kg] (a locomotive carbody is about 1e5 kg)
Mass = Annotated[float, Field(gt=0.0, le=1e6)]
#: a suspension deflection limit [m] (from the static position; the run's suspension sanity check)
Reach = Annotated[float, Field(gt=0.0, le=10.0)]
#: a suspension rotation limit [rad]
AngleReach = Annotated[float, Field(gt=0.0, le=3.14)]

#: the sanity check of every element (``stop.suspension`` of the scenario): what ``deflection_limit``
#: means, and its default
_LIMIT_DOC = ("sanity range [m] of the deflection from the static position (the run stops, or warns with "
              "stop.suspension: warn, beyond it)")


class Body(StrictModel):
    """A rigid body."""

    name: str
    mass: Mass = Field(description="mass [kg], 0 < m <= 1e6")
    inertia: Inertia3 = Field(description="principal moments Ixx, Iyy, Izz about the CG, body axes = vehicle axes "
                              "[kg m^2], each 0 < I <= 1e7")
    cg: Vec3 = Field(description="centre of gravity in the vehicle frame [m]")
    shape: Literal["box", "wheelset", "axlebox"] = Field("box", description="drawing hint for the replay")
    size: Vec3 | None = Field(None, description="box size for drawing [m]")


class Wheelset(StrictModel):
    """A wheelset body with its wheels."""

    name: str
    mass: Mass = Field(description="mass [kg], 0 < m <= 1e6")
    inertia: Inertia3 = Field(description="Ixx, Iyy (axle), Izz [kg m^2], each 0 < I <= 1e7")
    x: float = Field(description="longitudinal position of the axle in the vehicle frame [m]")
    nominal_radius: float = Field(0.46, gt=0.1, lt=1.0, description="wheel radius at the tape circle [m]")
    back_to_back: float = Field(1.360, gt=1.0, lt=2.0, description="back-to-back distance [m]")
    flange_back: float = Field(0.070, gt=0.0, lt=0.2, description="flange back to tape circle [m]")
    wheel_profile: str = Field("S1002", description="wheel profile: standard name or file")


class LinearSpringDamper(StrictModel):
    """Linear 6-DOF spring-damper between two bodies (an Exudyn RigidBodySpringDamper).

    Stiffness and damping act in the frame of ``bodies[0]`` at ``position``:
    translations x, y, z then rotations about x, y, z. With a wheelset as
    ``bodies[1]`` the rotational terms must be zero except for the spin
    (which the model always leaves free).
    """

    type: Literal["spring_damper"]
    name: str
    bodies: tuple[str, str]
    position: Vec3 = Field(description="attachment point in the vehicle frame (both bodies) [m]")
    stiffness: Vec6 = Field(description="kx, ky, kz [N/m], krx, kry, krz [N m/rad]")
    damping: Vec6 = Field((0.0,) * 6, description="cx, cy, cz [N s/m], crx, cry, crz [N m s/rad]")
    deflection_limit: tuple[Reach, Reach, Reach] | None = Field(
        None, description=_LIMIT_DOC + ", x, y, z in the frame of bodies[0]; default 30, 30, 60 mm for a primary "
                          "element (one of the bodies a wheelset or an axlebox on a bearing), else 150, 100, 100 mm")


class BumpStop(StrictModel):
    """Nonlinear stop along one axis of ``bodies[0]``, force from a table beyond a gap."""

    type: Literal["bump_stop"]
    name: str
    bodies: tuple[str, str]
    position: Vec3 = Field(description="point of action in the vehicle frame [m]")
    axis: Literal["x", "y", "z"] = "y"
    gap: float = Field(ge=0.0, description="free play before the stop acts [m]")
    table: list[tuple[float, float]] = Field(
        min_length=2, description="(relative displacement [m], force [N]) pairs, increasing, beyond the gap")
    deflection_limit: Reach | None = Field(
        None, description=_LIMIT_DOC + " along the axis; default the table's last displacement (the stop solid)")

    @field_validator("table")
    @classmethod
    def _increasing(cls, t):
        d = np.array([p[0] for p in t])
        f = np.array([p[1] for p in t])
        if np.any(np.diff(d) <= 0) or np.any(np.diff(f) < 0) or np.any(f < 0):
            raise ValueError("displacements must increase and forces be non-negative and non-decreasing")
        return t


class Torsion(StrictModel):
    """Torsional spring-damper on the relative rotation about one axis of ``bodies[0]``.

    ``anti_roll_bar``: about x; ``yaw_stiffness`` (bogie yaw / bending stiffness of the
    secondary suspension): about z.
    """

    type: Literal["anti_roll_bar", "yaw_stiffness"]
    name: str
    bodies: tuple[str, str]
    stiffness: float = Field(ge=0.0, description="[N m/rad]")
    damping: float = Field(0.0, ge=0.0, description="[N m s/rad]")
    deflection_limit: AngleReach | None = Field(
        None, description="sanity range [rad] of the relative rotation (the run stops, or warns with "
                          "stop.suspension: warn, beyond it); default 0.1 rad for anti_roll_bar, 0.35 for yaw_stiffness")


class Bearing(StrictModel):
    """Penalty bearing between an axlebox (``bodies[0]``) and a wheelset: stiff in every
    direction except the spin about the axle."""

    type: Literal["bearing"]
    name: str
    bodies: tuple[str, str]
    stiffness: float = Field(gt=0.0, description="translational penalty stiffness [N/m]")
    tilt_stiffness: float = Field(gt=0.0, description="rotational penalty stiffness about x and z [N m/rad]")
    damping: float = Field(0.0, ge=0.0, description="translational damping [N s/m]")
    tilt_damping: float = Field(0.0, ge=0.0, description="rotational damping [N m s/rad]")
    deflection_limit: Reach | None = Field(
        None, description=_LIMIT_DOC + ", each of x, y, z; default 5 mm (the bearing's penalty stiffness "
                          "lets it yield well under 1 mm)")


Element = Annotated[Union[LinearSpringDamper, BumpStop, Torsion, Bearing], Field(discriminator="type")]


class VehicleConfig(StrictModel):
    """A vehicle: a new vehicle is a new file of this form."""

    name: str
    description: str = ""
    bodies: list[Body] = Field(default_factory=list)
    wheelsets: list[Wheelset] = Field(min_length=1)
    elements: list[Element] = Field(default_factory=list)
    drive_body: str | None = Field(None, description="body held at the running speed (default: the heaviest)")

    @model_validator(mode="after")
    def _names(self):
        names = [b.name for b in self.bodies] + [w.name for w in self.wheelsets]
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"body names must be unique: {', '.join(dup)}")
        for e in self.elements:
            for b in e.bodies:
                if b not in names:
                    raise ValueError(f"element '{e.name}' connects unknown body '{b}' (known: {', '.join(names)})")
        if self.drive_body is not None and self.drive_body not in names:
            raise ValueError(f"drive_body '{self.drive_body}' is not a body")
        return self

    @property
    def all_names(self) -> list[str]:
        return [b.name for b in self.bodies] + [w.name for w in self.wheelsets]


def load_vehicle(path: str | Path) -> VehicleConfig:
    """Load and validate a vehicle YAML file."""
    return load_model(path, VehicleConfig)
