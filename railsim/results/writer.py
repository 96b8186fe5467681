"""Streaming MCAP writer of a simulation run (protobuf messages, log time = simulated time).

Channels (schemas in :mod:`railsim.results.schema`):

=====================================  ==========================  ==================
topic                                  schema                      messages
=====================================  ==========================  ==================
``/bodies/<body>``                     ``railsim.BodyState``       one per step
``/tf``                                ``foxglove.FrameTransform`` one per body per step
``/wheelsets/<wheelset>``              ``railsim.WheelsetState``   one per step
``/contacts/<wheelset>/<left|right>``  ``railsim.WheelContacts``   one per step
``/run/stop``                          ``railsim.StopReason``      one, from close()
=====================================  ==========================  ==================

Encoding: the messages are protobuf (the schemas written into the file), encoded with a fixed
layout in which every field is present (:class:`_Fixed`; explicit zeros parse like the omitted
fields of ``SerializeToString``): one numpy gather per message kind and step instead of a
protobuf object per message, 0.37 against 0.65 ms per step for 7 bodies and 2 wheelsets
(``tests/results/test_mcap.py::test_write_speed``; the messages decode to the field-by-field
protobuf ones, ``test_messages_equal_protobuf_built_ones``).

Patch strips of the non-elliptic normal models (layout ``SP_*`` rows, argument ``strips``
of :meth:`RunWriter.write_step`) go into ``Contact.strips`` of their contact.

Metadata records: ``railsim`` (the caller's ``metadata``, written at start),
``railsim.layout`` (body and wheelset names, schema version), ``summary``
(written by :meth:`RunWriter.close`, values JSON-encoded).

Streaming: messages collect in a chunk of about ``chunk_size`` bytes; a full
chunk is compressed and written straight to the file (no user-space buffer
behind it), so a process killed mid-run leaves a file that
:func:`railsim.results.reader.read_run` reads up to the last complete chunk.
"""

from __future__ import annotations

import json
import os
import struct
from typing import Any

import numpy as np
from mcap.writer import CompressionType, Writer

from railsim.contact import layout as L
from railsim.results import schema as S

SIDES = ("left", "right")
#: channel families a run can write (scenario ``output.channels``)
CHANNEL_FAMILIES = ("bodies", "tf", "wheelsets", "contacts")
WHEELSET_COLUMNS = ("station", "lateral_displacement", "angle_of_attack", "Y_left", "Q_left",
                    "Y_right", "Q_right", "YQ_left", "YQ_right", "yaw_rate")
#: Layout fields (railsim.contact.layout) stored per contact; the others are not written.
STORED_CONTACT_FIELDS = (L.ACTIVE, L.Y_W, L.Y_R, L.S_W, L.S_R, L.X, L.Y, L.Z, L.GAMMA, L.R_ROLL,
                         L.NX, L.NY, L.NZ, L.FN, L.XI, L.ETA, L.PHI, L.FX, L.FY, L.MZ,
                         L.A, L.B, L.PMAX, L.DELTA)


# ---- PatchStrip wire format -----------------------------------------------------------------
# Strips are many (up to MAXC * MAXSTRIP per wheel and step), so they are not built as protobuf
# objects: each strip is one fixed 124-byte record, the ``Contact.strips`` (field 17) entry of a
# ``railsim.PatchStrip`` with every field written (explicit zeros are valid protobuf), filled
# from the strip rows with one numpy gather. Layout (tag bytes, then little-endian doubles):
#   8a 01 79                     Contact field 17, length-delimited, 121 bytes
#   09 u  11 width  19 half_length
#   22 1b [09 x  11 y  19 z]     position (Vector3, 27 bytes)
#   2a 12 [11 y  19 z]           normal (Vector3 without x, 18 bytes)
#   31 penetration  39 p0  41 normal_force  49 fx  51 fy
def _strip_template() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    tmpl = bytearray()
    cols = []  # (byte offset of the double, SP column)

    def dbl(tag: int, col: int) -> None:
        tmpl.append(tag)
        cols.append((len(tmpl), col))
        tmpl.extend(bytes(8))

    tmpl += b"\x8a\x01\x79"
    dbl(0x09, L.SP_U)
    dbl(0x11, L.SP_W)
    dbl(0x19, L.SP_XL)
    tmpl += b"\x22\x1b"
    dbl(0x09, L.SP_XC)
    dbl(0x11, L.SP_PY)
    dbl(0x19, L.SP_PZ)
    tmpl += b"\x2a\x12"
    dbl(0x11, L.SP_NY)
    dbl(0x19, L.SP_NZ)
    dbl(0x31, L.SP_DELTA)
    dbl(0x39, L.SP_P0)
    dbl(0x41, L.SP_FN)
    dbl(0x49, L.SP_FX)
    dbl(0x51, L.SP_FY)
    assert len(tmpl) == 124 and tmpl[2] == len(tmpl) - 3
    order = [c for _, c in cols]
    byte_idx = np.concatenate([np.arange(o, o + 8) for o, _ in cols])
    return np.frombuffer(bytes(tmpl), np.uint8), np.array(order, np.int64), byte_idx


_STRIP_TMPL, _STRIP_COLS, _STRIP_BYTES = _strip_template()
_STRIP0 = np.asarray(L.STRIP0, dtype=np.int64)
STRIP_RECORD_BYTES = _STRIP_TMPL.shape[0]


def encode_strips(rows: np.ndarray) -> bytes:
    """``Contact.strips`` entries (field 17) of strip rows (n, NSP) in layout ``SP_*`` columns."""
    n = rows.shape[0]
    out = np.empty((n, STRIP_RECORD_BYTES), np.uint8)
    out[:] = _STRIP_TMPL
    vals = np.ascontiguousarray(rows[:, _STRIP_COLS], dtype="<f8")
    out[:, _STRIP_BYTES] = vals.view(np.uint8).reshape(n, -1)
    return out.tobytes()


def _varint(v: int) -> bytes:
    if v < 0x80:
        return bytes((v,))
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


class _Fixed:
    """Fixed-layout protobuf encoding of a message whose fields are doubles and nested messages.

    Every field is written (explicit zeros are valid protobuf and parse like omitted ones), so
    the encoded size is constant and a whole array of messages is filled with one numpy gather,
    as the strips above. :meth:`dbl` adds a double field read from column ``col`` of the
    values given to :meth:`encode`; :meth:`byte` a one-byte varint field (values 0-127) filled
    by the caller at :attr:`byte_offsets`; :meth:`msg` a nested fixed message.
    """

    def __init__(self) -> None:
        self.tmpl = bytearray()
        self.cols: list[tuple[int, int]] = []  # (byte offset of the double, value column)
        self.byte_offsets: list[int] = []

    def dbl(self, field: int, col: int) -> "_Fixed":
        self.tmpl += _varint(field << 3 | 1)
        self.cols.append((len(self.tmpl), col))
        self.tmpl += bytes(8)
        return self

    def byte(self, field: int) -> "_Fixed":
        self.tmpl += _varint(field << 3)
        self.byte_offsets.append(len(self.tmpl))
        self.tmpl += b"\x00"
        return self

    def msg(self, field: int, sub: "_Fixed") -> "_Fixed":
        self.tmpl += _varint(field << 3 | 2) + _varint(len(sub.tmpl))
        off = len(self.tmpl)
        self.tmpl += sub.tmpl
        self.cols += [(o + off, c) for o, c in sub.cols]
        self.byte_offsets += [o + off for o in sub.byte_offsets]
        return self

    def vec(self, field: int, *cols: int) -> "_Fixed":
        """A ``foxglove.Vector3`` (3 columns) or ``foxglove.Quaternion`` (x, y, z, w: 4 columns)."""
        sub = _Fixed()
        for i, c in enumerate(cols):
            sub.dbl(i + 1, c)
        return self.msg(field, sub)

    def compile(self) -> "_Fixed":
        self.size = len(self.tmpl)
        self._tmpl = np.frombuffer(bytes(self.tmpl), np.uint8)
        self._order = np.array([c for _, c in self.cols], np.int64)
        self._bytes = np.concatenate([np.arange(o, o + 8) for o, _ in self.cols])
        return self

    def encode(self, values: np.ndarray) -> np.ndarray:
        """(n, size) uint8 records of the rows of ``values`` (n, columns)."""
        n = values.shape[0]
        out = np.empty((n, self.size), np.uint8)
        out[:] = self._tmpl
        vals = np.ascontiguousarray(values[:, self._order], dtype="<f8")
        out[:, self._bytes] = vals.view(np.uint8).reshape(n, -1)
        return out


def _string_field(field: int, text: str) -> bytes:
    b = text.encode()
    return _varint(field << 3 | 2) + _varint(len(b)) + b


def _timestamp_field(ns: int) -> bytes:
    """Field 1, a ``google.protobuf.Timestamp`` of ``ns`` nanoseconds (every message's ``timestamp``)."""
    sec, nanos = divmod(ns, 1_000_000_000)
    inner = b"\x08" + _varint(sec) + b"\x10" + _varint(nanos)
    return b"\x0a" + _varint(len(inner)) + inner


# BodyState after its timestamp and name: value columns [x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy, wz, distance]
_BODY = (_Fixed().vec(3, 0, 1, 2).vec(4, 4, 5, 6, 3).vec(5, 7, 8, 9).vec(6, 10, 11, 12).dbl(7, 13)).compile()
# FrameTransform after timestamp and frame ids: the same columns
_TF = (_Fixed().vec(4, 0, 1, 2).vec(5, 4, 5, 6, 3)).compile()
# WheelsetState after timestamp and name: value columns WHEELSET_COLUMNS
_WS = (_Fixed().dbl(3, 0).dbl(4, 1).dbl(5, 2)
       .msg(6, _Fixed().dbl(1, 3).dbl(2, 4).dbl(3, 7)).msg(7, _Fixed().dbl(1, 5).dbl(2, 6).dbl(3, 8))
       .dbl(8, 9)).compile()
# Contact without its strips: value columns the layout fields, then FN * (NX, NY, NZ) at NF, NF+1, NF+2
_CONTACT = (_Fixed().byte(1).dbl(2, L.Y_W).dbl(3, L.Y_R).dbl(4, L.S_W).dbl(5, L.S_R).vec(6, L.X, L.Y, L.Z)
            .dbl(7, L.GAMMA).dbl(8, L.R_ROLL).vec(9, L.NX, L.NY, L.NZ).vec(10, L.NF, L.NF + 1, L.NF + 2)
            .dbl(11, L.FN).msg(12, _Fixed().dbl(1, L.XI).dbl(2, L.ETA).dbl(3, L.PHI))
            .msg(13, _Fixed().dbl(1, L.FX).dbl(2, L.FY)).dbl(14, L.MZ)
            .msg(15, _Fixed().dbl(1, L.A).dbl(2, L.B).dbl(3, L.PMAX)).dbl(16, L.DELTA)).compile()
assert L.MAXC < 128 and len(_CONTACT.byte_offsets) == 1


def _library() -> str:
    try:
        from railsim import __version__
    except Exception:  # pragma: no cover
        __version__ = "?"
    return f"railsim {__version__} (mcap python)"


class _DirectFile:
    """File wrapper for the mcap Writer: every write goes straight to the OS.

    The mcap Writer only writes whole records (a finished chunk, its message
    indexes, metadata), so unbuffered writes are few and cheap, and nothing
    complete is left in a Python buffer when the process dies.
    """

    def __init__(self, path):
        self._f = open(path, "wb", buffering=0)

    def write(self, data) -> int:
        view = memoryview(data)
        while view:
            n = self._f.write(view)
            view = view[n:]
        return len(data)

    def tell(self) -> int:
        return self._f.tell()

    def flush(self) -> None:
        pass

    def close(self) -> None:
        self._f.close()


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def _ns(t: float) -> int:
    t = float(t)
    if not (t >= 0.0 and t < 1.8e10):
        raise ValueError(f"simulated time t = {t!r} s cannot be an MCAP log time (need 0 <= t < 1.8e10 s)")
    return int(round(t * 1e9))


def _stamp(msg_ts, ns: int) -> None:
    msg_ts.seconds, msg_ts.nanos = divmod(ns, 1_000_000_000)


class RunWriter:
    """Write the results of one run to an MCAP file as the run goes.

    Parameters
    ----------
    path : str or Path
        The ``.mcap`` file (overwritten).
    metadata : dict[str, str]
        Run description (scenario YAML text, versions, git revision ...),
        written at once as the metadata record ``railsim``.
    body_names, wheelset_names : list[str]
        Names in the row order of ``body_pose`` and ``wheelsets`` in
        :meth:`write_step`; they name the topics and the ``/tf`` frames.
    chunk_size : int
        Uncompressed chunk size [bytes]; a chunk is written when it fills.
    compression : "zstd", "lz4" or "none"
    partial : bool
        Write to ``path + ".partial"`` and rename it to ``path`` when closed (an existing file
        at ``path`` stays until then; a killed process leaves the ``.partial`` file, readable up
        to its last complete chunk).
    """

    def __init__(self, path, *, metadata: dict[str, str], body_names: list[str],
                 wheelset_names: list[str], chunk_size: int = 256 * 1024,
                 compression: str = "zstd", channels=CHANNEL_FAMILIES, partial: bool = False):
        self.final_path = str(path)
        self.path = self.final_path + ".partial" if partial else self.final_path
        self.channels = set(channels)
        unknown = self.channels - set(CHANNEL_FAMILIES)
        if unknown:
            raise ValueError(f"unknown channel families {sorted(unknown)} (known: {', '.join(CHANNEL_FAMILIES)})")
        self.body_names = [str(n) for n in body_names]
        self.wheelset_names = [str(n) for n in wheelset_names]
        for kind, names in (("body", self.body_names), ("wheelset", self.wheelset_names)):
            if len(set(names)) != len(names):
                raise ValueError(f"duplicate {kind} names: {names}")
            for n in names:
                if not n or "/" in n or n.strip() != n:
                    raise ValueError(f"bad {kind} name {n!r} (non-empty, no '/', no surrounding spaces)")
        #: summary used when the context manager closes the file (update it as the run goes)
        self.summary: dict[str, Any] = {}
        self.n_steps = 0
        self.closed = False
        self._last_ns = 0
        # first strip row, in the strips of a step seen as (-1, NSP), of each contact row
        # r = (2 j + side) MAXC + slot (write_step)
        r = np.arange(2 * len(self.wheelset_names) * L.MAXC)
        self._strip_first = r // L.MAXC * L.NSTRIPS_WHEEL + _STRIP0[r % L.MAXC]
        comp = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE, "": CompressionType.NONE}[compression]
        self._file = _DirectFile(self.path)
        try:
            self._w = Writer(self._file, chunk_size=int(chunk_size), compression=comp)
            self._w.start(profile="", library=_library())
            self._w.add_metadata("railsim", {str(k): str(v) for k, v in metadata.items()})
            self._w.add_metadata("railsim.layout", {
                "schema_version": S.SCHEMA_VERSION,
                "body_names": json.dumps(self.body_names),
                "wheelset_names": json.dumps(self.wheelset_names),
                "wheelset_columns": json.dumps(WHEELSET_COLUMNS),
                "contact_slots": str(L.MAXC),
                "channels": json.dumps(sorted(self.channels)),
            })
            self._setup_channels()
        except BaseException:
            self._file.close()
            raise

    # ------------------------------------------------------------------ set-up
    def _schema(self, cls) -> int:
        name = cls.DESCRIPTOR.full_name
        if name not in self._schemas:
            self._schemas[name] = self._w.register_schema(
                name=name, encoding="protobuf", data=S.file_descriptor_set(cls))
        return self._schemas[name]

    def _channel(self, topic: str, cls, **meta) -> int:
        return self._w.register_channel(topic=topic, message_encoding="protobuf",
                                        schema_id=self._schema(cls),
                                        metadata={k: str(v) for k, v in meta.items()})

    def _setup_channels(self) -> None:
        self._schemas: dict[str, int] = {}
        self._body_ch = []
        #: constant fields of each message after its timestamp (names, frame ids)
        self._body_head = []
        self._tf_head = []
        sel = self.channels
        self._tf_ch = self._channel("/tf", S.FrameTransform) if "tf" in sel else None
        for i, name in enumerate(self.body_names):
            if "bodies" in sel:
                self._body_ch.append(self._channel(f"/bodies/{name}", S.BodyState, body=name, index=i))
            self._body_head.append(_string_field(2, name))
            self._tf_head.append(_string_field(2, "world") + _string_field(3, name))
        self._ws_ch = []
        self._ws_head = []
        self._ct_ch = []
        self._ct_head = []
        for i, name in enumerate(self.wheelset_names):
            if "wheelsets" in sel:
                self._ws_ch.append(self._channel(f"/wheelsets/{name}", S.WheelsetState, wheelset=name, index=i))
            self._ws_head.append(_string_field(2, name))
            self._ct_head.append(tuple(_string_field(2, name) + _string_field(3, side) for side in SIDES))
            if "contacts" in sel:
                self._ct_ch.append(tuple(
                    self._channel(f"/contacts/{name}/{side}", S.WheelContacts, wheelset=name, index=i,
                                  side=side) for side in SIDES))
        self._stop_ch = self._channel("/run/stop", S.StopReason)

    # ------------------------------------------------------------------ steps
    def write_step(self, t: float, distance: float, body_pose, body_vel, contacts, wheelsets,
                   strips=None) -> None:
        """Log one output step (see the module docstring for the channels).

        ``body_pose`` (n_bodies, 7) ``[x, y, z, qw, qx, qy, qz]`` global;
        ``body_vel`` (n_bodies, 6) ``[vx, vy, vz, wx, wy, wz]`` global;
        ``contacts`` (n_wheelsets, 2, MAXC, NF) in :mod:`railsim.contact.layout`;
        ``wheelsets`` (n_wheelsets, 10) columns :data:`WHEELSET_COLUMNS`;
        ``strips`` (n_wheelsets, 2, NSTRIPS_WHEEL, NSP) patch strips (layout ``SP_*``) or None
        (no strips written): the ``n = contacts[..., NSTRIP]`` strips of an ACTIVE slot ``c``
        (rows ``STRIP0[c] .. STRIP0[c] + n - 1``) go to its ``Contact.strips``.
        """
        if self.closed:
            raise RuntimeError(f"{self.path}: write_step() after close()")
        nb, nw = len(self.body_names), len(self.wheelset_names)
        pose = np.asarray(body_pose, dtype=np.float64)
        vel = np.asarray(body_vel, dtype=np.float64)
        con = np.asarray(contacts, dtype=np.float64)
        ws = np.asarray(wheelsets, dtype=np.float64)
        if pose.shape != (nb, 7) or vel.shape != (nb, 6):
            raise ValueError(f"body_pose/body_vel shapes {pose.shape}/{vel.shape}, expected ({nb}, 7)/({nb}, 6)")
        if con.shape != (nw, 2, L.MAXC, L.NF) or ws.shape != (nw, 10):
            raise ValueError(f"contacts/wheelsets shapes {con.shape}/{ws.shape}, "
                             f"expected ({nw}, 2, {L.MAXC}, {L.NF})/({nw}, 10)")
        if strips is not None:
            strips = np.asarray(strips, dtype=np.float64)
            if strips.shape != (nw, 2, L.NSTRIPS_WHEEL, L.NSP):
                raise ValueError(f"strips shape {strips.shape}, expected ({nw}, 2, {L.NSTRIPS_WHEEL}, {L.NSP})")
        ns = _ns(t)
        seq = self.n_steps & 0xFFFFFFFF
        add = self._w.add_message
        ts = _timestamp_field(ns)
        bv = np.empty((nb, 14))
        bv[:, :7] = pose
        bv[:, 7:13] = vel
        bv[:, 13] = float(distance)
        if self._body_ch:
            rec = _BODY.encode(bv).tobytes()
            n = _BODY.size
            for i in range(nb):
                add(self._body_ch[i], ns, ts + self._body_head[i] + rec[i * n:(i + 1) * n], ns, seq)
        if self._tf_ch is not None:
            rec = _TF.encode(bv).tobytes()
            n = _TF.size
            for i in range(nb):
                add(self._tf_ch, ns, ts + self._tf_head[i] + rec[i * n:(i + 1) * n], ns, seq)
        if self._ws_ch:
            rec = _WS.encode(ws).tobytes()
            n = _WS.size
            for j in range(nw):
                add(self._ws_ch[j], ns, ts + self._ws_head[j] + rec[j * n:(j + 1) * n], ns, seq)
        if not self._ct_ch:
            self.n_steps += 1
            self._last_ns = ns
            return
        rows = con.reshape(-1, L.NF)
        cv = np.empty((rows.shape[0], L.NF + 3))
        cv[:, :L.NF] = rows
        cv[:, L.NF:] = rows[:, L.NX:L.NZ + 1] * rows[:, L.FN:L.FN + 1]
        crec = _CONTACT.encode(cv)
        crec[:, _CONTACT.byte_offsets[0]] = np.arange(rows.shape[0]) % L.MAXC  # slot
        crec = crec.tobytes()
        n = _CONTACT.size
        act = rows[:, L.ACTIVE] > 0.5
        active = act.tolist()
        stations = ws[:, 0].tolist()
        if strips is not None:
            # the strips of every active contact (its first n = NSTRIP rows from STRIP0[slot];
            # NaN: none) encoded in one gather, then cut per contact: one call per step, not per
            # contact
            cnt = np.minimum(np.maximum(np.where(act, rows[:, L.NSTRIP], 0.0), 0.0), float(L.MAXSTRIP))
            cnt = np.where(cnt == cnt, cnt, 0.0).astype(np.int64)  # NaN: none
            end = np.cumsum(cnt)
            idx = np.repeat(self._strip_first - (end - cnt), cnt) + np.arange(int(end[-1]))
            blob = encode_strips(strips.reshape(-1, L.NSP)[idx]) if idx.size else b""
            bend = (end * STRIP_RECORD_BYTES).tolist()
            bcnt = cnt.tolist()
        for j in range(nw):
            for side in (0, 1):
                parts = [ts, self._ct_head[j][side], b"\x21", struct.pack("<d", stations[j])]
                for k in range(L.MAXC):
                    r = (j * 2 + side) * L.MAXC + k
                    if not active[r]:
                        continue
                    body = crec[r * n:(r + 1) * n]
                    if strips is not None and bcnt[r]:
                        body += blob[bend[r] - bcnt[r] * STRIP_RECORD_BYTES:bend[r]]
                    parts += (b"\x2a", _varint(len(body)), body)
                add(self._ct_ch[j][side], ns, b"".join(parts), ns, seq)
        self.n_steps += 1
        self._last_ns = ns

    # ------------------------------------------------------------------ end
    def flush(self) -> None:
        """Write the chunk being filled, so that a reader of the file sees every step so far."""
        if not self.closed and hasattr(self._w, "flush"):
            self._w.flush()

    def close(self, stop_reason: str, summary: dict | None = None, message: str = "") -> None:
        """Write the stop record (``/run/stop``) and the ``summary`` metadata, finish the file.

        ``summary`` values are JSON-encoded (numpy scalars/arrays allowed).
        Calling it again does nothing.
        """
        if self.closed:
            return
        self.closed = True
        try:
            m = S.StopReason(reason=str(stop_reason), message=str(message))
            _stamp(m.timestamp, self._last_ns)
            self._w.add_message(self._stop_ch, self._last_ns, m.SerializeToString(), self._last_ns,
                                self.n_steps & 0xFFFFFFFF)
            if hasattr(self._w, "flush"):
                self._w.flush()  # the last chunk (with the stop record) before the summary
            summ = dict(self.summary if summary is None else summary)
            summ.setdefault("steps", self.n_steps)
            self._w.add_metadata("summary", {
                str(k): json.dumps(v, default=_json_default, allow_nan=True) for k, v in summ.items()})
            self._w.finish()
        finally:
            self._file.close()
        if self.path != self.final_path:  # finished: the file takes its name
            os.replace(self.path, self.final_path)
            self.path = self.final_path

    def __enter__(self) -> "RunWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if not self.closed:
            if exc_type is None:
                self.close("completed", self.summary)
            elif issubclass(exc_type, KeyboardInterrupt):
                self.close("interrupted", self.summary, message="KeyboardInterrupt")
            else:
                self.close(f"exception: {exc_type.__name__}", self.summary, message=str(exc))
        return False


__all__ = ["RunWriter", "SIDES", "WHEELSET_COLUMNS", "STORED_CONTACT_FIELDS", "encode_strips"]
