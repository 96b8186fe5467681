"""Build a Rerun recording from a railsim results file (``railsim replay``).

:func:`replay` reads a run (MCAP written by ``railsim run``) and logs it to
Rerun in columns (``send_columns``, no per-frame Python loop), with a
blueprint that opens with the 3D view beside the plots.

Entity paths
============

==========================================  =========================================================
``/world/track/left_rail``, ``right_rail``  rail meshes swept along the alignment from the rail
                                            profile (head from the profile, schematic web and foot),
                                            with cant and inclination (static)
``/world/track/centre_line``                track centre line (static line strip)
``/world/track/sleepers``                   sleepers (static boxes; tracks up to 5 km)
``/world/bodies/<body>``                    ``Transform3D`` over time (global pose of the body)
``/world/bodies/<body>/geometry``           static: box (carbody, bogie frames, axleboxes) or
                                            wheelset mesh (revolution of the wheel profile, axle)
``/world/contacts/<ws>/<side>/points``      contact points (``Points3D``), global
``/world/contacts/<ws>/<side>/normal_force``  normal force on the wheel (``Arrows3D``)
``/world/contacts/<ws>/<side>/creep_force``   creep force on the wheel (``Arrows3D``)
``/world/contacts/<ws>/<side>/patch``       contact ellipses (flat ``Ellipsoids3D``, semi-axes a, b) of
                                            the elliptic (Hertz) patches
``/world/contacts/<ws>/<side>/patch_surface``  strip patches (non-elliptic normal models) at their true
                                            shape: ``Mesh3D`` over the strips (x = XC -/+ XL), vertex
                                            colour = pressure (strip peak on its centre line, scale
                                            :func:`pressure_scale`); drawn
                                            0.15 mm above the undeformed rail surface (along the
                                            strip normals), not on the mid-surface inside the rail
``/world/contacts/<ws>/<side>/patch_outline``  their outlines (``LineStrips3D``, one per contact)
``/plots/<ws>/lateral_displacement``        [mm]
``/plots/<ws>/angle_of_attack``             [mrad]
``/plots/<ws>/<side>/YQ``                   Y/Q [-]
``/plots/<ws>/<side>/Q``                    vertical wheel force Q [kN]
``/plots/<ws>/<side>/Y``                    lateral wheel force Y [kN]
``/plots/<ws>/<side>/xi``, ``eta``          creepages [-] of the contact with the largest normal force
``/plots/<ws>/<side>/phi``                  spin creepage [1/m] of that contact
``/run/info``                               static text: scenario, stop reason, summary, truncation
==========================================  =========================================================

Timelines: ``sim_time`` (duration, simulated seconds) and ``distance_mm``
(sequence: distance run along the track in integer millimetres; Rerun 0.41
has no floating-point timeline).

Reading: complete files written by :class:`railsim.results.RunWriter` are read
by a vectorised decoder here (numba, about 20x faster than
:func:`railsim.results.read_run`); any file it does not recognise as complete
(cut, damaged, no footer, unknown compression) goes through ``read_run``,
which reads what is readable and says where it stopped. The decoder's field
numbers are typed by hand from :mod:`railsim.results.schema`; fields it does not
know (a later schema) are skipped by wire type, so it gives the same
:class:`railsim.results.RunData` as ``read_run`` (patch strips included).

``rerun`` is imported only inside functions, so importing this module (and
the rest of the CLI) stays quick.
"""

from __future__ import annotations

import json
import os
import struct
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.errors import RailsimInputError

# ============================================================================ fast reader
_OP_HEADER, _OP_FOOTER, _OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
_OP_METADATA, _OP_DATA_END = 0x0C, 0x0F
_MAGIC = b"\x89MCAP0\r\n"
_NCF = 23  # stored contact fields without ACTIVE (order of railsim.results.reader)


class _NotFast(Exception):
    """The fast path does not handle this file; use read_run."""


@njit(cache=True)
def _walk_chunk(buf, opcodes, starts, lengths):
    """Record opcodes, content starts and lengths of an uncompressed chunk; returns the count (-1: bad)."""
    p = 0
    n = 0
    size = buf.shape[0]
    while p < size:
        if p + 9 > size or n >= opcodes.shape[0]:
            return -1
        op = buf[p]
        ln = 0
        for k in range(8):
            ln |= np.int64(buf[p + 1 + k]) << (8 * k)
        if ln < 0 or p + 9 + ln > size:
            return -1
        opcodes[n] = op
        starts[n] = p + 9
        lengths[n] = ln
        n += 1
        p += 9 + ln
    return n


@njit(cache=True)
def _varint(buf, p):
    v = np.int64(0)
    shift = 0
    while True:
        b = buf[p]
        p += 1
        v |= np.int64(b & 0x7F) << shift
        if b < 0x80:
            return v, p
        shift += 7


@njit(cache=True)
def _f64(buf, p):
    return buf[p:p + 8].view(np.float64)[0]


@njit(cache=True)
def _skip(buf, p, wt):
    if wt == 0:
        _, p = _varint(buf, p)
        return p
    if wt == 1:
        return p + 8
    if wt == 2:
        ln, p = _varint(buf, p)
        return p + ln
    if wt == 5:
        return p + 4
    return -1


@njit(cache=True)
def _doubles(buf, p, end, out, cols):
    """Flat message of doubles (Vector3, Quaternion, WheelLoad, ...): field f -> out[cols[f]]."""
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if wt == 1 and f < cols.shape[0] and cols[f] >= 0:
            out[cols[f]] = _f64(buf, p)
            p += 8
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


# column maps (index = field number, value = output column, -1 ignored)
_V3_POS = np.array([-1, 0, 1, 2], np.int64)            # x, y, z -> pose 0..2
_Q_POSE = np.array([-1, 4, 5, 6, 3], np.int64)         # x, y, z, w -> pose qx, qy, qz, qw
_V3_VEL = np.array([-1, 7, 8, 9], np.int64)
_V3_OMG = np.array([-1, 10, 11, 12], np.int64)
_WL_LEFT = np.array([-1, 3, 4, 7], np.int64)           # Y, Q, Y/Q -> wheelset columns
_WL_RIGHT = np.array([-1, 5, 6, 8], np.int64)
# Contact: output columns (reader order) y_wheel 0, y_rail 1, s_wheel 2, s_rail 3, x 4, y 5, z 6,
# gamma 7, r_roll 8, n_x 9, n_y 10, n_z 11, FN 12, xi 13, eta 14, phi 15, Fx 16, Fy 17, Mz 18,
# a 19, b 20, p_max 21, penetration 22
_C_TOP = np.array([-1, -1, 0, 1, 2, 3, -1, 7, 8, -1, -1, 12, -1, -1, 18, -1, 22], np.int64)
_C_POS = np.array([-1, 4, 5, 6], np.int64)
_C_NRM = np.array([-1, 9, 10, 11], np.int64)
_C_CRP = np.array([-1, 13, 14, 15], np.int64)
_C_FRC = np.array([-1, 16, 17], np.int64)
_C_PAT = np.array([-1, 19, 20, 21], np.int64)
# PatchStrip (Contact field 17) -> strip row in layout SP_* columns
_S_TOP = np.array([-1, L.SP_U, L.SP_W, L.SP_XL, -1, -1, L.SP_DELTA, L.SP_P0, L.SP_FN, L.SP_FX, L.SP_FY], np.int64)
_S_POS = np.array([-1, L.SP_XC, L.SP_PY, L.SP_PZ], np.int64)
_S_NRM = np.array([-1, -1, L.SP_NY, L.SP_NZ], np.int64)
_F_STRIPS = 17  # Contact.strips


@njit(cache=True)
def _body(buf, p, end, row):
    """BodyState -> row [x y z qw qx qy qz vx vy vz wx wy wz distance]."""
    row[:] = 0.0
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if wt == 2 and 3 <= f <= 6:
            ln, p = _varint(buf, p)
            if f == 3:
                ok = _doubles(buf, p, p + ln, row, _V3_POS)
            elif f == 4:
                ok = _doubles(buf, p, p + ln, row, _Q_POSE)
            elif f == 5:
                ok = _doubles(buf, p, p + ln, row, _V3_VEL)
            else:
                ok = _doubles(buf, p, p + ln, row, _V3_OMG)
            if not ok:
                return False
            p += ln
        elif wt == 1 and f == 7:
            row[13] = _f64(buf, p)
            p += 8
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _wheelset(buf, p, end, row):
    """WheelsetState -> row in WHEELSET_COLUMNS order."""
    row[:] = 0.0
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if wt == 1 and (3 <= f <= 5 or f == 8):
            row[9 if f == 8 else f - 3] = _f64(buf, p)
            p += 8
        elif wt == 2 and (f == 6 or f == 7):
            ln, p = _varint(buf, p)
            if not _doubles(buf, p, p + ln, row, _WL_LEFT if f == 6 else _WL_RIGHT):
                return False
            p += ln
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _strip(buf, p, end, row):
    """PatchStrip -> row (NSP, layout SP_* columns; fields not present are 0)."""
    row[:] = 0.0
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if wt == 1 and f < _S_TOP.shape[0] and _S_TOP[f] >= 0:
            row[_S_TOP[f]] = _f64(buf, p)
            p += 8
        elif wt == 2 and (f == 4 or f == 5):
            ln, p = _varint(buf, p)
            if not _doubles(buf, p, p + ln, row, _S_POS if f == 4 else _S_NRM):
                return False
            p += ln
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _contact(buf, p, end, tmp, svals, scur):
    """Contact -> tmp (23 fields), its strips -> svals[scur[0]:] (scur advanced); the slot (-1: bad)."""
    tmp[:] = 0.0
    slot = 0
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if f == 1 and wt == 0:
            slot, p = _varint(buf, p)
        elif f == _F_STRIPS and wt == 2:
            ln, p = _varint(buf, p)
            if scur[0] >= svals.shape[0] or not _strip(buf, p, p + ln, svals[scur[0]]):
                return -1
            scur[0] += 1
            p += ln
        elif wt == 1 and f < _C_TOP.shape[0] and _C_TOP[f] >= 0:
            tmp[_C_TOP[f]] = _f64(buf, p)
            p += 8
        elif wt == 2 and (f == 6 or f == 9 or f == 12 or f == 13 or f == 15):
            ln, p = _varint(buf, p)
            if f == 6:
                m = _C_POS
            elif f == 9:
                m = _C_NRM
            elif f == 12:
                m = _C_CRP
            elif f == 13:
                m = _C_FRC
            else:
                m = _C_PAT
            if not _doubles(buf, p, p + ln, tmp, m):
                return -1
            p += ln
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return -1
    if p != end:
        return -1
    return slot


@njit(cache=True)
def _contacts(buf, p, end, cons, acts, c, i, tmp, svals, sstart, scount, scur):
    """WheelContacts -> cons[:, c, i, slot] (fields first; prefilled NaN), acts[c, i, slot];
    strips -> svals rows sstart[c, i, slot] .. + scount[c, i, slot]."""
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if f == 5 and wt == 2:
            ln, p = _varint(buf, p)
            s0 = scur[0]
            slot = _contact(buf, p, p + ln, tmp, svals, scur)
            if slot < 0:
                return False
            if slot < acts.shape[2]:
                cons[:, c, i, slot] = tmp
                acts[c, i, slot] = True
                sstart[c, i, slot] = s0
                scount[c, i, slot] = scur[0] - s0
            else:
                scur[0] = s0
            p += ln
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _count_strips(buf, opcodes, starts, lengths, n, kind):
    """Number of Contact.strips entries in the contact messages (kind 3) of a chunk (-1: bad)."""
    total = 0
    for r in range(n):
        if opcodes[r] != 0x05 or lengths[r] < 22:
            continue
        p = starts[r]
        cid = np.int64(buf[p]) | (np.int64(buf[p + 1]) << 8)
        if cid >= kind.shape[0] or kind[cid] != 3:
            continue
        p += 22
        end = starts[r] + lengths[r]
        while p < end:
            tag, p = _varint(buf, p)
            if tag == (5 << 3 | 2):
                ln, p = _varint(buf, p)
                q = p
                e = p + ln
                while q < e:
                    t2, q = _varint(buf, q)
                    if t2 == (_F_STRIPS << 3 | 2):
                        total += 1
                    q = _skip(buf, q, t2 & 7)
                    if q < 0:
                        return -1
                if q != e:
                    return -1
                p = e
            else:
                p = _skip(buf, p, tag & 7)
                if p < 0:
                    return -1
        if p != end:
            return -1
    return total


@njit(cache=True)
def _decode_chunk(buf, opcodes, starts, lengths, n, kind, index, counts, caps,
                  bodies, wss, cons, acts, log_times, tmp, svals, sstart, sc, scur):
    """Decode the messages of one chunk into the per-kind arrays.

    ``kind[channel_id]``: 0 ignore, 1 body, 2 wheelset, 3 contacts; ``index[channel_id]``: row
    (body, wheelset or wheelset*2+side); ``counts[channel_id]`` messages so far, ``caps`` capacity.
    Returns 0 (ok), 1 (a message is damaged), 2 (capacity exceeded).
    """
    for r in range(n):
        if opcodes[r] != 0x05:
            continue
        p = starts[r]
        if lengths[r] < 22:
            return 1
        cid = np.int64(buf[p]) | (np.int64(buf[p + 1]) << 8)
        if cid >= kind.shape[0]:
            continue
        k = kind[cid]
        if k == 0:
            continue
        lt = np.int64(0)
        for b in range(8):
            lt |= np.int64(buf[p + 6 + b]) << (8 * b)
        m0 = p + 22
        m1 = starts[r] + lengths[r]
        c = counts[cid]
        if c >= caps:
            return 2
        i = index[cid]
        if k == 1:
            ok = _body(buf, m0, m1, bodies[c, i])
            if i == 0:
                log_times[c] = lt
        elif k == 2:
            ok = _wheelset(buf, m0, m1, wss[c, i])
        else:
            ok = _contacts(buf, m0, m1, cons, acts, c, i, tmp, svals, sstart, sc, scur)
        if not ok:
            return 1
        counts[cid] = c + 1
    return 0


def _string(b: bytes, p: int) -> tuple[str, int]:
    (n,) = struct.unpack_from("<I", b, p)
    return b[p + 4:p + 4 + n].decode("utf-8"), p + 4 + n


def _string_map(b: bytes, p: int) -> tuple[dict, int]:
    (n,) = struct.unpack_from("<I", b, p)
    end = p + 4 + n
    p += 4
    out = {}
    while p < end:
        k, p = _string(b, p)
        v, p = _string(b, p)
        out[k] = v
    return out, end


def _fast_read(path: str):
    """Read a complete RunWriter file into a RunData; raises _NotFast for anything else."""
    import zstandard

    from railsim.results import reader as R
    from railsim.results import schema as S

    size = R._check_magic(path)  # RailsimInputError for missing / not MCAP
    with open(path, "rb") as f:
        data = f.read()
    if len(data) != size or size < 8 + 8 + 29 or data[-8:] != _MAGIC or data[-8 - 29] != _OP_FOOTER:
        raise _NotFast("no footer")
    schemas: dict[int, str] = {}
    channels: dict[int, tuple] = {}
    metadata: dict[str, dict] = {}
    chunks: list[tuple[int, int, int, str, int]] = []  # (start, length, uncompressed size, compression, crc)
    p = 8
    data_end = False
    while p < size:
        if p + 9 > size:
            raise _NotFast("cut record")
        op = data[p]
        (ln,) = struct.unpack_from("<Q", data, p + 1)
        c0, c1 = p + 9, p + 9 + ln
        if c1 > size:
            raise _NotFast("cut record")
        if op == _OP_CHUNK:
            _, _, usize, crc = struct.unpack_from("<QQQI", data, c0)
            comp, q = _string(data, c0 + 28)
            (rl,) = struct.unpack_from("<Q", data, q)
            if q + 8 + rl > c1:
                raise _NotFast("bad chunk")
            chunks.append((q + 8, rl, usize, comp, crc))
        elif op == _OP_SCHEMA:
            (sid,) = struct.unpack_from("<H", data, c0)
            schemas[sid] = _string(data, c0 + 2)[0]
        elif op == _OP_CHANNEL:
            cid, sid = struct.unpack_from("<HH", data, c0)
            topic, q = _string(data, c0 + 4)
            enc, q = _string(data, q)
            meta, _ = _string_map(data, q)
            channels.setdefault(cid, (topic, sid, enc, meta))
        elif op == _OP_METADATA:
            name, q = _string(data, c0)
            metadata[name] = _string_map(data, q)[0]
        elif op == _OP_DATA_END:
            data_end = True
            break
        elif op == _OP_MESSAGE:
            raise _NotFast("message outside chunks")
        p = c1
    if not data_end:
        raise _NotFast("no data end")

    dz = zstandard.ZstdDecompressor()

    def decompress(k):
        start, rl, usize, comp, crc = chunks[k]
        raw = data[start:start + rl]
        if comp == "zstd":
            out = dz.decompress(raw, max_output_size=usize)
        elif comp == "":
            out = raw
        elif comp == "lz4":
            import lz4.frame

            out = lz4.frame.decompress(raw)
        else:
            raise _NotFast(f"compression {comp!r}")
        if len(out) != usize or (crc and zlib.crc32(out) != crc):
            raise _NotFast("chunk CRC")
        return np.frombuffer(out, dtype=np.uint8)

    # first pass over the chunk records: channels and schemas inside chunks, message counts
    bufs = []
    total_records = 0
    max_records = 0
    for k in range(len(chunks)):
        buf = decompress(k)
        nrec_cap = max(16, buf.shape[0] // 9 + 1)
        ops = np.empty(nrec_cap, np.uint8)
        st = np.empty(nrec_cap, np.int64)
        lg = np.empty(nrec_cap, np.int64)
        n = _walk_chunk(buf, ops, st, lg)
        if n < 0:
            raise _NotFast("bad chunk records")
        ops, st, lg = ops[:n], st[:n], lg[:n]
        for r in np.nonzero((ops == _OP_SCHEMA) | (ops == _OP_CHANNEL))[0]:
            b = buf[st[r]:st[r] + lg[r]].tobytes()
            if ops[r] == _OP_SCHEMA:
                (sid,) = struct.unpack_from("<H", b, 0)
                schemas.setdefault(sid, _string(b, 2)[0])
            else:
                cid, sid = struct.unpack_from("<HH", b, 0)
                topic, q = _string(b, 4)
                enc, q = _string(b, q)
                channels.setdefault(cid, (topic, sid, enc, _string_map(b, q)[0]))
        bufs.append((buf, ops, st, lg, n))
        total_records += n
        max_records = max(max_records, n)

    layout = metadata.get("railsim.layout", {})
    bodies, wheelsets, contacts, stop_ch = {}, {}, {}, None
    from railsim.results.writer import SIDES, WHEELSET_COLUMNS

    for cid, (topic, sid, enc, meta) in sorted(channels.items()):
        parts = topic.strip("/").split("/")
        if enc != "protobuf":
            continue
        if parts[0] == "bodies" and len(parts) == 2 and schemas.get(sid) == "railsim.BodyState":
            bodies[parts[1]] = cid
        elif parts[0] == "wheelsets" and len(parts) == 2 and schemas.get(sid) == "railsim.WheelsetState":
            wheelsets[parts[1]] = cid
        elif (parts[0] == "contacts" and len(parts) == 3 and parts[2] in SIDES
              and schemas.get(sid) == "railsim.WheelContacts"):
            contacts[(parts[1], SIDES.index(parts[2]))] = cid
        elif topic == "/run/stop":
            stop_ch = cid

    def names(key, found):
        try:
            listed = json.loads(layout[key])
        except (KeyError, ValueError):
            listed = None
        if isinstance(listed, list) and set(found) <= set(listed):
            return [str(x) for x in listed]
        return list(found)

    body_names = names("body_names", bodies)
    ws_names = names("wheelset_names", wheelsets)
    if any(b not in bodies for b in body_names) or any(w not in wheelsets for w in ws_names) or \
            any((w, s) not in contacts for w in ws_names for s in (0, 1)) or not body_names:
        raise _NotFast("missing channels")
    nb, nw = len(body_names), len(ws_names)
    maxcid = max(channels) + 1
    kind = np.zeros(maxcid, np.int64)
    index = np.zeros(maxcid, np.int64)
    for i, b in enumerate(body_names):
        kind[bodies[b]], index[bodies[b]] = 1, i
    for j, w in enumerate(ws_names):
        kind[wheelsets[w]], index[wheelsets[w]] = 2, j
        for s in (0, 1):
            kind[contacts[(w, s)]], index[contacts[(w, s)]] = 3, 2 * j + s
    # capacity: messages of the first body channel bound the step count; count them cheaply
    cap = 0
    cid0 = bodies[body_names[0]]
    for buf, ops, st, lg, n in bufs:
        msg = ops == _OP_MESSAGE
        if np.any(msg):
            s = st[msg]
            ids = buf[s].astype(np.int64) | (buf[s + 1].astype(np.int64) << 8)
            cap += int(np.count_nonzero(ids == cid0))
    cap += 1
    body_arr = np.zeros((cap, nb, 14))
    ws_arr = np.zeros((cap, nw, len(WHEELSET_COLUMNS)))
    con_arr = np.full((_NCF, cap, 2 * nw, L.MAXC), np.nan)
    act_arr = np.zeros((cap, 2 * nw, L.MAXC), dtype=np.bool_)
    log_times = np.zeros(cap, np.int64)
    counts = np.zeros(maxcid, np.int64)
    tmp = np.zeros(_NCF)
    n_strips = 0
    for buf, ops, st, lg, n in bufs:
        k = _count_strips(buf, ops, st, lg, n, kind)
        if k < 0:
            raise _NotFast("damaged message")
        n_strips += k
    s_vals = np.zeros((n_strips, L.NSP))
    s_start = np.zeros((cap, 2 * nw, L.MAXC), np.int64)
    s_count = np.zeros((cap, 2 * nw, L.MAXC), np.int64)
    s_cur = np.zeros(1, np.int64)
    for buf, ops, st, lg, n in bufs:
        rc = _decode_chunk(buf, ops, st, lg, n, kind, index, counts, cap, body_arr, ws_arr, con_arr, act_arr,
                           log_times, tmp, s_vals, s_start, s_count, s_cur)
        if rc != 0:
            raise _NotFast("damaged message" if rc == 1 else "more steps than expected")
    step_ids = [bodies[b] for b in body_names] + [wheelsets[w] for w in ws_names] + \
               [contacts[(w, s)] for w in ws_names for s in (0, 1)]
    per = [int(counts[c]) for c in step_ids]
    n = min(per)
    note = ""
    if max(per) != n:
        note = f"dropped the partial last step ({max(per) - n} step(s) of some channels beyond {n})"
    t = log_times[:n].astype(np.float64) / 1e9
    pose = np.ascontiguousarray(body_arr[:n, :, :7])
    vel = np.ascontiguousarray(body_arr[:n, :, 7:13])
    distance = body_arr[:n, 0, 13].copy()
    ws = ws_arr[:n]
    from railsim.results.writer import STORED_CONTACT_FIELDS

    con = {L.FIELD_NAMES[L.ACTIVE]: act_arr[:n].reshape(n, nw, 2, L.MAXC)}
    fields = [k for k in STORED_CONTACT_FIELDS if k != L.ACTIVE]
    for c, k in enumerate(fields):
        con[L.FIELD_NAMES[k]] = con_arr[c, :n].reshape(n, nw, 2, L.MAXC)
    strips = R.PatchStrips.from_ragged(s_vals[:int(s_cur[0])], s_start[:n].reshape(n, nw, 2, L.MAXC),
                                       s_count[:n].reshape(n, nw, 2, L.MAXC))

    stop_reason = stop_message = None
    if stop_ch is not None:
        last = None
        for buf, ops, st, lg, nrec in bufs:
            msg = np.nonzero(ops == _OP_MESSAGE)[0]
            ids = buf[st[msg]].astype(np.int64) | (buf[st[msg] + 1].astype(np.int64) << 8)
            hit = msg[ids == stop_ch]
            if hit.size:
                r = hit[-1]
                last = buf[st[r] + 22:st[r] + lg[r]].tobytes()
        if last is not None:
            m = S.StopReason.FromString(last)
            stop_reason, stop_message = m.reason, m.message
    all_counts = {cid: 0 for cid in channels}
    for buf, ops, st, lg, nrec in bufs:
        msg = ops == _OP_MESSAGE
        if np.any(msg):
            s = st[msg]
            ids = buf[s].astype(np.int64) | (buf[s + 1].astype(np.int64) << 8)
            u, c = np.unique(ids, return_counts=True)
            for a, b in zip(u.tolist(), c.tolist()):
                all_counts[a] = all_counts.get(a, 0) + b
    chans = [R.ChannelInfo(topic=topic, schema=schemas.get(sid, ""), message_count=int(all_counts.get(cid, 0)),
                           encoding=enc, id=cid, metadata=dict(meta))
             for cid, (topic, sid, enc, meta) in sorted(channels.items())]
    return R.RunData(
        path=path, t=t, distance=distance, body_names=body_names, body_pose=pose, body_vel=vel,
        wheelset_names=ws_names, wheelsets=ws, contacts=con, metadata=metadata.get("railsim", {}),
        layout=layout, summary=R._decode_json(metadata.get("summary", {})),
        stop_reason=stop_reason, stop_message=stop_message, truncated=False, note=note, channels=chans,
        bytes_read=size, file_size=size, strips=strips)


def read_for_replay(path) -> tuple:
    """(RunData, reader) of ``path``: the fast decoder for complete files, else ``read_run``."""
    from railsim.results import read_run

    path = str(path)
    try:
        return _fast_read(path), "fast"
    except _NotFast:
        return read_run(path), "read_run"


# ============================================================================ geometry
#: default arrow scales [m per N]: 1 m per 50 kN of normal force, 1 m per 20 kN of creep force
NORMAL_FORCE_SCALE = 1.0 / 50e3
CREEP_FORCE_SCALE = 1.0 / 20e3
_TRACK_STEP = 0.5      # station step of the rail meshes [m] (at most _MAX_SECTIONS sections)
_MAX_SECTIONS = 4000
_SLEEPER_SPACING = 0.6
_MAX_SLEEPER_TRACK = 5000.0

_COL = {
    "rail": (150, 150, 160), "sleeper": (110, 85, 60), "carbody": (70, 130, 200), "bogie": (220, 140, 40),
    "axlebox": (120, 120, 120), "wheel": (90, 90, 95), "wheel_mark": (230, 60, 40), "axle": (60, 60, 60),
    "point": (255, 230, 0), "normal": (230, 40, 40), "creep": (40, 200, 80), "patch": (255, 120, 0),
    "left": (30, 120, 230), "right": (230, 90, 30),
}


def _quat_xyzw(R: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) -> unit quaternions (..., 4) x, y, z, w (Shepperd)."""
    R = np.asarray(R, float)
    shp = R.shape[:-2]
    M = R.reshape(-1, 3, 3)
    q = np.empty((M.shape[0], 4))
    tr = M[:, 0, 0] + M[:, 1, 1] + M[:, 2, 2]
    d = np.stack([tr, M[:, 0, 0], M[:, 1, 1], M[:, 2, 2]], 1)
    k = np.argmax(d, 1)
    for case in range(4):
        s = k == case
        if not np.any(s):
            continue
        m = M[s]
        if case == 0:
            r = np.sqrt(np.maximum(1.0 + tr[s], 1e-300)) * 2
            q[s] = np.stack([(m[:, 2, 1] - m[:, 1, 2]) / r, (m[:, 0, 2] - m[:, 2, 0]) / r,
                             (m[:, 1, 0] - m[:, 0, 1]) / r, 0.25 * r], 1)
        else:
            i = case - 1
            j, l = (i + 1) % 3, (i + 2) % 3
            r = np.sqrt(np.maximum(1.0 + m[:, i, i] - m[:, j, j] - m[:, l, l], 1e-300)) * 2
            v = np.empty((m.shape[0], 4))
            v[:, i] = 0.25 * r
            v[:, j] = (m[:, j, i] + m[:, i, j]) / r
            v[:, l] = (m[:, l, i] + m[:, i, l]) / r
            v[:, 3] = (m[:, l, j] - m[:, j, l]) / r
            q[s] = v
    return q.reshape(shp + (4,))


class _Frames:
    """Track frames on a station grid, linearly interpolated (pos (…,3), R (…,3,3))."""

    def __init__(self, alignment, step: float = 0.05):
        L_ = alignment.length
        n = int(min(max(np.ceil(L_ / step), 2), 100_000)) + 1
        self.s = np.linspace(0.0, L_, n)
        fr = [alignment.frame(s) for s in self.s]
        self.P = np.array([f[0] for f in fr])
        self.R = np.array([f[1] for f in fr]).reshape(n, 9)

    def __call__(self, s):
        s = np.asarray(s, float)
        flat = s.ravel()
        i = np.clip(np.searchsorted(self.s, flat) - 1, 0, len(self.s) - 2)
        w = ((flat - self.s[i]) / (self.s[i + 1] - self.s[i]))[:, None]   # linear, extrapolates at the ends
        P = self.P[i] * (1 - w) + self.P[i + 1] * w
        R = self.R[i] * (1 - w) + self.R[i + 1] * w
        return P.reshape(s.shape + (3,)), R.reshape(s.shape + (3, 3))


def _rail_section(rail_name: str, inclination: float, gauge: float, n_head: int = 40) -> np.ndarray:
    """Closed cross-section of the LEFT rail in the track frame (m, 2): y, z.

    The head is the rail profile (inclined, gauge point at gauge/2 and 14 mm below
    the top); web and foot are schematic (60E1-like: 172 mm high, 150 mm foot).
    """
    from railsim.contact.geometry import place_rail
    from railsim.profiles import load_profile

    prof = load_profile(rail_name, "rail")
    _, _, _, place = place_rail(prof, inclination)
    y, z = np.asarray(prof.y), np.asarray(prof.z)
    idx = np.unique(np.linspace(0, len(y) - 1, n_head).round().astype(int))
    y, z = y[idx], z[idx]
    c, s = np.cos(place.inclination), np.sin(place.inclination)
    yr, zr = c * y - s * z, s * y + c * z
    eta = yr - place.y_gauge                      # outwards from the gauge point
    h = zr - place.z_top                          # height above the top of rail
    head_w = float(eta.max() - eta.min())
    mid = 0.5 * (eta.max() + eta.min())
    bottom = min(float(h.min()), -0.03)
    web, foot, height = 0.0165 / 2, 0.150 / 2, max(0.172, -bottom + 0.11)
    ext = [(mid + 0.35 * head_w, bottom - 0.008), (mid + web, bottom - 0.02), (mid + web, -height + 0.03),
           (mid + foot, -height + 0.012), (mid + foot, -height), (mid - foot, -height), (mid - foot, -height + 0.012),
           (mid - web, -height + 0.03), (mid - web, bottom - 0.02), (mid - 0.35 * head_w, bottom - 0.008)]
    # profile runs from gauge side (eta min) to field side (eta max); close below it
    sec = np.vstack([np.c_[eta, h], np.array(ext)])
    return np.c_[0.5 * gauge + sec[:, 0], sec[:, 1]]


def _sweep(section_yz: np.ndarray, P: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mesh of a closed (m, 2) track-frame section swept along frames (k, 3), (k, 3, 3)."""
    m = section_yz.shape[0]
    loc = np.c_[np.zeros(m), section_yz]                    # (m, 3)
    verts = P[:, None, :] + np.einsum("kij,mj->kmi", R, loc)  # (k, m, 3)
    k = P.shape[0]
    a = (np.arange(k - 1)[:, None] * m + np.arange(m)[None, :])
    b = (np.arange(k - 1)[:, None] * m + (np.arange(m)[None, :] + 1) % m)
    tri = np.concatenate([np.stack([a, b, a + m], -1), np.stack([b, b + m, a + m], -1)], 0).reshape(-1, 3)
    return verts.reshape(-1, 3), tri


def _vertex_normals(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    fn = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    n = np.zeros_like(v)
    for c in range(3):
        np.add.at(n, tri[:, c], fn)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(ln > 0, ln, 1.0)


def _wheelset_mesh(ws_cfg, track_cfg, n_theta: int = 48, n_prof: int = 60):
    """Wheels as meshes of revolution of the wheel profile (body frame: axle = y); returns (v, tri, colors)."""
    from railsim.contact.geometry import WheelsetGeometry

    g = WheelsetGeometry(wheel=ws_cfg.wheel_profile, rail=track_cfg.rail_profile if track_cfg else "60E1",
                         r0=ws_cfg.nominal_radius, back_to_back=ws_cfg.back_to_back,
                         gauge=(track_cfg.gauge_mm * 1e-3) if track_cfg else 1.435,
                         inclination=float(track_cfg.inclination) if track_cfg else float(np.arctan(1 / 40)),
                         flange_back=ws_cfg.flange_back)
    wt = g.wheel_tables[0]
    idx = np.unique(np.linspace(0, wt.n - 1, n_prof).round().astype(int))
    yw = wt.y[idx]
    r = ws_cfg.nominal_radius + wt.data[idx, 0]
    hub = 0.6 * ws_cfg.nominal_radius
    dtc = g.tape_circle_half_distance
    # left wheel cross-section (y, r), closed: inner face (flange back) -> tread -> outer face
    yy = np.r_[yw[0], yw, yw[-1]] + dtc
    rr_ = np.r_[hub, r, hub]
    th = np.linspace(0.0, 2 * np.pi, n_theta, endpoint=False)
    verts, tris, cols = [], [], []
    base = 0
    for side in (1.0, -1.0):
        y = side * yy
        V = np.stack([np.outer(np.cos(th), rr_), np.broadcast_to(y, (n_theta, len(y))),
                      np.outer(np.sin(th), rr_)], -1).reshape(-1, 3)
        m = len(y)
        j = np.arange(n_theta)[:, None]
        i = np.arange(m - 1)[None, :]
        a = j * m + i
        b = ((j + 1) % n_theta) * m + i
        t = np.concatenate([np.stack([a, b, a + 1], -1), np.stack([b, b + 1, a + 1], -1)], 0).reshape(-1, 3)
        if side < 0:
            t = t[:, ::-1]
        c = np.tile(np.array(_COL["wheel"], np.uint8), (V.shape[0], 1))
        c[(np.arange(V.shape[0]) // m) < max(n_theta // 12, 1)] = _COL["wheel_mark"]  # marks the spin
        verts.append(V)
        tris.append(t + base)
        cols.append(c)
        base += V.shape[0]
    v = np.vstack(verts)
    tri = np.vstack(tris)
    return v, tri, np.vstack(cols), float(dtc + yw[0]), float(hub)


# ---------------------------------------------------------------------------- strip patches
#: strip patches are drawn this far [m] above the undeformed rail surface (see :func:`strip_patches`):
#: the rail mesh is swept in chords (``_TRACK_STEP``), which stand up to step^2 / (8 R) (0.07 mm
#: at R 450 m) off the true rail on the gauge side of the outer rail, and a patch on the true
#: surface would be hidden in the mesh (the head's polygon lies inside the convex profile)
_PATCH_LIFT = 1.5e-4
#: colour stops of the strip pressure (viridis-like, 0 -> pressure_scale of the run)
_PRESSURE_STOPS = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)], float)


def _pressure_colors(p: np.ndarray, p_ref: float) -> np.ndarray:
    """RGB (uint8) of pressures ``p`` on the scale 0 .. ``p_ref``."""
    u = np.clip(np.nan_to_num(p / max(p_ref, 1.0)), 0.0, 1.0) * (len(_PRESSURE_STOPS) - 1)
    i = np.minimum(u.astype(np.int64), len(_PRESSURE_STOPS) - 2)
    w = (u - i)[:, None]
    return np.round(_PRESSURE_STOPS[i] * (1 - w) + _PRESSURE_STOPS[i + 1] * w).astype(np.uint8)


def pressure_scale(strips) -> float:
    """Top of the pressure colour scale [Pa]: the 99th percentile of the contacts' peak strip
    pressures (0: no strips). Not the largest: one sliver contact of a few strips can peak at
    several times the rest of the run and would leave every other patch dark violet."""
    mask = strips.count > 0
    if not np.any(mask):
        return 0.0
    rows, _ = strips.rows(mask)
    c = strips.count[mask]
    peaks = np.maximum.reduceat(np.nan_to_num(rows[:, L.SP_P0]), np.cumsum(c) - c)
    return float(np.percentile(peaks, 99.0))


@dataclass
class StripPatches:
    """Track-frame geometry of the strip patches of one wheel, all steps (see :func:`strip_patches`)."""

    vertices: np.ndarray         #: (Nv, 3) track frame at the contact's station [m]
    pressure: np.ndarray         #: (Nv,) pressure at the vertex [Pa] (strip peak on the centre line, 0 at edges)
    vertex_contact: np.ndarray   #: (Nv,) contact number of each vertex
    triangles: np.ndarray        #: (Nt, 3) uint32, vertex indices local to the step, grouped by step
    vertices_per_step: np.ndarray   #: (n,) int64
    triangles_per_step: np.ndarray  #: (n,) int64
    outline: np.ndarray          #: (No,) indices into ``vertices``: closed outline of each contact in turn
    outline_lengths: np.ndarray  #: (C,) points of each contact's outline (2 m + 3)
    contacts_per_step: np.ndarray   #: (n,) int64


def strip_patches(rows: np.ndarray, cid: np.ndarray, cnt: np.ndarray, step: np.ndarray, n: int,
                  lift: float | None = None) -> StripPatches:
    """Patch surfaces and outlines of strip contacts, vectorised over all contacts of one wheel.

    ``rows`` (M, NSP) strips of C contacts in turn (``cid`` (M,) their contact numbers, ``cnt``
    (C,) strips per contact), ``step`` (C,) the step of each contact (non-decreasing), ``n`` steps.
    Per contact with m strips: vertices ``end0, (trail, centre, lead) * m, end1`` (trail / lead
    at x = XC -/+ XL, ends half a strip width beyond the first and last strip centres along the
    strip tangent (0, n_z, -n_y)); 4 m triangles; the outline runs end0, the leading edge,
    end1, the trailing edge back, end0.

    ``lift`` (None: the strips where they are): move each vertex along its strip's normal
    (rail -> wheel) by half the strip's penetration plus ``lift`` [m], from the mid-surface of
    the overlap (where the curved-patch strips lie, half inside the rail) to just above the
    undeformed rail surface, so that a drawn rail does not hide the patch.
    """
    C = cnt.shape[0]
    cnt = cnt.astype(np.int64)
    first = np.cumsum(cnt) - cnt                          # first strip row of each contact
    last = first + cnt - 1
    rank = np.arange(rows.shape[0]) - first[cid]
    nv = 3 * cnt + 2
    vo = np.cumsum(nv) - nv                               # first vertex of each contact
    V = np.zeros((int(nv.sum()), 3))
    P = np.zeros(V.shape[0])
    xc, xl = rows[:, L.SP_XC], rows[:, L.SP_XL]
    py, pz = rows[:, L.SP_PY], rows[:, L.SP_PZ]
    base = vo[cid] + 1 + 3 * rank
    V[base] = np.stack([xc - xl, py, pz], -1)
    V[base + 1] = np.stack([xc, py, pz], -1)
    V[base + 2] = np.stack([xc + xl, py, pz], -1)
    P[base + 1] = rows[:, L.SP_P0]
    # the ends: half a strip width beyond the end strips, along the tangent pointing outwards
    ty, tz = rows[:, L.SP_NZ], -rows[:, L.SP_NY]
    f, l_ = first, last
    d = (py[l_] - py[f]) * ty[f] + (pz[l_] - pz[f]) * tz[f]
    sgn = np.where(d < 0.0, -1.0, 1.0)
    h0 = 0.5 * rows[f, L.SP_W] * sgn
    h1 = 0.5 * rows[l_, L.SP_W] * sgn
    V[vo] = np.stack([xc[f], py[f] - h0 * ty[f], pz[f] - h0 * tz[f]], -1)
    V[vo + nv - 1] = np.stack([xc[l_], py[l_] + h1 * ty[l_], pz[l_] + h1 * tz[l_]], -1)
    if lift is not None:
        # per vertex: the strip it belongs to (ends: the end strips), shifted along its normal
        vs = np.zeros(V.shape[0], np.int64)
        r = np.arange(rows.shape[0])
        vs[base], vs[base + 1], vs[base + 2] = r, r, r
        vs[vo], vs[vo + nv - 1] = f, l_
        d = 0.5 * np.maximum(np.nan_to_num(rows[vs, L.SP_DELTA]), 0.0) + lift
        V[:, 1] += d * rows[vs, L.SP_NY]
        V[:, 2] += d * rows[vs, L.SP_NZ]
    vc = np.repeat(np.arange(C), nv)
    # step-local vertex offsets
    vps = np.bincount(step, weights=nv, minlength=n).astype(np.int64)[:n]
    vstart = np.cumsum(vps) - vps
    lo = vo - vstart[step]                                # contact's first vertex, step-local
    b = lo[cid] + 1 + 3 * rank                            # trail vertex of each strip, step-local
    mid = rank < (cnt[cid] - 1)
    bm = b[mid]
    t_mid = np.stack([np.stack([bm, bm + 3, bm + 1], -1), np.stack([bm + 1, bm + 3, bm + 4], -1),
                      np.stack([bm + 1, bm + 4, bm + 2], -1), np.stack([bm + 2, bm + 4, bm + 5], -1)], 1)
    e0 = lo
    t_e0 = np.stack([np.stack([e0, e0 + 1, e0 + 2], -1), np.stack([e0, e0 + 2, e0 + 3], -1)], 1)
    e1 = lo + nv - 1
    tl = e1 - 3
    t_e1 = np.stack([np.stack([e1, tl + 1, tl], -1), np.stack([e1, tl + 2, tl + 1], -1)], 1)
    tris = np.concatenate([t_e0.reshape(-1, 3), t_mid.reshape(-1, 3), t_e1.reshape(-1, 3)])
    tstep = np.concatenate([np.repeat(step, 2), np.repeat(step[cid[mid]], 4), np.repeat(step, 2)])
    order = np.argsort(tstep, kind="stable")
    tris = tris[order].astype(np.uint32)
    tps = np.bincount(tstep, minlength=n).astype(np.int64)[:n]
    # outline: end0, lead 0..m-1, end1, trail m-1..0, end0
    no = 2 * cnt + 3
    oo = np.cumsum(no) - no
    out = np.zeros(int(no.sum()), np.int64)
    out[oo] = vo
    out[oo + no - 1] = vo
    out[oo + 1 + cnt] = vo + nv - 1
    out[oo[cid] + 1 + rank] = vo[cid] + 3 + 3 * rank                       # lead
    out[oo[cid] + 2 + cnt[cid] + (cnt[cid] - 1 - rank)] = vo[cid] + 1 + 3 * rank  # trail, reversed
    cps = np.bincount(step, minlength=n).astype(np.int64)[:n]
    return StripPatches(V, P, vc, tris, vps, tps, out, no, cps)


# ============================================================================ replay
@dataclass
class ReplayReport:
    """What :func:`replay` did."""

    path: str                      #: the MCAP file
    rrd: str | None                #: the .rrd written (None: viewer only)
    spawned: bool                  #: a viewer was started
    frames: int                    #: output steps logged (= steps of the MCAP that were readable)
    entity_paths: list[str] = field(default_factory=list)
    elapsed: float = 0.0           #: seconds, read + log + save
    read_seconds: float = 0.0
    log_seconds: float = 0.0
    truncated: bool = False
    note: str = ""                 #: where a cut/damaged file stopped (else "")
    reader: str = ""               #: "fast" or "read_run"
    warnings: list[str] = field(default_factory=list)


def _parse_configs(meta: dict, warnings: list):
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


def _times(rr, t, distance_mm):
    idx = [rr.TimeColumn("sim_time", duration=t)]
    if distance_mm is not None:
        idx.append(rr.TimeColumn("distance_mm", sequence=distance_mm))
    return idx


def replay(path, save=None, spawn: bool = False, *, normal_force_scale: float = NORMAL_FORCE_SCALE,
           creep_force_scale: float = CREEP_FORCE_SCALE, patch_scale: float = 1.0) -> ReplayReport:
    """Build a Rerun recording of a run file.

    Parameters
    ----------
    path : MCAP file written by ``railsim run``.
    save : path of the ``.rrd`` to write (None: none).
    spawn : start a Rerun viewer and stream the recording to it.
    normal_force_scale, creep_force_scale : arrow length per force [m/N].
    patch_scale : scale of the contact ellipses (1 = true size); strip patches are always true size.

    Raises :class:`railsim.errors.RailsimInputError` for a missing or non-MCAP
    file (and when neither ``save`` nor ``spawn`` is asked for). A cut or
    damaged file is replayed up to where it stops (``ReplayReport.note``).
    """
    if save is None and not spawn:
        raise RailsimInputError("nothing to do: give an .rrd to save to or spawn a viewer")
    t_start = time.perf_counter()
    run, reader = read_for_replay(path)
    t_read = time.perf_counter()
    import rerun as rr
    import rerun.blueprint as rrb

    warnings: list[str] = []
    veh, trk = _parse_configs(run.metadata, warnings)
    alignment = None
    if trk is not None:
        try:
            from railsim.track.alignment import Alignment

            alignment = Alignment.from_config(trk)
        except Exception as exc:  # noqa: BLE001
            warnings.append(f"track alignment could not be built ({exc}): track and contacts not drawn")
    n = run.n_steps
    t = run.t
    dist = run.distance
    distance_mm = None
    if n and np.any(np.isfinite(dist)):
        d = dist.copy()
        ok = np.isfinite(d)
        d[~ok] = np.interp(np.nonzero(~ok)[0], np.nonzero(ok)[0], d[ok]) if np.any(~ok) else d[~ok]
        distance_mm = np.round(d * 1e3).astype(np.int64)

    rec = rr.RecordingStream("railsim", recording_id=f"railsim-{Path(str(path)).stem}-{os.getpid()}-{time.time_ns()}")
    paths: list[str] = []
    blueprint = _blueprint(rrb, run)
    if save is not None:
        save = Path(save)
        if save.parent and not save.parent.exists():
            raise RailsimInputError("the folder of the .rrd does not exist", file=str(save))
    if spawn:
        rec.spawn(default_blueprint=blueprint, connect=save is None)
        if save is not None:
            rec.set_sinks(rr.GrpcSink(), rr.FileSink(str(save)), default_blueprint=blueprint)
    elif save is not None:
        rec.save(str(save), default_blueprint=blueprint)
    if hasattr(rec, "send_recording_name"):
        rec.send_recording_name(Path(str(path)).stem)

    def static(ent, *arch):
        rec.log(ent, *arch, static=True)
        if ent not in paths:
            paths.append(ent)

    def columns(ent, cols):
        if n == 0:
            if ent not in paths:
                paths.append(ent)
            return
        rec.send_columns(ent, indexes=_times(rr, t, distance_mm), columns=cols)
        if ent not in paths:
            paths.append(ent)

    static("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP)
    _log_info(static, rr, run, reader, warnings)

    # ---- track
    frames = None
    if alignment is not None:
        frames = _Frames(alignment)
        nsec = int(min(max(np.ceil(alignment.length / _TRACK_STEP), 1), _MAX_SECTIONS)) + 1
        ss = np.linspace(0.0, alignment.length, nsec)
        P, R = frames(ss)
        try:
            sec = _rail_section(trk.rail_profile, float(trk.inclination), trk.gauge_mm * 1e-3)
        except Exception as exc:  # noqa: BLE001
            warnings.append(f"rail profile could not be placed ({exc}): rails drawn as lines")
            sec = None
        for side, name in ((1.0, "left_rail"), (-1.0, "right_rail")):
            if sec is not None:
                s2 = np.c_[side * sec[:, 0], sec[:, 1]]
                if side < 0:
                    s2 = s2[::-1]
                v, tri = _sweep(s2, P, R)
                static(f"/world/track/{name}", rr.Mesh3D(vertex_positions=v, triangle_indices=tri,
                                                         vertex_normals=_vertex_normals(v, tri),
                                                         albedo_factor=_COL["rail"]))
            else:
                line = P + R[:, :, 1] * side * 0.5 * trk.gauge_mm * 1e-3
                static(f"/world/track/{name}", rr.LineStrips3D([line], colors=_COL["rail"], radii=0.02))
        static("/world/track/centre_line", rr.LineStrips3D([P], colors=(200, 200, 200), radii=0.005))
        if alignment.length <= _MAX_SLEEPER_TRACK:
            sl = np.arange(0.3, alignment.length, _SLEEPER_SPACING)
            Ps, Rs = frames(sl)
            centres = Ps + Rs[:, :, 2] * -0.27
            static("/world/track/sleepers", rr.Boxes3D(
                half_sizes=np.tile([0.13, 1.3, 0.1], (len(sl), 1)), centers=centres,
                quaternions=_quat_xyzw(Rs), colors=_COL["sleeper"], fill_mode="solid"))

    # ---- bodies
    cfg = {}
    if veh is not None:
        cfg = {b.name: b for b in veh.bodies}
        cfg.update({w.name: w for w in veh.wheelsets})
    ws_names = set(run.wheelset_names)
    mesh_cache = {}
    for i, name in enumerate(run.body_names):
        ent = f"/world/bodies/{name}"
        pose = run.body_pose[:, i]
        ok = np.all(np.isfinite(pose), axis=1)
        if n and not np.any(ok):
            warnings.append(f"no pose of body {name} in the file (not drawn)")
            continue
        tr = np.where(ok[:, None], pose[:, :3], 0.0)
        q = np.where(ok[:, None], pose[:, [4, 5, 6, 3]], np.array([0.0, 0.0, 0.0, 1.0]))
        qn = np.linalg.norm(q, axis=1, keepdims=True)
        q = np.where(qn > 0, q / np.where(qn > 0, qn, 1), np.array([0.0, 0.0, 0.0, 1.0]))
        columns(ent, rr.Transform3D.columns(translation=tr, quaternion=q))
        c = cfg.get(name)
        g = f"{ent}/geometry"
        if c is not None and hasattr(c, "wheel_profile"):
            key = (c.wheel_profile, c.nominal_radius, c.back_to_back, c.flange_back)
            try:
                if key not in mesh_cache:
                    mesh_cache[key] = _wheelset_mesh(c, trk)
                v, tri, col, y_in, hub = mesh_cache[key]
                static(g, rr.Mesh3D(vertex_positions=v, triangle_indices=tri, vertex_colors=col,
                                    vertex_normals=_vertex_normals(v, tri)))
                static(f"{ent}/axle", rr.Cylinders3D(lengths=[2 * y_in], radii=[0.08], colors=_COL["axle"],
                                                      rotation_axis_angles=[rr.RotationAxisAngle(
                                                          axis=[1, 0, 0], degrees=90)], fill_mode="solid"))
            except Exception as exc:  # noqa: BLE001
                warnings.append(f"wheel profile of {name} not drawn ({exc})")
                static(g, rr.Cylinders3D(lengths=[1.5], radii=[c.nominal_radius], colors=_COL["wheel"],
                                          rotation_axis_angles=[rr.RotationAxisAngle(axis=[1, 0, 0], degrees=90)]))
        elif name in ws_names:
            static(g, rr.Cylinders3D(lengths=[1.5], radii=[0.46], colors=_COL["wheel"],
                                      rotation_axis_angles=[rr.RotationAxisAngle(axis=[1, 0, 0], degrees=90)]))
        else:
            shape = getattr(c, "shape", "box")
            size = getattr(c, "size", None)
            if size is None:
                size = (0.4, 0.3, 0.3) if shape == "axlebox" else (1.0, 1.0, 1.0)
            kind = "carbody" if i == 0 or "car" in name else ("axlebox" if shape == "axlebox" else "bogie")
            static(g, rr.Boxes3D(half_sizes=[np.asarray(size) / 2], colors=_COL[kind],
                                 fill_mode="majorwireframe" if kind == "carbody" else "solid", radii=0.01))

    # ---- contacts (3D) and plots
    con = run.contacts
    p_ref = pressure_scale(run.strips)
    for j, w in enumerate(run.wheelset_names):
        wsr = run.wheelsets[:, j]
        columns(f"/plots/{w}/lateral_displacement", rr.Scalars.columns(scalars=wsr[:, 1] * 1e3))
        columns(f"/plots/{w}/angle_of_attack", rr.Scalars.columns(scalars=wsr[:, 2] * 1e3))
        static(f"/plots/{w}/lateral_displacement", rr.SeriesLines(names=f"{w} [mm]"))
        static(f"/plots/{w}/angle_of_attack", rr.SeriesLines(names=f"{w} [mrad]"))
        st = wsr[:, 0]
        for side, sname in enumerate(("left", "right")):
            colr = _COL[sname]
            yq, Q, Y = wsr[:, 7 + side], wsr[:, 4 + 2 * side], wsr[:, 3 + 2 * side]
            for qty, val, unit in (("YQ", yq, ""), ("Q", Q * 1e-3, " [kN]"), ("Y", Y * 1e-3, " [kN]")):
                ent = f"/plots/{w}/{sname}/{qty}"
                columns(ent, rr.Scalars.columns(scalars=val))
                static(ent, rr.SeriesLines(names=f"{w} {sname}{unit}", colors=colr))
            act = con["active"][:, j, side]                         # (n, MAXC)
            fn = np.where(act, con["normal_force"][:, j, side], -np.inf)
            main = np.argmax(fn, axis=1)
            has = np.any(act, axis=1)
            rows = np.arange(n)
            for qty, unit in (("xi", " [-]"), ("eta", " [-]"), ("phi", " [1/m]")):
                val = np.where(has, con[qty][:, j, side][rows, main], np.nan)
                ent = f"/plots/{w}/{sname}/{qty}"
                columns(ent, rr.Scalars.columns(scalars=val))
                static(ent, rr.SeriesLines(names=f"{w} {sname} {qty}{unit}", colors=colr))
            if frames is None:
                continue
            base = f"/world/contacts/{w}/{sname}"
            lengths = act.sum(axis=1)
            sel_t, sel_k = np.nonzero(act)                          # flattened active contacts, frame order
            Pw, Rw = frames(st[sel_t]) if sel_t.size else (np.zeros((0, 3)), np.zeros((0, 3, 3)))

            def g(name):
                return con[name][:, j, side][sel_t, sel_k]

            p_trk = np.stack([g("x"), g("y"), g("z")], -1)
            nrm = np.stack([g("n_x"), g("n_y"), g("n_z")], -1)
            nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-12)
            t1 = np.array([1.0, 0.0, 0.0]) - nrm[:, :1] * nrm
            t1 /= np.maximum(np.linalg.norm(t1, axis=1, keepdims=True), 1e-12)
            t2 = np.cross(nrm, t1)
            pg = Pw + np.einsum("kij,kj->ki", Rw, p_trk)
            C = Rw @ np.stack([t1, t2, nrm], -1)                     # contact frame -> global
            fn_v = np.nan_to_num(g("normal_force"))[:, None] * C[:, :, 2] * normal_force_scale
            fc_v = (np.nan_to_num(g("Fx"))[:, None] * C[:, :, 0] + np.nan_to_num(g("Fy"))[:, None] * C[:, :, 1]) \
                * creep_force_scale
            a = np.nan_to_num(g("a")) * patch_scale
            b = np.nan_to_num(g("b")) * patch_scale
            half = np.stack([a, b, np.full_like(a, 2e-4)], -1)
            columns(f"{base}/points", rr.Points3D.columns(positions=pg).partition(lengths))
            columns(f"{base}/normal_force", rr.Arrows3D.columns(origins=pg, vectors=fn_v).partition(lengths))
            columns(f"{base}/creep_force", rr.Arrows3D.columns(origins=pg, vectors=fc_v).partition(lengths))
            static(f"{base}/points", rr.Points3D.from_fields(radii=0.01, colors=_COL["point"]))
            static(f"{base}/normal_force", rr.Arrows3D.from_fields(radii=0.008, colors=_COL["normal"]))
            static(f"{base}/creep_force", rr.Arrows3D.from_fields(radii=0.008, colors=_COL["creep"]))
            # elliptic (Hertz) patches as ellipses; strip patches at their true shape
            cnt_js = run.strips.count[:, j, side]                   # (n, MAXC)
            has_strips = act & (cnt_js > 0)
            ell = ~has_strips[sel_t, sel_k]
            if np.any(ell) or not np.any(has_strips):
                columns(f"{base}/patch", rr.Ellipsoids3D.columns(
                    centers=pg[ell], half_sizes=half[ell], quaternions=_quat_xyzw(C[ell])).partition(
                    (act & ~has_strips).sum(axis=1)))
                static(f"{base}/patch", rr.Ellipsoids3D.from_fields(colors=_COL["patch"], fill_mode="solid"))
            if np.any(has_strips):
                _log_strip_patches(rr, columns, static, run, j, side, has_strips, st, frames, base, p_ref)

    rec.flush(blocking=True) if _flush_takes_blocking(rec) else rec.flush()
    rec.disconnect()
    t_end = time.perf_counter()
    return ReplayReport(path=str(path), rrd=str(save) if save is not None else None, spawned=bool(spawn),
                        frames=n, entity_paths=paths, elapsed=t_end - t_start, read_seconds=t_read - t_start,
                        log_seconds=t_end - t_read, truncated=run.truncated, note=run.note, reader=reader,
                        warnings=warnings)


def _log_strip_patches(rr, columns, static, run, j, side, has_strips, st, frames, base, p_ref) -> None:
    """``<base>/patch_surface`` (Mesh3D coloured by the strip pressure) and ``<base>/patch_outline``
    (one closed line strip per contact) of the strip contacts of wheel (j, side), all steps."""
    n = run.n_steps
    mask = np.zeros(run.strips.count.shape, bool)
    mask[:, j, side] = has_strips
    rows, cid = run.strips.rows(mask)
    step, _slot = np.nonzero(has_strips)
    cnt = run.strips.count[:, j, side][has_strips]
    geo = strip_patches(rows, cid, cnt, step, n, lift=_PATCH_LIFT)
    Pw, Rw = frames(st[step])                                   # track frame of each contact
    vc = geo.vertex_contact
    Vw = Pw[vc] + np.einsum("kij,kj->ki", Rw[vc], geo.vertices)
    cols = _pressure_colors(geo.pressure, p_ref)
    surf = f"{base}/patch_surface"
    columns(surf, [*rr.Mesh3D.columns(vertex_positions=Vw, vertex_colors=cols).partition(geo.vertices_per_step),
                   *rr.Mesh3D.columns(triangle_indices=geo.triangles).partition(geo.triangles_per_step)])
    line = Vw[geo.outline]
    strips = np.split(line, np.cumsum(geo.outline_lengths)[:-1])
    columns(f"{base}/patch_outline", rr.LineStrips3D.columns(strips=strips).partition(geo.contacts_per_step))
    static(f"{base}/patch_outline", rr.LineStrips3D.from_fields(radii=0.0006, colors=_COL["patch"]))


def _flush_takes_blocking(rec) -> bool:
    import inspect

    try:
        return "blocking" in inspect.signature(rec.flush).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return False


def _log_info(static, rr, run, reader, warnings) -> None:
    lines = [f"# {Path(run.path).name}", ""]
    sc = run.summary.get("scenario") or run.metadata.get("scenario_file", "")
    lines.append(f"* scenario: {sc}")
    lines.append(f"* steps: {run.n_steps}, simulated time {run.t[-1] if run.n_steps else 0.0:.3f} s")
    if run.stop_reason is not None:
        lines.append(f"* stop: {run.stop_reason}" + (f" ({run.stop_message})" if run.stop_message else ""))
    if run.truncated or run.note:
        lines.append(f"* **file cut or damaged**: {run.note}")
    for wmsg in warnings:
        lines.append(f"* warning: {wmsg}")
    lines.append(f"* arrows: normal force {NORMAL_FORCE_SCALE * 1e3:g} m/kN (red), creep force "
                 f"{CREEP_FORCE_SCALE * 1e3:g} m/kN (green); patches true size")
    if run.strips.total:
        p_ref = pressure_scale(run.strips)
        lines.append(f"* strip patches (`patch_surface`, `patch_outline`): colour = pressure, dark violet 0 to "
                     f"yellow {p_ref / 1e6:.0f} MPa (99th percentile of the contacts' peaks; higher peaks "
                     f"yellow too), drawn 0.15 mm above the rail surface")
    if run.summary:
        lines += ["", "## summary", ""] + [f"* {k}: {v}" for k, v in run.summary.items()]
    static("/run/info", rr.TextDocument("\n".join(lines), media_type="text/markdown"))


def _blueprint(rrb, run):
    ws = run.wheelset_names
    sides = ("left", "right")

    def ts(name, qty, per_side):
        if per_side:
            contents = [f"/plots/{w}/{s}/{qty}" for w in ws for s in sides]
        else:
            contents = [f"/plots/{w}/{qty}" for w in ws]
        return rrb.TimeSeriesView(name=name, origin="/plots", contents=contents)

    first = f"/world/bodies/{run.body_names[0]}" if run.body_names else None
    eye = rrb.EyeControls3D(tracking_entity=first) if first else None
    view3d = rrb.Spatial3DView(name="3D", origin="/world", eye_controls=eye)
    plots = rrb.Vertical(
        ts("lateral displacement [mm]", "lateral_displacement", False),
        ts("angle of attack [mrad]", "angle_of_attack", False),
        rrb.Tabs(ts("Y/Q", "YQ", True), ts("Q [kN]", "Q", True), ts("Y [kN]", "Y", True)),
        rrb.Tabs(ts("creepage xi", "xi", True), ts("creepage eta", "eta", True), ts("spin phi [1/m]", "phi", True),
                 rrb.TextDocumentView(name="run", origin="/run/info")),
    )
    return rrb.Blueprint(rrb.Horizontal(view3d, plots, column_shares=[3, 2]),
                         rrb.TimePanel(timeline="sim_time"), collapse_panels=False)
