"""Protobuf message classes of the results file, built at import time.

No ``protoc`` step: the ``.proto`` files are written here as
``FileDescriptorProto`` objects, added to a private descriptor pool (so they
never clash with other copies of the foxglove schemas in the default pool) and
turned into classes with :func:`google.protobuf.message_factory.GetMessageClass`.

Files (the names and field numbers of the ``foxglove`` ones are those of the
official foxglove schemas, so Foxglove / Lichtblick / Rerun recognise them):

* ``google/protobuf/timestamp.proto`` (well-known type, copied from protobuf)
* ``foxglove/Vector3.proto``      ``foxglove.Vector3 {double x = 1; y = 2; z = 3}``
* ``foxglove/Quaternion.proto``   ``foxglove.Quaternion {double x = 1; y = 2; z = 3; w = 4}``
* ``foxglove/FrameTransform.proto`` ``foxglove.FrameTransform {timestamp = 1;
  parent_frame_id = 2; child_frame_id = 3; translation = 4; rotation = 5}``
* ``railsim/results.proto``       package ``railsim``: the railsim messages.

:func:`file_descriptor_set` gives the serialized ``FileDescriptorSet`` (the
message's file plus all its dependencies, dependencies first) that goes into
an MCAP schema record with encoding ``"protobuf"``.

All values SI (m, s, rad, N, Pa). Timestamps are simulated time.
"""

from __future__ import annotations

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory, timestamp_pb2

_F = descriptor_pb2.FieldDescriptorProto
_DOUBLE = _F.TYPE_DOUBLE
_STRING = _F.TYPE_STRING
_UINT32 = _F.TYPE_UINT32
_MSG = _F.TYPE_MESSAGE
_OPT = _F.LABEL_OPTIONAL
_REP = _F.LABEL_REPEATED

TIMESTAMP_FILE = "google/protobuf/timestamp.proto"
VECTOR3_FILE = "foxglove/Vector3.proto"
QUATERNION_FILE = "foxglove/Quaternion.proto"
FRAME_TRANSFORM_FILE = "foxglove/FrameTransform.proto"
RAILSIM_FILE = "railsim/results.proto"

#: Version of the railsim message layout (written to the file's metadata).
#: "2": ``Contact.strips`` (``railsim.PatchStrip``) added; files of version "1" read the same (no strips).
SCHEMA_VERSION = "2"


def _file(name: str, package: str, deps: list[str] = ()) -> descriptor_pb2.FileDescriptorProto:
    f = descriptor_pb2.FileDescriptorProto(name=name, package=package, syntax="proto3")
    f.dependency.extend(deps)
    return f


def _message(f: descriptor_pb2.FileDescriptorProto, name: str, fields: list[tuple]) -> None:
    """Add message ``name`` to file ``f``; ``fields`` are ``(name, number, type[, type_name][, label])``."""
    m = f.message_type.add(name=name)
    for spec in fields:
        fname, number, ftype = spec[:3]
        type_name = spec[3] if len(spec) > 3 else None
        label = spec[4] if len(spec) > 4 else _OPT
        fd = m.field.add(name=fname, number=number, type=ftype, label=label)
        if type_name:
            fd.type_name = type_name


def _build_files() -> list[descriptor_pb2.FileDescriptorProto]:
    ts = descriptor_pb2.FileDescriptorProto()
    timestamp_pb2.DESCRIPTOR.CopyToProto(ts)

    vec = _file(VECTOR3_FILE, "foxglove")
    _message(vec, "Vector3", [("x", 1, _DOUBLE), ("y", 2, _DOUBLE), ("z", 3, _DOUBLE)])

    quat = _file(QUATERNION_FILE, "foxglove")
    _message(quat, "Quaternion", [("x", 1, _DOUBLE), ("y", 2, _DOUBLE), ("z", 3, _DOUBLE), ("w", 4, _DOUBLE)])

    tf = _file(FRAME_TRANSFORM_FILE, "foxglove", [QUATERNION_FILE, VECTOR3_FILE, TIMESTAMP_FILE])
    _message(tf, "FrameTransform", [
        ("timestamp", 1, _MSG, ".google.protobuf.Timestamp"),
        ("parent_frame_id", 2, _STRING),
        ("child_frame_id", 3, _STRING),
        ("translation", 4, _MSG, ".foxglove.Vector3"),
        ("rotation", 5, _MSG, ".foxglove.Quaternion"),
    ])

    rs = _file(RAILSIM_FILE, "railsim", [TIMESTAMP_FILE, VECTOR3_FILE, QUATERNION_FILE])
    TS, V3, Q = ".google.protobuf.Timestamp", ".foxglove.Vector3", ".foxglove.Quaternion"
    # Rigid body state in the GLOBAL frame (x, y horizontal, z up), topic /bodies/<name>.
    _message(rs, "BodyState", [
        ("timestamp", 1, _MSG, TS),          # simulated time
        ("name", 2, _STRING),                # body name (also the /tf child frame)
        ("position", 3, _MSG, V3),           # position of the body reference point [m], global
        ("orientation", 4, _MSG, Q),         # orientation body -> global (unit quaternion)
        ("velocity", 5, _MSG, V3),           # velocity of the reference point [m/s], global
        ("angular_velocity", 6, _MSG, V3),   # angular velocity [rad/s], global components
        ("distance", 7, _DOUBLE),            # distance run along the track [m]
    ])
    # Forces of one wheel on its rail, summed over the contacts (track frame of the station).
    _message(rs, "WheelLoad", [
        ("lateral_force", 1, _DOUBLE),       # Y: lateral wheel-rail force [N]
        ("vertical_force", 2, _DOUBLE),      # Q: vertical wheel-rail force [N]
        ("derailment_ratio", 3, _DOUBLE),    # Y/Q [-]
    ])
    # Wheelset relative to the track, topic /wheelsets/<name>.
    _message(rs, "WheelsetState", [
        ("timestamp", 1, _MSG, TS),
        ("name", 2, _STRING),
        ("station", 3, _DOUBLE),             # s: station of the wheelset along the track [m]
        ("lateral_displacement", 4, _DOUBLE),  # y of the axle centre, track frame, + left [m]
        ("angle_of_attack", 5, _DOUBLE),     # yaw relative to the track [rad]
        ("left", 6, _MSG, ".railsim.WheelLoad"),
        ("right", 7, _MSG, ".railsim.WheelLoad"),
        ("yaw_rate", 8, _DOUBLE),            # yaw rate relative to the track [rad/s] (0 if not computed)
    ])
    # Kalker creepages in the contact frame (t1, t2, n).
    _message(rs, "Creepage", [
        ("xi", 1, _DOUBLE),                  # longitudinal creepage [-]
        ("eta", 2, _DOUBLE),                 # lateral creepage [-]
        ("phi", 3, _DOUBLE),                 # spin creepage [1/m]
    ])
    # Tangential force on the wheel in the contact frame.
    _message(rs, "CreepForce", [
        ("fx", 1, _DOUBLE),                  # along t1 (rolling direction) [N]
        ("fy", 2, _DOUBLE),                  # along t2 (lateral, tangent plane) [N]
    ])
    # Hertzian contact patch.
    _message(rs, "ContactPatch", [
        ("a", 1, _DOUBLE),                   # semi-axis in the rolling direction [m]
        ("b", 2, _DOUBLE),                   # lateral semi-axis [m]
        ("p_max", 3, _DOUBLE),               # maximum pressure [Pa]
    ])
    # One lateral strip of a non-elliptic contact patch (railsim.contact.layout SP_* fields): the
    # patch is cut in strips across the rolling direction; within a strip the pressure is
    # semi-elliptic along x, p(x) = p0 sqrt(1 - (x - position.x)^2 / half_length^2), so the patch
    # outline is x = position.x +/- half_length over the strip's lateral extent (position -/+
    # width/2 along the strip's tangent (0, n_z, -n_y)). Also the shape of later patch models
    # (Kik-Piotrowski outline, curved-patch strips, exact-solver grids written as strips).
    # TRACK frame at the wheelset's station, like the Contact that holds it.
    _message(rs, "PatchStrip", [
        ("u", 1, _DOUBLE),                   # unrolled lateral coordinate of the strip centre: wheel profile arc length [m]
        ("width", 2, _DOUBLE),               # strip width along the patch surface [m]
        ("half_length", 3, _DOUBLE),         # half-length in the rolling direction x_L [m]
        ("position", 4, _MSG, V3),           # strip centre [m]: x rolling-direction position (lead), y, z on the patch
        ("normal", 5, _MSG, V3),             # unit strip normal rail -> wheel (x = 0: in the track y-z plane)
        ("penetration", 6, _DOUBLE),         # rigid penetration of the strip along its normal [m]
        ("p0", 7, _DOUBLE),                  # peak pressure of the strip [Pa]
        ("normal_force", 8, _DOUBLE),        # normal force of the strip along its normal [N]
        ("fx", 9, _DOUBLE),                  # creep force on the wheel along t1 (rolling direction) [N]
        ("fy", 10, _DOUBLE),                 # creep force on the wheel along the strip's lateral tangent [N]
    ])
    # One wheel-rail contact; vectors in the TRACK frame at the wheelset's station
    # (x along the track, y left, z up; railsim.frames).
    _message(rs, "Contact", [
        ("slot", 1, _UINT32),                # slot index 0..MAXC-1 of the contact search
        ("y_wheel", 2, _DOUBLE),             # position on the wheel profile from the tape circle, + field side [m]
        ("y_rail", 3, _DOUBLE),              # position on the rail profile, + field side [m]
        ("s_wheel", 4, _DOUBLE),             # wheel profile arc length [m]
        ("s_rail", 5, _DOUBLE),              # rail profile arc length [m]
        ("position", 6, _MSG, V3),           # contact point, track frame [m]
        ("contact_angle", 7, _DOUBLE),       # gamma, + when the normal tilts to the track centre [rad]
        ("rolling_radius", 8, _DOUBLE),      # distance of the wheel contact point from the axle [m]
        ("normal", 9, _MSG, V3),             # unit normal rail -> wheel, track frame
        ("normal_force", 10, _MSG, V3),      # FN * n: normal force on the wheel, track frame [N]
        ("normal_force_magnitude", 11, _DOUBLE),  # FN [N]
        ("creepage", 12, _MSG, ".railsim.Creepage"),
        ("creep_force", 13, _MSG, ".railsim.CreepForce"),
        ("spin_moment", 14, _DOUBLE),        # Mz about n, on the wheel [N m]
        ("patch", 15, _MSG, ".railsim.ContactPatch"),
        ("penetration", 16, _DOUBLE),        # normal approach delta = max(-gap, 0) [m]
        # patch strips (non-elliptic normal models; empty for an elliptic Hertz patch). The
        # contact's normal force is the VECTOR sum of the strip forces along their own normals.
        ("strips", 17, _MSG, ".railsim.PatchStrip", _REP),
    ])
    # Active contacts of one wheel, topic /contacts/<wheelset>/<left|right>.
    _message(rs, "WheelContacts", [
        ("timestamp", 1, _MSG, TS),
        ("wheelset", 2, _STRING),            # wheelset name
        ("side", 3, _STRING),                # "left" (+y) or "right" (-y)
        ("station", 4, _DOUBLE),             # station of the track frame the vectors are in [m]
        ("contacts", 5, _MSG, ".railsim.Contact", _REP),  # only the active (penetrating) slots
    ])
    # Why the run ended, topic /run/stop (one message, written by close()).
    _message(rs, "StopReason", [
        ("timestamp", 1, _MSG, TS),          # simulated time of the last step
        ("reason", 2, _STRING),              # e.g. "completed", "derailment", "exception: ValueError"
        ("message", 3, _STRING),             # free text (exception message, details)
    ])
    return [ts, vec, quat, tf, rs]


FILES = _build_files()
_FILES_BY_NAME = {f.name: f for f in FILES}
POOL = descriptor_pool.DescriptorPool()
for _f in FILES:
    POOL.Add(_f)


def _cls(full_name: str):
    return message_factory.GetMessageClass(POOL.FindMessageTypeByName(full_name))


Timestamp = _cls("google.protobuf.Timestamp")
Vector3 = _cls("foxglove.Vector3")
Quaternion = _cls("foxglove.Quaternion")
FrameTransform = _cls("foxglove.FrameTransform")
BodyState = _cls("railsim.BodyState")
WheelLoad = _cls("railsim.WheelLoad")
WheelsetState = _cls("railsim.WheelsetState")
Creepage = _cls("railsim.Creepage")
CreepForce = _cls("railsim.CreepForce")
ContactPatch = _cls("railsim.ContactPatch")
PatchStrip = _cls("railsim.PatchStrip")
Contact = _cls("railsim.Contact")
WheelContacts = _cls("railsim.WheelContacts")
StopReason = _cls("railsim.StopReason")


def file_descriptor_set(message_class) -> bytes:
    """Serialized ``FileDescriptorSet`` of the message's file and all its dependencies."""
    fds = descriptor_pb2.FileDescriptorSet()
    seen: set[str] = set()

    def add(name: str) -> None:
        if name in seen:
            return
        seen.add(name)
        f = _FILES_BY_NAME[name]
        for dep in f.dependency:
            add(dep)
        fds.file.add().CopyFrom(f)

    add(message_class.DESCRIPTOR.file.name)
    return fds.SerializeToString()
