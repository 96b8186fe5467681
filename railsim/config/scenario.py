"""Scenario files for ``railsim run`` (pydantic, extra="forbid")."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from railsim.config.base import StrictModel, load_model
from railsim.config.contact import ContactModelOptions, MaterialConfig
from railsim.contact.registry import FastsimOptions, NormalName, TangentialName


class Speed(StrictModel):
    """Running speed with an explicit unit."""

    value: float = Field(gt=0.0)
    unit: Literal["km/h", "m/s"]

    @property
    def si(self) -> float:
        """Speed [m/s]."""
        return self.value / 3.6 if self.unit == "km/h" else self.value


class Solver(StrictModel):
    method: Literal["RK44", "DOPRI5", "GeneralizedAlpha"] = "RK44"
    step: float | Literal["auto"] = Field(
        "auto", description="time step [s]; 'auto': 0.5 ms, reduced at low speed where creep damping is stiff")
    newton_tolerance: float = Field(1e-4, gt=0.0, description="GeneralizedAlpha absolute Newton tolerance")
    dopri_tolerance: float = Field(1e-3, gt=0.0, description="DOPRI5 relative tolerance (absolute: 1e-3 of it)")
    dopri_min_step: float = Field(1e-4, gt=0.0, description="DOPRI5 smallest step [s] (contact jumps make the error control stall below it)")


class Output(StrictModel):
    rate_hz: float = Field(200.0, gt=0.0, le=10000.0, description="output samples per simulated second")
    channels: list[Literal["bodies", "tf", "wheelsets", "contacts"]] = Field(
        default_factory=lambda: ["bodies", "tf", "wheelsets", "contacts"])


class Stop(StrictModel):
    wall_time: float | None = Field(None, gt=0.0, description="stop after this many wall seconds")
    max_lateral: float = Field(0.030, gt=0.0, description="derailment: wheelset lateral displacement limit [m]")
    max_yq: float = Field(3.0, gt=0.0, description="stop when a wheel's Y/Q exceeds this (sustained over 2 m)")


class Contact(ContactModelOptions):
    """Contact models by name (railsim.contact.registry) with one options block per model."""

    normal_model: NormalName = Field("hunt_crossley", description="normal model (railsim.contact.registry)")
    tangential_model: TangentialName = Field("fastsim", description="tangential model (railsim.contact.registry)")
    friction: float = Field(0.3, gt=0.0, le=1.5)
    material: MaterialConfig = MaterialConfig()
    fastsim: FastsimOptions = Field(default_factory=lambda: FastsimOptions(nx=10, ny=10),
                                    description="options of 'fastsim' (10 x 10 cells by default in the dynamics)")


class ScenarioConfig(StrictModel):
    name: str
    description: str = ""
    vehicle: str = Field(description="vehicle YAML file (relative to this file) or a name in vehicles/")
    track: str = Field(description="track YAML file (relative to this file) or a name in tracks/")
    speed: Speed
    start_station: float | None = Field(None, ge=0.0, description="vehicle centre at this station [m] (default: rear axle at 0.5 m)")
    duration: float | None = Field(None, gt=0.0, description="simulated time [s]")
    distance: float | None = Field(None, gt=0.0, description="distance to run [m]")
    initial_lateral_offset: float = Field(0.0, ge=-0.01, le=0.01, description="lateral offset of every wheelset at start [m]")
    contact: Contact = Contact()
    solver: Solver = Solver()
    output: Output = Output()
    stop: Stop = Stop()

    @model_validator(mode="after")
    def _duration_or_distance(self):
        if (self.duration is None) == (self.distance is None):
            raise ValueError("give exactly one of 'duration' [s] and 'distance' [m]")
        return self

    def resolve(self, base: Path) -> tuple[Path, Path]:
        """Paths of the vehicle and track files."""
        root = Path(__file__).resolve().parents[2]

        def find(v, folder):
            for cand in (base / v, base / folder / v, root / folder / v, root / folder / f"{v}.yaml", Path(v)):
                if cand.is_file():
                    return cand
            return None
        return find(self.vehicle, "vehicles"), find(self.track, "tracks")


def load_scenario(path: str | Path) -> ScenarioConfig:
    return load_model(path, ScenarioConfig)
