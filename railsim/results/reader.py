"""Read a railsim results file (MCAP) back into numpy arrays.

:func:`read_run` reads a finished file, and also one whose writer died (no
summary section) or that was cut short: it reads record by record from the
start and stops, without raising, at the first record that is incomplete or
damaged; ``RunData.truncated`` and ``RunData.note`` say where and why. Steps
are kept only when every per-step channel has them (a chunk boundary can fall
inside a step).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

import numpy as np
from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata, Schema, Statistics
from mcap.opcode import Opcode
from mcap.stream_reader import StreamReader, breakup_chunk

from railsim.contact import layout as L
from railsim.errors import RailsimInputError
from railsim.results import schema as S
from railsim.results.writer import SIDES, STORED_CONTACT_FIELDS, WHEELSET_COLUMNS

MAGIC = b"\x89MCAP0\r\n"


@dataclass
class ChannelInfo:
    """One channel of the file."""

    topic: str
    schema: str
    message_count: int
    encoding: str = "protobuf"
    id: int = 0
    metadata: dict = field(default_factory=dict)


@dataclass
class RunData:
    """The arrays of one run; step ``k`` of every array is the same output step.

    Attributes
    ----------
    t : (n,) simulated time [s]
    distance : (n,) distance along the track [m] (NaN without bodies)
    body_pose : (n, n_bodies, 7) ``[x, y, z, qw, qx, qy, qz]`` global
    body_vel : (n, n_bodies, 6) ``[vx, vy, vz, wx, wy, wz]`` global
    wheelsets : (n, n_wheelsets, 10), columns ``WHEELSET_COLUMNS``
    contacts : dict layout field name -> (n, n_wheelsets, 2, MAXC) array
        (names of :data:`railsim.contact.layout.FIELD_NAMES` for the stored
        fields; ``"active"`` is bool; NaN in inactive slots).
    metadata : the ``railsim`` metadata record (strings)
    summary : the ``summary`` record, values JSON-decoded ({} when absent)
    strips : :class:`PatchStrips`, the patch strips of the contacts (non-elliptic normal
        models; none in files without them); :meth:`patch_strips` gives one contact's
    stop_reason, stop_message : from ``/run/stop`` (None when absent)
    truncated : True when the file did not end with a valid footer
    note : where and why reading stopped ("" for a complete file)
    """

    path: str
    t: np.ndarray
    distance: np.ndarray
    body_names: list[str]
    body_pose: np.ndarray
    body_vel: np.ndarray
    wheelset_names: list[str]
    wheelsets: np.ndarray
    contacts: dict[str, np.ndarray]
    metadata: dict[str, str]
    layout: dict[str, str]
    summary: dict
    stop_reason: str | None
    stop_message: str | None
    truncated: bool
    note: str
    channels: list[ChannelInfo]
    bytes_read: int
    file_size: int
    strips: PatchStrips | None = None

    def __post_init__(self):
        if self.strips is None:
            self.strips = PatchStrips.empty(self.n_steps, len(self.wheelset_names))

    @property
    def n_steps(self) -> int:
        return int(self.t.shape[0])

    def body(self, name: str) -> int:
        """Row index of body ``name``."""
        return self.body_names.index(name)

    def wheelset(self, name: str) -> int:
        """Row index of wheelset ``name``."""
        return self.wheelset_names.index(name)

    def contact_array(self) -> np.ndarray:
        """Contacts as (n, n_wheelsets, 2, MAXC, NF) in :mod:`railsim.contact.layout` fields.

        Fields that are not stored are NaN; inactive slots have ACTIVE = 0 and NaN elsewhere.
        NSTRIP is the number of stored strips of an active contact.
        """
        n, nw = self.n_steps, len(self.wheelset_names)
        out = np.full((n, nw, 2, L.MAXC, L.NF), np.nan)
        for k in STORED_CONTACT_FIELDS:
            out[..., k] = self.contacts[L.FIELD_NAMES[k]]
        act = self.contacts[L.FIELD_NAMES[L.ACTIVE]]
        out[..., L.NSTRIP] = np.where(act, self.strips.count, np.nan)
        return out

    def strip_array(self) -> np.ndarray:
        """Strips as (n, n_wheelsets, 2, NSTRIPS_WHEEL, NSP), the simulation's layout (0 where none),
        to write the run again with :meth:`railsim.results.RunWriter.write_step`."""
        n, nw = self.n_steps, len(self.wheelset_names)
        out = np.zeros((n, nw, 2, L.NSTRIPS_WHEEL, L.NSP))
        mask = self.strips.count > 0
        rows, _ = self.strips.rows(mask)
        cnt = self.strips.count[mask]
        k, j, s, c = (np.repeat(a, cnt) for a in np.nonzero(mask))
        rank = np.arange(rows.shape[0]) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        out[k, j, s, np.asarray(L.STRIP0)[c] + rank] = rows
        return out

    def patch_strips(self, step: int, wheelset, side, slot: int) -> np.ndarray:
        """Strip rows (count, NSP) in layout ``SP_*`` columns of one contact at one step.

        ``wheelset``: name or index; ``side``: "left"/"right" or 0/1. Empty (0, NSP) for an
        inactive slot or an elliptic (Hertz) patch.
        """
        j = self.wheelset(wheelset) if isinstance(wheelset, str) else int(wheelset)
        s = SIDES.index(side) if isinstance(side, str) else int(side)
        return self.strips.of(int(step), j, s, int(slot))


@dataclass
class PatchStrips:
    """Patch strips of all contacts of a run, ragged (non-elliptic normal models).

    Attributes
    ----------
    values : (N, NSP) strip rows in :mod:`railsim.contact.layout` ``SP_*`` columns (u, width,
        half-length, x, y, z, n_y, n_z, penetration, p0, normal force, Fx, Fy); TRACK frame at
        the wheelset's station, SI. Rows are in (step, wheelset, side, slot) order, the strips
        of a contact in their stored order.
    start : (n, n_wheelsets, 2, MAXC) int64, first row of each contact's strips in ``values``
    count : (n, n_wheelsets, 2, MAXC) int64, number of strips (0: inactive, or an elliptic patch)
    """

    values: np.ndarray
    start: np.ndarray
    count: np.ndarray

    @classmethod
    def empty(cls, n: int, nw: int) -> "PatchStrips":
        shape = (n, nw, 2, L.MAXC)
        return cls(np.zeros((0, L.NSP)), np.zeros(shape, np.int64), np.zeros(shape, np.int64))

    @classmethod
    def from_ragged(cls, values: np.ndarray, start: np.ndarray, count: np.ndarray) -> "PatchStrips":
        """Put the rows in canonical (step, wheelset, side, slot) order."""
        values = np.asarray(values, np.float64).reshape(-1, L.NSP)
        start = np.asarray(start, np.int64)
        count = np.asarray(count, np.int64)
        fc = count.ravel()
        off = np.cumsum(fc) - fc
        total = int(fc.sum())
        idx = np.repeat(start.ravel() - off, fc) + np.arange(total)
        return cls(np.ascontiguousarray(values[idx]), off.reshape(count.shape), count.copy())

    @property
    def total(self) -> int:
        return int(self.values.shape[0])

    def of(self, step: int, wheelset: int, side: int, slot: int) -> np.ndarray:
        """Strip rows (count, NSP) of one contact (a view; empty for none)."""
        a = int(self.start[step, wheelset, side, slot])
        return self.values[a:a + int(self.count[step, wheelset, side, slot])]

    def rows(self, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Strips of the contacts selected by a boolean ``mask`` of ``count``'s shape.

        Returns (rows (M, NSP), contact number (M,)): the contacts in C order of ``mask``,
        numbered 0.. among the selected ones, their strips in stored order.
        """
        c = self.count[mask]
        a = self.start[mask]
        off = np.cumsum(c) - c
        idx = np.repeat(a - off, c) + np.arange(int(c.sum()))
        return self.values[idx], np.repeat(np.arange(c.shape[0]), c)


# ---------------------------------------------------------------------- scanning
@dataclass
class _Scan:
    schemas: dict = field(default_factory=dict)        # id -> Schema
    channels: dict = field(default_factory=dict)       # id -> Channel
    messages: dict = field(default_factory=dict)       # channel id -> list[(log_time, data)]
    metadata: dict = field(default_factory=dict)       # name -> dict
    statistics: Statistics | None = None
    footer: bool = False
    data_end: bool = False
    truncated: bool = False
    note: str = ""
    offset: int = 0
    size: int = 0
    chunks: int = 0


def _check_magic(path: str) -> int:
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as f:
            head = f.read(8)
    except FileNotFoundError:
        raise RailsimInputError("no such file", file=path) from None
    except IsADirectoryError:
        raise RailsimInputError("is a folder, not an MCAP file", file=path) from None
    except OSError as exc:
        raise RailsimInputError(f"cannot read ({exc.strerror or exc})", file=path) from None
    if head != MAGIC:
        if len(head) < 8 and MAGIC.startswith(head):
            raise RailsimInputError(f"not an MCAP file (only {len(head)} bytes, cut before the header)", file=path)
        raise RailsimInputError("not an MCAP file (bad magic)", file=path)
    return size


def _describe_record(f, offset: int, size: int) -> str:
    """'the CHUNK record (N bytes)' for the record starting at ``offset``."""
    try:
        f.seek(offset)
        head = f.read(9)
    except OSError:  # pragma: no cover
        return "the next record"
    if len(head) < 9:
        return f"the record header at byte {offset} ({len(head)} of 9 bytes)"
    try:
        name = Opcode(head[0]).name
    except ValueError:
        name = f"opcode 0x{head[0]:02x}"
    length = int.from_bytes(head[1:], "little")
    return f"the {name} record ({length} bytes, {max(size - offset - 9, 0)} left in the file)"


def _scan(path, *, keep_messages: bool = True) -> _Scan:
    path = str(path)
    sc = _Scan(size=_check_magic(path))
    with open(path, "rb") as f:
        reader = StreamReader(f, emit_chunks=True, record_size_limit=sc.size)
        sc.offset = 8
        current = "the header"
        try:
            for rec in reader.records:
                if isinstance(rec, Chunk):
                    current = f"chunk {sc.chunks + 1}"
                    inner = breakup_chunk(rec, validate_crc=True)
                    sc.chunks += 1
                else:
                    inner = (rec,)
                for r in inner:
                    if isinstance(r, Message):
                        if keep_messages:
                            sc.messages.setdefault(r.channel_id, []).append((r.log_time, r.data))
                        else:
                            lst = sc.messages.setdefault(r.channel_id, [0])
                            lst[0] += 1
                    elif isinstance(r, Channel):
                        sc.channels.setdefault(r.id, r)
                    elif isinstance(r, Schema):
                        sc.schemas.setdefault(r.id, r)
                    elif isinstance(r, Metadata):
                        sc.metadata[r.name] = dict(r.metadata)
                    elif isinstance(r, Statistics):
                        sc.statistics = r
                    elif isinstance(r, DataEnd):
                        sc.data_end = True
                    elif isinstance(r, Footer):
                        sc.footer = True
                sc.offset = f.tell()
                current = "the next record"
        except Exception as exc:  # noqa: BLE001 - any damage ends the readable prefix
            sc.truncated = True
            what = type(exc).__name__ + (f": {exc}" if str(exc) else "")
            if current == "the next record":
                current = _describe_record(f, sc.offset, sc.size)
            sc.note = (f"stopped at byte {sc.offset} of {sc.size}: {current} is incomplete or damaged "
                       f"({what}); read {sc.chunks} complete chunk(s)")
        else:
            if not sc.footer:  # pragma: no cover - StreamReader only ends at the footer
                sc.truncated = True
                sc.note = f"no footer after byte {sc.offset} of {sc.size}"
    if sc.truncated:
        if sc.data_end:
            sc.note += "; the data section is complete (only the summary section is cut)"
        else:
            sc.note += "; the file was not closed (writer killed or file cut)"
    return sc


def _stats_channels(sc: _Scan) -> list[ChannelInfo]:
    out = []
    for cid, ch in sorted(sc.channels.items()):
        schema = sc.schemas.get(ch.schema_id)
        if sc.statistics is not None and not sc.truncated:
            count = sc.statistics.channel_message_counts.get(cid, 0)
        else:
            lst = sc.messages.get(cid, [])
            count = lst[0] if lst and isinstance(lst[0], int) else len(lst)
        out.append(ChannelInfo(topic=ch.topic, schema=schema.name if schema else "", message_count=int(count),
                               encoding=ch.message_encoding, id=cid, metadata=dict(ch.metadata)))
    return out


def channels(path) -> list[ChannelInfo]:
    """Topic, schema name and message count of every channel (also for cut files)."""
    sc = _scan(path, keep_messages=False)
    return _stats_channels(sc)


# ---------------------------------------------------------------------- decoding
def _decode_json(d: dict) -> dict:
    out = {}
    for k, v in d.items():
        try:
            out[k] = json.loads(v)
        except (ValueError, TypeError):
            out[k] = v
    return out


def read_run(path) -> RunData:
    """Read a results file; never raises on a cut or unfinished file (see ``truncated``/``note``).

    Raises :class:`railsim.errors.RailsimInputError` when the file is missing
    or not MCAP.
    """
    path = str(path)
    sc = _scan(path)
    layout = sc.metadata.get("railsim.layout", {})

    bodies: dict[str, int] = {}      # name -> channel id
    wheelsets: dict[str, int] = {}
    contacts: dict[tuple[str, int], int] = {}
    stop_ch = None
    for cid, ch in sorted(sc.channels.items()):
        parts = ch.topic.strip("/").split("/")
        if parts[0] == "bodies" and len(parts) == 2:
            bodies[parts[1]] = cid
        elif parts[0] == "wheelsets" and len(parts) == 2:
            wheelsets[parts[1]] = cid
        elif parts[0] == "contacts" and len(parts) == 3 and parts[2] in SIDES:
            contacts[(parts[1], SIDES.index(parts[2]))] = cid
        elif ch.topic == "/run/stop":
            stop_ch = cid

    def names(key: str, found: dict) -> list[str]:
        try:
            listed = json.loads(layout[key])
        except (KeyError, ValueError):
            listed = None
        if isinstance(listed, list) and set(found) <= set(listed):
            return [str(n) for n in listed]  # also before the first chunk (channels not yet written)
        return list(found)  # channel registration order

    body_names = names("body_names", bodies)
    ws_names = names("wheelset_names", wheelsets)

    # families the run chose not to write (scenario output.channels) have no channels at all
    step_lists = [sc.messages.get(bodies.get(b), []) for b in body_names if bodies]
    step_lists += [sc.messages.get(wheelsets.get(w), []) for w in ws_names if wheelsets]
    step_lists += [sc.messages.get(contacts.get((w, s)), []) for w in ws_names for s in (0, 1) if contacts]
    counts = [len(x) for x in step_lists]
    n = min(counts) if counts else 0
    note = sc.note
    if counts and max(counts) != n:
        extra = f"dropped the partial last step ({max(counts) - n} step(s) of some channels beyond {n})"
        note = f"{note}; {extra}" if note else extra

    nb, nw = len(body_names), len(ws_names)
    ref = step_lists[0] if step_lists else []
    t = np.array([lt for lt, _ in ref[:n]], dtype=np.int64).astype(np.float64) / 1e9

    pose = np.full((n, nb, 7), np.nan)
    vel = np.full((n, nb, 6), np.nan)
    distance = np.full(n, np.nan)
    parse = S.BodyState.FromString
    for i, b in enumerate(body_names):
        for k, (_, data) in enumerate(sc.messages.get(bodies.get(b), [])[:n]):
            m = parse(data)
            p, q, v, w = m.position, m.orientation, m.velocity, m.angular_velocity
            pose[k, i] = (p.x, p.y, p.z, q.w, q.x, q.y, q.z)
            vel[k, i] = (v.x, v.y, v.z, w.x, w.y, w.z)
            if i == 0:
                distance[k] = m.distance

    ws = np.full((n, nw, len(WHEELSET_COLUMNS)), np.nan)
    parse = S.WheelsetState.FromString
    for j, w in enumerate(ws_names):
        for k, (_, data) in enumerate(sc.messages.get(wheelsets.get(w), [])[:n]):
            m = parse(data)
            le, ri = m.left, m.right
            ws[k, j] = (m.station, m.lateral_displacement, m.angle_of_attack,
                        le.lateral_force, le.vertical_force, ri.lateral_force, ri.vertical_force,
                        le.derailment_ratio, ri.derailment_ratio, m.yaw_rate)

    shape = (n, nw, 2, L.MAXC)
    con = {L.FIELD_NAMES[k]: np.full(shape, np.nan) for k in STORED_CONTACT_FIELDS if k != L.ACTIVE}
    active = np.zeros(shape, dtype=bool)
    cols = [con[L.FIELD_NAMES[k]] for k in STORED_CONTACT_FIELDS if k != L.ACTIVE]
    s_start = np.zeros(shape, np.int64)
    s_count = np.zeros(shape, np.int64)
    s_vals: list[tuple] = []
    parse = S.WheelContacts.FromString
    for j, w in enumerate(ws_names):
        for side in (0, 1):
            cid = contacts.get((w, side))
            if cid is None:
                continue
            for k, (_, data) in enumerate(sc.messages.get(cid, [])[:n]):
                for c in parse(data).contacts:
                    slot = c.slot
                    if slot >= L.MAXC:
                        continue
                    active[k, j, side, slot] = True
                    p, nn, g, f, pa = c.position, c.normal, c.creepage, c.creep_force, c.patch
                    vals = (c.y_wheel, c.y_rail, c.s_wheel, c.s_rail, p.x, p.y, p.z, c.contact_angle,
                            c.rolling_radius, nn.x, nn.y, nn.z, c.normal_force_magnitude,
                            g.xi, g.eta, g.phi, f.fx, f.fy, c.spin_moment, pa.a, pa.b, pa.p_max,
                            c.penetration)
                    for arr, v in zip(cols, vals):
                        arr[k, j, side, slot] = v
                    if c.strips:
                        s_start[k, j, side, slot] = len(s_vals)
                        s_count[k, j, side, slot] = len(c.strips)
                        for q in c.strips:
                            p, nn = q.position, q.normal
                            s_vals.append((q.u, q.width, q.half_length, p.x, p.y, p.z, nn.y, nn.z,
                                           q.penetration, q.p0, q.normal_force, q.fx, q.fy))
    con = {L.FIELD_NAMES[L.ACTIVE]: active, **con}
    strips = PatchStrips.from_ragged(np.array(s_vals, np.float64).reshape(-1, L.NSP), s_start, s_count)

    stop_reason = stop_message = None
    if stop_ch is not None and sc.messages.get(stop_ch):
        m = S.StopReason.FromString(sc.messages[stop_ch][-1][1])
        stop_reason, stop_message = m.reason, m.message

    return RunData(
        path=path, t=t, distance=distance, body_names=body_names, body_pose=pose, body_vel=vel,
        wheelset_names=ws_names, wheelsets=ws, contacts=con,
        metadata=sc.metadata.get("railsim", {}), layout=layout,
        summary=_decode_json(sc.metadata.get("summary", {})),
        stop_reason=stop_reason, stop_message=stop_message,
        truncated=sc.truncated, note=note, channels=_stats_channels(sc),
        bytes_read=sc.offset, file_size=sc.size, strips=strips,
    )


__all__ = ["ChannelInfo", "PatchStrips", "RunData", "channels", "read_run"]
