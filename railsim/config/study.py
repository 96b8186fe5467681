"""Study files for ``railsim batch`` (pydantic, extra="forbid").

A study names a base scenario and the fields to sweep. Field paths are those of ``--set``
(:mod:`railsim.case`): into the scenario, or after ``vehicle.`` / ``track.`` into its vehicle and
track files. Example (the seed-001 study, ``scenarios/seed001_study.yaml``)::

    name: seed001
    scenario: seed001_R450.yaml
    design: one_at_a_time
    base: {speed.value: 10, contact.friction: 0.1, vehicle.wheelsets.*.nominal_radius: 0.33}
    factors:
      speed.value: [10, 20, 30, 40, 50, 60]
      contact.friction: [0.1, 0.2, 0.3, 0.4]
      vehicle.wheelsets.*.nominal_radius: [0.33, 0.37, 0.41, 0.45]
    cross:
      track: [../tracks/seed001_R450.yaml, ../tracks/seed001_R100.yaml]
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from railsim.config.base import StrictModel


class StudyConfig(StrictModel):
    """A batch study: a base scenario, fixed overrides, and a design over factors."""

    name: str
    description: str = ""
    scenario: str = Field(description="base scenario file, relative to this study file")
    set: dict[str, Any] = Field(default_factory=dict,
                                description="overrides applied to every run: {PATH: VALUE}")
    design: Literal["grid", "zip", "one_at_a_time"] = Field(
        "grid", description="grid: every combination of the factors' values; zip: the i-th values together "
        "(equal lengths); one_at_a_time: the base point, then each factor through its values with the "
        "others at the base")
    factors: dict[str, list[Any]] = Field(description="{PATH: [values]}", min_length=1)
    base: dict[str, Any] = Field(default_factory=dict,
                                 description="one_at_a_time: the base point {PATH: VALUE} (default: each "
                                 "factor's first value)")
    cross: dict[str, list[Any]] = Field(default_factory=dict,
                                        description="every run of the design is repeated for each combination "
                                        "of these {PATH: [values]} (a full grid)")
    seed: int = Field(0, ge=0, description="study seed; each run's seed is derived from it and the run's case")
    mcap: bool = Field(True, description="keep each run's MCAP file (runs/<id>.mcap)")
    settle_m: float = Field(5.0, ge=0.0, description="steady curving: metres past the curve's start before "
                            "the averaging window opens")

    @model_validator(mode="after")
    def _check(self):
        for k, v in list(self.factors.items()) + list(self.cross.items()):
            if len(v) == 0:
                raise ValueError(f"'{k}' has no values")
        if self.design == "zip" and len({len(v) for v in self.factors.values()}) > 1:
            raise ValueError("design 'zip' needs factors of equal length: "
                             + ", ".join(f"{k}: {len(v)}" for k, v in self.factors.items()))
        if self.design != "one_at_a_time" and self.base:
            raise ValueError("'base' is only used by design 'one_at_a_time'")
        extra = set(self.base) - set(self.factors)
        if extra:
            raise ValueError(f"'base' names paths that are not factors: {', '.join(sorted(extra))}")
        both = set(self.factors) & set(self.cross)
        if both:
            raise ValueError(f"paths both in 'factors' and 'cross': {', '.join(sorted(both))}")
        return self
