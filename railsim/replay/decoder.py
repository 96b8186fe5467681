"""Fast reader of complete results files for the replay (numba, about 20x :func:`read_run`).

:func:`read_for_replay` reads a complete file written by :class:`railsim.results.RunWriter`
with a vectorised decoder; a file it does not take (cut, damaged, no footer, unknown
compression, channels it does not expect) goes through :func:`railsim.results.read_run`, which
reads what is readable and says where it stopped. Both give the same
:class:`railsim.results.RunData` (``tests/replay`` compares them array by array), also for a run
that wrote only some channel families (scenario ``output.channels``).

Field numbers
=============
No field number is typed here: the decoding tables (:func:`tables`) are built on first use from the
message descriptors of :mod:`railsim.results.schema`, by field NAME (a renamed field raises
there, it cannot go silently wrong), and handed to the numba kernels as arguments (so a
changed schema never meets a stale compiled cache). A node of the table is one message in one
place (``BodyState.position`` is another node than ``Contact.position``); per field number it
holds the output column of a ``double`` (>= 0), a nested message (``-2 - node``), or -1 (skip).
Fields the table does not know (a later schema) are skipped by wire type; the wire types
(double = 1, message = 2) are checked against the descriptor types there.
"""

from __future__ import annotations

import json
import struct
import zlib

import numpy as np
from numba import njit

from railsim.contact import layout as L

_OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK = 0x03, 0x04, 0x05, 0x06
_OP_FOOTER, _OP_METADATA, _OP_DATA_END = 0x02, 0x0C, 0x0F
_MAGIC = b"\x89MCAP0\r\n"
_MSG_HEADER = 22  # MCAP Message record: channel id u16, sequence u32, log time u64, publish time u64


class NotFast(Exception):
    """The fast path does not handle this file; use read_run."""


# ============================================================================ tables from the schema
def _build_tables():
    """Decoding tables of the railsim messages from the schema's descriptors (see the module doc)."""
    from google.protobuf.descriptor import FieldDescriptor as FD

    from railsim.results import schema as S
    from railsim.results.writer import STORED_CONTACT_FIELDS, WHEELSET_COLUMNS

    ccol = {k: c for c, k in enumerate(k for k in STORED_CONTACT_FIELDS if k != L.ACTIVE)}
    wcol = {name: c for c, name in enumerate(WHEELSET_COLUMNS)}
    # node name -> (message class, {field path: output column}); nested fields "a.b"
    specs = {
        "body": (S.BodyState, {"position.x": 0, "position.y": 1, "position.z": 2, "orientation.w": 3,
                               "orientation.x": 4, "orientation.y": 5, "orientation.z": 6, "velocity.x": 7,
                               "velocity.y": 8, "velocity.z": 9, "angular_velocity.x": 10,
                               "angular_velocity.y": 11, "angular_velocity.z": 12, "distance": 13}),
        "wheelset": (S.WheelsetState, {
            "station": wcol["station"], "lateral_displacement": wcol["lateral_displacement"],
            "angle_of_attack": wcol["angle_of_attack"], "yaw_rate": wcol["yaw_rate"],
            "left.lateral_force": wcol["Y_left"], "left.vertical_force": wcol["Q_left"],
            "left.derailment_ratio": wcol["YQ_left"], "right.lateral_force": wcol["Y_right"],
            "right.vertical_force": wcol["Q_right"], "right.derailment_ratio": wcol["YQ_right"]}),
        "contact": (S.Contact, {
            "y_wheel": ccol[L.Y_W], "y_rail": ccol[L.Y_R], "s_wheel": ccol[L.S_W], "s_rail": ccol[L.S_R],
            "position.x": ccol[L.X], "position.y": ccol[L.Y], "position.z": ccol[L.Z],
            "contact_angle": ccol[L.GAMMA], "rolling_radius": ccol[L.R_ROLL], "normal.x": ccol[L.NX],
            "normal.y": ccol[L.NY], "normal.z": ccol[L.NZ], "normal_force_magnitude": ccol[L.FN],
            "creepage.xi": ccol[L.XI], "creepage.eta": ccol[L.ETA], "creepage.phi": ccol[L.PHI],
            "creep_force.fx": ccol[L.FX], "creep_force.fy": ccol[L.FY], "spin_moment": ccol[L.MZ],
            "patch.a": ccol[L.A], "patch.b": ccol[L.B], "patch.p_max": ccol[L.PMAX],
            "penetration": ccol[L.DELTA]}),
        "strip": (S.PatchStrip, {
            "u": L.SP_U, "width": L.SP_W, "half_length": L.SP_XL, "position.x": L.SP_XC, "position.y": L.SP_PY,
            "position.z": L.SP_PZ, "normal.y": L.SP_NY, "normal.z": L.SP_NZ, "penetration": L.SP_DELTA,
            "p0": L.SP_P0, "normal_force": L.SP_FN, "fx": L.SP_FX, "fy": L.SP_FY}),
    }
    def repeated(fd):
        return fd.is_repeated if hasattr(fd, "is_repeated") else fd.label == FD.LABEL_REPEATED

    nodes: list[dict[int, int]] = []
    roots: dict[str, int] = {}

    def field(desc, name):
        try:
            return desc.fields_by_name[name]
        except KeyError:
            raise RuntimeError(f"railsim.results.schema: {desc.full_name} has no field {name!r} "
                               "(the replay decoder follows the schema by name)") from None

    for key, (cls, paths) in specs.items():
        root = len(nodes)
        nodes.append({})
        roots[key] = root
        children: dict[str, int] = {}
        for path, col in paths.items():
            parts = path.split(".")
            desc, node = cls.DESCRIPTOR, root
            for depth, name in enumerate(parts):
                fd = field(desc, name)
                if depth < len(parts) - 1:
                    if fd.type != FD.TYPE_MESSAGE or repeated(fd):
                        raise RuntimeError(f"{desc.full_name}.{name}: expected a single message")
                    ck = ".".join(parts[:depth + 1])
                    if ck not in children:
                        children[ck] = len(nodes)
                        nodes.append({})
                    nodes[node][fd.number] = -2 - children[ck]
                    node, desc = children[ck], fd.message_type
                else:
                    if fd.type != FD.TYPE_DOUBLE:
                        raise RuntimeError(f"{desc.full_name}.{name}: expected a double")
                    nodes[node][fd.number] = col
    width = max(max(n) for n in nodes if n) + 1
    table = np.full((len(nodes), width), -1, np.int64)
    for i, n in enumerate(nodes):
        for f, c in n.items():
            table[i, f] = c
    c_desc, w_desc = S.Contact.DESCRIPTOR, S.WheelContacts.DESCRIPTOR
    specials = {"slot": field(c_desc, "slot").number, "strips": field(c_desc, "strips").number,
                "contacts": field(w_desc, "contacts").number}
    for name, desc in (("strips", c_desc), ("contacts", w_desc)):
        fd = desc.fields_by_name[name]
        if fd.type != FD.TYPE_MESSAGE or not repeated(fd):
            raise RuntimeError(f"{desc.full_name}.{name}: expected a repeated message")
    if c_desc.fields_by_name["slot"].type not in (FD.TYPE_UINT32, FD.TYPE_UINT64, FD.TYPE_INT32):
        raise RuntimeError("railsim.Contact.slot: expected a varint")
    return table, roots, specials, len(ccol)


_TABLES = None


def tables():
    """(node table, spec, number of stored contact columns), built on first use from the schema.

    ``spec`` (int64): the field numbers of Contact.slot, Contact.strips and WheelContacts.contacts,
    then the table nodes of Contact, PatchStrip, BodyState and WheelsetState."""
    global _TABLES
    if _TABLES is None:
        table, roots, special, ncf = _build_tables()
        spec = np.array([special["slot"], special["strips"], special["contacts"], roots["contact"], roots["strip"],
                         roots["body"], roots["wheelset"]], np.int64)
        _TABLES = (table, spec, ncf)
    return _TABLES


# ============================================================================ numba kernels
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
def _leaf(buf, p, end, tab, node, out):
    """A message of doubles (Vector3, Quaternion, WheelLoad, ...) by table ``node`` -> ``out``."""
    width = tab.shape[1]
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        c = tab[node, f] if f < width else -1
        if wt == 1 and c >= 0:
            out[c] = _f64(buf, p)
            p += 8
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _flat(buf, p, end, tab, node, out):
    """A message of doubles and messages of doubles by table ``node`` -> ``out`` (zeroed first)."""
    out[:] = 0.0
    width = tab.shape[1]
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        c = tab[node, f] if f < width else -1
        if wt == 1 and c >= 0:
            out[c] = _f64(buf, p)
            p += 8
        elif wt == 2 and c <= -2:
            ln, p = _varint(buf, p)
            if not _leaf(buf, p, p + ln, tab, -2 - c, out):
                return False
            p += ln
        else:
            p = _skip(buf, p, wt)
            if p < 0:
                return False
    return p == end


@njit(cache=True)
def _contact(buf, p, end, tab, spec, tmp, svals, scur):
    """Contact -> tmp (NCF columns), its strips -> svals[scur[0]:] (scur advanced); the slot (-1: bad).

    ``spec``: field numbers (Contact.slot, Contact.strips, WheelContacts.contacts, contact node,
    strip node)."""
    tmp[:] = 0.0
    slot = 0
    width = tab.shape[1]
    node = spec[3]
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        c = tab[node, f] if f < width else -1
        if f == spec[0] and wt == 0:
            slot, p = _varint(buf, p)
        elif f == spec[1] and wt == 2:
            ln, p = _varint(buf, p)
            if scur[0] >= svals.shape[0] or not _flat(buf, p, p + ln, tab, spec[4], svals[scur[0]]):
                return -1
            scur[0] += 1
            p += ln
        elif wt == 1 and c >= 0:
            tmp[c] = _f64(buf, p)
            p += 8
        elif wt == 2 and c <= -2:
            ln, p = _varint(buf, p)
            if not _leaf(buf, p, p + ln, tab, -2 - c, tmp):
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
def _contacts(buf, p, end, tab, spec, cons, acts, c, i, tmp, svals, sstart, scount, scur):
    """WheelContacts -> cons[:, c, i, slot] (prefilled NaN), acts[c, i, slot];
    strips -> svals rows sstart[c, i, slot] .. + scount[c, i, slot]."""
    while p < end:
        tag, p = _varint(buf, p)
        f = tag >> 3
        wt = tag & 7
        if f == spec[2] and wt == 2:
            ln, p = _varint(buf, p)
            s0 = scur[0]
            slot = _contact(buf, p, p + ln, tab, spec, tmp, svals, scur)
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
def _count_strips(buf, opcodes, starts, lengths, n, kind, spec):
    """Number of Contact.strips entries in the contact messages (kind 3) of a chunk (-1: bad)."""
    total = 0
    t_contacts = spec[2] << 3 | 2
    t_strips = spec[1] << 3 | 2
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
            if tag == t_contacts:
                ln, p = _varint(buf, p)
                q = p
                e = p + ln
                while q < e:
                    t2, q = _varint(buf, q)
                    if t2 == t_strips:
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
def _decode_chunk(buf, opcodes, starts, lengths, n, kind, index, counts, caps, ref_cid, tab, spec,
                  bodies, wss, cons, acts, log_times, tmp, svals, sstart, sc, scur):
    """Decode the messages of one chunk into the per-kind arrays.

    ``kind[channel_id]``: 0 ignore, 1 body, 2 wheelset, 3 contacts; ``index[channel_id]``: row
    (body, wheelset or wheelset*2+side); ``counts[channel_id]`` messages so far, ``caps`` capacity;
    the log times of channel ``ref_cid`` go to ``log_times``.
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
        m0 = p + 22
        m1 = starts[r] + lengths[r]
        c = counts[cid]
        if c >= caps:
            return 2
        if cid == ref_cid:
            lt = np.int64(0)
            for b in range(8):
                lt |= np.int64(buf[p + 6 + b]) << (8 * b)
            log_times[c] = lt
        i = index[cid]
        if k == 1:
            ok = _flat(buf, m0, m1, tab, spec[5], bodies[c, i])
        elif k == 2:
            ok = _flat(buf, m0, m1, tab, spec[6], wss[c, i])
        else:
            ok = _contacts(buf, m0, m1, tab, spec, cons, acts, c, i, tmp, svals, sstart, sc, scur)
        if not ok:
            return 1
        counts[cid] = c + 1
    return 0


# ============================================================================ the file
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


def _scan_records(data: bytes, size: int):
    """Schemas, channels, metadata and chunk positions of the data section (NotFast if cut)."""
    schemas: dict[int, str] = {}
    channels: dict[int, tuple] = {}
    metadata: dict[str, dict] = {}
    chunks: list[tuple[int, int, int, str, int]] = []  # (start, length, uncompressed size, compression, crc)
    p = 8
    while p < size:
        if p + 9 > size:
            raise NotFast("cut record")
        op = data[p]
        (ln,) = struct.unpack_from("<Q", data, p + 1)
        c0, c1 = p + 9, p + 9 + ln
        if c1 > size:
            raise NotFast("cut record")
        if op == _OP_CHUNK:
            _, _, usize, crc = struct.unpack_from("<QQQI", data, c0)
            comp, q = _string(data, c0 + 28)
            (rl,) = struct.unpack_from("<Q", data, q)
            if q + 8 + rl > c1:
                raise NotFast("bad chunk")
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
            return schemas, channels, metadata, chunks
        elif op == _OP_MESSAGE:
            raise NotFast("message outside chunks")
        p = c1
    raise NotFast("no data end")


def _chunk_records(data, chunks, schemas, channels):
    """Decompressed chunks with their record tables; channels and schemas found inside added."""
    import zstandard

    dz = zstandard.ZstdDecompressor()
    out = []
    for start, rl, usize, comp, crc in chunks:
        raw = data[start:start + rl]
        if comp == "zstd":
            dec = dz.decompress(raw, max_output_size=usize)
        elif comp == "":
            dec = raw
        elif comp == "lz4":
            import lz4.frame

            dec = lz4.frame.decompress(raw)
        else:
            raise NotFast(f"compression {comp!r}")
        if len(dec) != usize or (crc and zlib.crc32(dec) != crc):
            raise NotFast("chunk CRC")
        buf = np.frombuffer(dec, dtype=np.uint8)
        cap = max(16, buf.shape[0] // 9 + 1)
        ops, st, lg = np.empty(cap, np.uint8), np.empty(cap, np.int64), np.empty(cap, np.int64)
        n = _walk_chunk(buf, ops, st, lg)
        if n < 0:
            raise NotFast("bad chunk records")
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
        out.append((buf, ops, st, lg, n))
    return out


def _message_ids(buf, ops, st):
    """Channel ids of the message records of a chunk (and their record rows)."""
    rows = np.nonzero(ops == _OP_MESSAGE)[0]
    s = st[rows]
    return rows, buf[s].astype(np.int64) | (buf[s + 1].astype(np.int64) << 8)


def fast_read(path: str):
    """Read a complete RunWriter file into a RunData; raises :class:`NotFast` for anything else."""
    from railsim.results import reader as R
    from railsim.results import schema as S
    from railsim.results.writer import SIDES, STORED_CONTACT_FIELDS, WHEELSET_COLUMNS

    TABLE, SPEC, NCF = tables()
    size = R._check_magic(path)  # RailsimInputError for missing / not MCAP
    with open(path, "rb") as f:
        data = f.read()
    if len(data) != size or size < 8 + 8 + 29 or data[-8:] != _MAGIC or data[-8 - 29] != _OP_FOOTER:
        raise NotFast("no footer")
    schemas, channels, metadata, chunks = _scan_records(data, size)
    bufs = _chunk_records(data, chunks, schemas, channels)

    layout = metadata.get("railsim.layout", {})
    bodies, wheelsets, contacts, stop_ch = {}, {}, {}, None
    for cid, (topic, sid, enc, meta) in sorted(channels.items()):
        parts = topic.strip("/").split("/")
        if parts[0] in ("bodies", "wheelsets", "contacts") and enc != "protobuf":
            raise NotFast(f"encoding {enc!r} of {topic}")
        if parts[0] == "bodies" and len(parts) == 2 and schemas.get(sid) == "railsim.BodyState":
            bodies[parts[1]] = cid
        elif parts[0] == "wheelsets" and len(parts) == 2 and schemas.get(sid) == "railsim.WheelsetState":
            wheelsets[parts[1]] = cid
        elif (parts[0] == "contacts" and len(parts) == 3 and parts[2] in SIDES
              and schemas.get(sid) == "railsim.WheelContacts"):
            contacts[(parts[1], SIDES.index(parts[2]))] = cid
        elif parts[0] in ("bodies", "wheelsets", "contacts"):
            raise NotFast(f"unexpected channel {topic}")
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
    # a family is either all there or not written at all (scenario output.channels)
    if (bodies and any(b not in bodies for b in body_names)) or \
            (wheelsets and any(w not in wheelsets for w in ws_names)) or \
            (contacts and any((w, s) not in contacts for w in ws_names for s in (0, 1))):
        raise NotFast("missing channels")
    step_ids = [bodies[b] for b in body_names if bodies] + [wheelsets[w] for w in ws_names if wheelsets] + \
               [contacts[(w, s)] for w in ws_names for s in (0, 1) if contacts]
    if not step_ids:
        raise NotFast("no per-step channels")
    nb, nw = len(body_names), len(ws_names)
    maxcid = max(channels) + 1
    kind = np.zeros(maxcid, np.int64)
    index = np.zeros(maxcid, np.int64)
    for i, b in enumerate(body_names):
        if b in bodies:
            kind[bodies[b]], index[bodies[b]] = 1, i
    for j, w in enumerate(ws_names):
        if w in wheelsets:
            kind[wheelsets[w]], index[wheelsets[w]] = 2, j
        for s in (0, 1):
            if (w, s) in contacts:
                kind[contacts[(w, s)]], index[contacts[(w, s)]] = 3, 2 * j + s
    ref = step_ids[0]
    all_counts: dict[int, int] = {cid: 0 for cid in channels}
    for buf, ops, st, lg, nrec in bufs:
        _, ids = _message_ids(buf, ops, st)
        u, c = np.unique(ids, return_counts=True)
        for a, b in zip(u.tolist(), c.tolist()):
            all_counts[a] = all_counts.get(a, 0) + b
    cap = max(all_counts.get(c, 0) for c in step_ids) + 1
    body_arr = np.full((cap, nb, 14), np.nan)
    ws_arr = np.full((cap, nw, len(WHEELSET_COLUMNS)), np.nan)
    con_arr = np.full((NCF, cap, 2 * nw, L.MAXC), np.nan)
    act_arr = np.zeros((cap, 2 * nw, L.MAXC), dtype=np.bool_)
    log_times = np.zeros(cap, np.int64)
    counts = np.zeros(maxcid, np.int64)
    tmp = np.zeros(NCF)
    n_strips = 0
    for buf, ops, st, lg, n in bufs:
        k = _count_strips(buf, ops, st, lg, n, kind, SPEC)
        if k < 0:
            raise NotFast("damaged message")
        n_strips += k
    s_vals = np.zeros((n_strips, L.NSP))
    s_start = np.zeros((cap, 2 * nw, L.MAXC), np.int64)
    s_count = np.zeros((cap, 2 * nw, L.MAXC), np.int64)
    s_cur = np.zeros(1, np.int64)
    for buf, ops, st, lg, n in bufs:
        rc = _decode_chunk(buf, ops, st, lg, n, kind, index, counts, cap, ref, TABLE, SPEC, body_arr, ws_arr,
                           con_arr, act_arr, log_times, tmp, s_vals, s_start, s_count, s_cur)
        if rc != 0:
            raise NotFast("damaged message" if rc == 1 else "more steps than expected")
    per = [int(counts[c]) for c in step_ids]
    n = min(per)
    note = ""
    if max(per) != n:
        note = f"dropped the partial last step ({max(per) - n} step(s) of some channels beyond {n})"
    t = log_times[:n].astype(np.float64) / 1e9
    pose = np.ascontiguousarray(body_arr[:n, :, :7])
    vel = np.ascontiguousarray(body_arr[:n, :, 7:13])
    distance = body_arr[:n, 0, 13].copy() if nb else np.full(n, np.nan)
    ws = ws_arr[:n]
    con = {L.FIELD_NAMES[L.ACTIVE]: act_arr[:n].reshape(n, nw, 2, L.MAXC)}
    for c, k in enumerate(k for k in STORED_CONTACT_FIELDS if k != L.ACTIVE):
        con[L.FIELD_NAMES[k]] = con_arr[c, :n].reshape(n, nw, 2, L.MAXC)
    strips = R.PatchStrips.from_ragged(s_vals[:int(s_cur[0])], s_start[:n].reshape(n, nw, 2, L.MAXC),
                                       s_count[:n].reshape(n, nw, 2, L.MAXC))

    stop_reason = stop_message = None
    if stop_ch is not None:
        last = None
        for buf, ops, st, lg, nrec in bufs:
            rows, ids = _message_ids(buf, ops, st)
            hit = rows[ids == stop_ch]
            if hit.size:
                r = hit[-1]
                last = buf[st[r] + _MSG_HEADER:st[r] + lg[r]].tobytes()
        if last is not None:
            m = S.StopReason.FromString(last)
            stop_reason, stop_message = m.reason, m.message
    chans = [R.ChannelInfo(topic=topic, schema=schemas.get(sid, ""), message_count=int(all_counts.get(cid, 0)),
                           encoding=enc, id=cid, metadata=dict(meta))
             for cid, (topic, sid, enc, meta) in sorted(channels.items())]
    return R.RunData(
        path=path, t=t, distance=distance, body_names=body_names, body_pose=pose, body_vel=vel,
        wheelset_names=ws_names, wheelsets=ws, contacts=con, metadata=metadata.get("railsim", {}),
        layout=layout, summary=R._decode_json(metadata.get("summary", {})),
        stop_reason=stop_reason, stop_message=stop_message, truncated=False, note=note, channels=chans,
        bytes_read=size, file_size=size, strips=strips)


def read_for_replay(path, reader: str = "auto") -> tuple:
    """(RunData, reader name) of ``path``.

    ``reader``: ``"auto"`` (the fast decoder for complete files, else ``read_run``), ``"fast"``
    (raises :class:`NotFast` where it does not apply) or ``"read_run"``.
    """
    from railsim.results import read_run

    path = str(path)
    if reader == "read_run":
        return read_run(path), "read_run"
    try:
        return fast_read(path), "fast"
    except NotFast:
        if reader == "fast":
            raise
        return read_run(path), "read_run"


__all__ = ["NotFast", "fast_read", "read_for_replay", "tables"]
