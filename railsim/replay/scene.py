"""What the replay draws, from the run's own metadata: the vehicle and track descriptions.

The results file holds the whole ``vehicle`` and ``track`` YAML (``railsim.simulate`` writes them
into the ``railsim`` metadata record); the replay takes the carbody, the bogie frames, the wheel
radii and the leading wheelset from there, never from body names or constants. A file without
descriptions (written by hand, or an old file) still replays: bodies as unit boxes, wheel radius
from the wheelset's height above the rails, and a warning says so.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def parse_configs(meta: dict, warnings: list):
    """(VehicleConfig | None, TrackConfig | None) from the metadata record; warnings for what is not there."""
    import yaml

    from railsim.config.track import TrackConfig
    from railsim.config.vehicle import VehicleConfig

    out = []
    for key, cls in (("vehicle", VehicleConfig), ("track", TrackConfig)):
        text = meta.get(key)
        if not text:
            warnings.append(f"no {key} description in the file: {key} geometry not drawn")
            out.append(None)
            continue
        try:
            out.append(cls.model_validate(yaml.safe_load(text)))
        except Exception as exc:  # noqa: BLE001 - the replay draws what it can
            warnings.append(f"{key} description in the file is not valid ({type(exc).__name__}): not drawn")
            out.append(None)
    return out


@dataclass
class BodyRole:
    """How one body of the run is drawn."""

    name: str
    kind: str                    #: "carbody", "bogie", "axlebox", "wheelset" or "other"
    size: tuple | None = None    #: box size [m] (bodies)
    config: object = None        #: the Body or Wheelset of the vehicle description (None: not described)


@dataclass
class Scene:
    """The vehicle of a run as the replay sees it."""

    bodies: dict[str, BodyRole] = field(default_factory=dict)
    carbody: str | None = None               #: body the 3D view follows
    leading: str | None = None               #: leading wheelset (largest x in the vehicle frame)
    radius: dict[str, float] = field(default_factory=dict)  #: nominal wheel radius of each wheelset [m]
    vehicle: object = None
    track: object = None

    def follow(self) -> str | None:
        """Entity path the 3D view tracks: a child that holds geometry (the viewer ignores a bare transform)."""
        name = self.carbody or next(iter(self.bodies), None)
        return f"/world/bodies/{name}/geometry" if name else None


def build_scene(run, vehicle, track, warnings: list) -> Scene:
    """Roles of the run's bodies from the vehicle description (``vehicle``: VehicleConfig or None)."""
    sc = Scene(vehicle=vehicle, track=track)
    ws_names = list(run.wheelset_names)
    if vehicle is not None:
        bodies = {b.name: b for b in vehicle.bodies}
        wheelsets = {w.name: w for w in vehicle.wheelsets}
        every = list(vehicle.bodies) + list(vehicle.wheelsets)
        drive = vehicle.drive_body or max(every, key=lambda b: b.mass).name
        # the carbody: the body the run is driven by, if it is a body (else the heaviest body)
        if drive in bodies:
            sc.carbody = drive
        elif vehicle.bodies:
            sc.carbody = max(vehicle.bodies, key=lambda b: b.mass).name
        # a bogie frame: a box body joined to a wheelset by a suspension element
        joined = set()
        for e in vehicle.elements:
            names = list(getattr(e, "bodies", []) or [])
            if any(n in wheelsets for n in names):
                joined |= {n for n in names if n in bodies}
        for name in run.body_names:
            if name in wheelsets:
                w = wheelsets[name]
                sc.bodies[name] = BodyRole(name, "wheelset", config=w)
                sc.radius[name] = float(w.nominal_radius)
            elif name in bodies:
                b = bodies[name]
                if name == sc.carbody:
                    kind = "carbody"
                elif b.shape == "axlebox":
                    kind = "axlebox"
                elif b.shape == "wheelset":
                    kind = "other"
                else:
                    kind = "bogie" if name in joined else "other"
                size = tuple(b.size) if b.size is not None else ((0.4, 0.3, 0.3) if kind == "axlebox" else None)
                sc.bodies[name] = BodyRole(name, kind, size=size, config=b)
            else:
                sc.bodies[name] = BodyRole(name, "other")
                warnings.append(f"body {name} is not in the vehicle description: drawn as a unit box")
        ws_cfg = [wheelsets[w] for w in ws_names if w in wheelsets]
        if ws_cfg:
            sc.leading = max(ws_cfg, key=lambda w: w.x).name
        for w in ws_names:
            if w in wheelsets:
                sc.radius[w] = float(wheelsets[w].nominal_radius)
    else:
        for name in run.body_names:
            sc.bodies[name] = BodyRole(name, "wheelset" if name in ws_names else "other")
        sc.leading = ws_names[0] if ws_names else None
    # radius of a wheelset not described: its axle height above the rails at the first step
    for w in ws_names:
        if w not in sc.radius:
            sc.radius[w] = _radius_from_run(run, w)
    return sc


def _radius_from_run(run, w) -> float:
    """Wheel radius of a wheelset without description: its mean rolling radius in the file, else 0.46 m."""
    j = run.wheelset(w)
    r = run.contacts.get("rolling_radius")
    if r is not None and r.shape[0]:
        v = r[:, j]
        v = v[np.isfinite(v)]
        if v.size:
            return float(np.median(v))
    return 0.46
