"""Results MCAP files end to end with the real mcap library (no mocks)."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from google.protobuf import descriptor_pb2
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from railsim.contact import layout as L
from railsim.errors import RailsimInputError
from railsim.results import RunWriter, channels, info_text, read_run
from railsim.results.writer import STORED_CONTACT_FIELDS

ROOT = Path(__file__).resolve().parents[2]
DT = 1e-3
BODIES = ["carbody", "bogie_front"]
WHEELSETS = ["ws1", "ws2"]


def make_data(seed: int, n: int, nb: int = len(BODIES), nw: int = len(WHEELSETS)):
    """Random step data: t, distance, pose, vel, contacts, wheelsets (deterministic in seed)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    dist = 30.0 * t
    pose = rng.normal(size=(n, nb, 7))
    vel = rng.normal(size=(n, nb, 6))
    con = rng.normal(size=(n, nw, 2, L.MAXC, L.NF))
    con[..., L.ACTIVE] = (rng.random((n, nw, 2, L.MAXC)) < 0.6).astype(float)
    ws = rng.normal(size=(n, nw, 10))
    return t, dist, pose, vel, con, ws


def write_run(path, data, *, close=True, chunk_size=256 * 1024, stop="completed", summary=None):
    t, dist, pose, vel, con, ws = data
    w = RunWriter(path, metadata={"scenario": "name: test\nspeed: 30\n", "git": "abc123"},
                  body_names=BODIES[:pose.shape[1]], wheelset_names=WHEELSETS[:ws.shape[1]],
                  chunk_size=chunk_size)
    for k in range(len(t)):
        w.write_step(t[k], dist[k], pose[k], vel[k], con[k], ws[k])
    if close:
        w.close(stop, summary if summary is not None else {"max_YQ": np.float64(0.42), "derailed": False})
    return w


def assert_prefix(run, data, n=None):
    """The run's arrays equal the first ``run.n_steps`` (or ``n``) steps of ``data``."""
    t, dist, pose, vel, con, ws = data
    k = run.n_steps if n is None else n
    assert run.n_steps == k
    if k == 0 and run.body_pose.shape[1] == 0:  # cut before the layout record: no names known
        return
    np.testing.assert_allclose(run.t, t[:k], atol=1e-12)
    np.testing.assert_array_equal(run.distance, dist[:k])
    np.testing.assert_array_equal(run.body_pose, pose[:k])
    np.testing.assert_array_equal(run.body_vel, vel[:k])
    np.testing.assert_array_equal(run.wheelsets, ws[:k])
    ca = run.contact_array()
    act = con[:k, ..., L.ACTIVE] > 0.5
    np.testing.assert_array_equal(run.contacts["active"], act)
    f = list(STORED_CONTACT_FIELDS)
    np.testing.assert_array_equal(ca[act][:, f], con[:k][act][:, f])
    assert np.isnan(ca[~act][:, 1:]).all()


def test_round_trip(tmp_path):
    data = make_data(1, 300)
    path = tmp_path / "run.mcap"
    write_run(path, data)
    run = read_run(path)
    assert not run.truncated and run.note == ""
    assert_prefix(run, data, 300)
    assert run.body_names == BODIES and run.wheelset_names == WHEELSETS
    assert run.metadata == {"scenario": "name: test\nspeed: 30\n", "git": "abc123"}
    assert run.stop_reason == "completed"
    assert run.summary == {"max_YQ": 0.42, "derailed": False, "steps": 300}
    # the normal force vector is FN * n
    fn = run.contacts["normal_force"]
    assert np.nanmax(np.abs(fn)) > 0


def test_channels_and_counts(tmp_path):
    n = 120
    path = tmp_path / "run.mcap"
    write_run(path, make_data(2, n))
    got = {c.topic: (c.schema, c.message_count) for c in channels(path)}
    want = {"/tf": ("foxglove.FrameTransform", n * len(BODIES)), "/run/stop": ("railsim.StopReason", 1)}
    want.update({f"/bodies/{b}": ("railsim.BodyState", n) for b in BODIES})
    want.update({f"/wheelsets/{w}": ("railsim.WheelsetState", n) for w in WHEELSETS})
    want.update({f"/contacts/{w}/{s}": ("railsim.WheelContacts", n) for w in WHEELSETS for s in ("left", "right")})
    assert got == want
    # the official reader agrees (summary section, statistics, indexes)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary.statistics.message_count == sum(c for _, c in want.values())
    assert sorted(ch.topic for ch in summary.channels.values()) == sorted(want)
    assert summary.statistics.message_start_time == 0
    assert summary.statistics.message_end_time == round((n - 1) * DT * 1e9)


def test_embedded_schemas_are_file_descriptor_sets(tmp_path):
    path = tmp_path / "run.mcap"
    data = make_data(3, 20)
    write_run(path, data)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    schemas = {s.name: s for s in summary.schemas.values()}
    assert set(schemas) == {"foxglove.FrameTransform", "railsim.BodyState", "railsim.WheelsetState",
                            "railsim.WheelContacts", "railsim.StopReason"}
    for s in schemas.values():
        assert s.encoding == "protobuf"
        fds = descriptor_pb2.FileDescriptorSet.FromString(s.data)
        names = [f.name for f in fds.file]
        assert "google/protobuf/timestamp.proto" in names
        for i, f in enumerate(fds.file):  # dependencies come first, each file once
            assert set(f.dependency) <= set(names[:i])
        assert len(set(names)) == len(names)
    fds = descriptor_pb2.FileDescriptorSet.FromString(schemas["foxglove.FrameTransform"].data)
    files = {f.name: f for f in fds.file}
    tf = files["foxglove/FrameTransform.proto"]
    assert tf.package == "foxglove"
    msg = {m.name: m for m in tf.message_type}["FrameTransform"]
    fields = {f.name: (f.number, f.type_name) for f in msg.field}
    assert fields == {"timestamp": (1, ".google.protobuf.Timestamp"), "parent_frame_id": (2, ""),
                      "child_frame_id": (3, ""), "translation": (4, ".foxglove.Vector3"),
                      "rotation": (5, ".foxglove.Quaternion")}
    quat = {m.name: m for m in files["foxglove/Quaternion.proto"].message_type}["Quaternion"]
    assert [(f.name, f.number) for f in quat.field] == [("x", 1), ("y", 2), ("z", 3), ("w", 4)]
    # a generic decoder built only from the embedded schema reads the messages (as viewers do)
    with open(path, "rb") as f:
        tfs = [(m.child_frame_id, m.parent_frame_id, m.rotation.w, m.translation.x)
               for _, _, _, m in make_reader(f, decoder_factories=[DecoderFactory()])
               .iter_decoded_messages(topics=["/tf"])]
    pose = data[2]
    assert len(tfs) == 20 * len(BODIES)
    assert tfs[1] == ("bogie_front", "world", pose[0, 1, 3], pose[0, 1, 0])


def test_close_writes_stop_and_summary_and_is_idempotent(tmp_path):
    path = tmp_path / "run.mcap"
    w = write_run(path, make_data(4, 10), close=False)
    w.close("derailment", {"YQ": 1.3, "at_distance": np.float32(12.5), "series": np.arange(3)})
    w.close("again", {})
    run = read_run(path)
    assert run.stop_reason == "derailment"
    assert run.summary == {"YQ": 1.3, "at_distance": 12.5, "series": [0, 1, 2], "steps": 10}
    assert [c.message_count for c in run.channels if c.topic == "/run/stop"] == [1]
    with pytest.raises(RuntimeError):
        w.write_step(1.0, 0.0, *make_data(4, 1)[2:])


@pytest.mark.parametrize("exc, reason", [(ValueError("bad step"), "exception: ValueError"),
                                         (KeyboardInterrupt(), "interrupted")])
def test_context_manager_stop_reason(tmp_path, exc, reason):
    path = tmp_path / "run.mcap"
    t, dist, pose, vel, con, ws = make_data(5, 5)
    with pytest.raises(type(exc)):
        with RunWriter(path, metadata={}, body_names=BODIES, wheelset_names=WHEELSETS) as w:
            w.summary["last_t"] = 0.004
            for k in range(5):
                w.write_step(t[k], dist[k], pose[k], vel[k], con[k], ws[k])
            raise exc
    run = read_run(path)
    assert run.stop_reason == reason and not run.truncated and run.n_steps == 5
    assert run.summary["last_t"] == 0.004
    if reason.startswith("exception"):
        assert run.stop_message == "bad step"


def test_chunks_reach_the_file_while_running(tmp_path):
    path = tmp_path / "run.mcap"
    data = make_data(6, 400)
    w = write_run(path, data, close=False, chunk_size=16 * 1024)
    run = read_run(path)  # the writer is still open
    assert run.truncated and "not closed" in run.note
    assert 0 < run.n_steps < 400
    assert_prefix(run, data)
    w.close("completed", {})
    assert read_run(path).n_steps == 400


_CHILD = textwrap.dedent("""
    import os, sys, time
    sys.path.insert(0, {root!r})
    from tests.results.test_mcap import make_data, write_run
    write_run({path!r}, make_data(7, {n}), close=False, chunk_size=16 * 1024)
    if {sigkill}:
        print("ready", flush=True)
        time.sleep(60)
    os._exit(0)
""")


@pytest.mark.parametrize("sigkill", [False, True], ids=["os._exit", "SIGKILL"])
def test_killed_writer_leaves_readable_prefix(tmp_path, sigkill):
    n = 500
    path = str(tmp_path / "killed.mcap")
    code = _CHILD.format(root=str(ROOT), path=path, n=n, sigkill=sigkill)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        if sigkill:
            assert proc.stdout.readline().strip() == "ready"
            os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    run = read_run(path)
    assert run.truncated and "not closed" in run.note
    assert run.stop_reason is None and run.summary == {}
    assert 0 < run.n_steps < n
    assert_prefix(run, make_data(7, n))
    assert run.metadata["git"] == "abc123"
    assert "incomplete" in info_text(path)


def test_truncated_file_reads_prefix(tmp_path):
    n = 400
    data = make_data(8, n)
    full = tmp_path / "full.mcap"
    write_run(full, data, chunk_size=16 * 1024)
    size = full.stat().st_size
    blob = full.read_bytes()
    data_end = blob.rfind(b"\x0f" + (4).to_bytes(8, "little"))  # the DataEnd record
    prev = -1
    for cut in (9, 40, 200, size // 3, size // 2, size - 5000, data_end, data_end + 13, size - 30, size - 1):
        part = tmp_path / f"cut_{cut}.mcap"
        part.write_bytes(blob[:cut])
        run = read_run(part)  # never raises
        assert run.truncated, cut
        assert str(cut) in run.note or f"{run.bytes_read} of {cut}" in run.note
        assert run.bytes_read <= cut
        assert_prefix(run, data)
        assert run.n_steps >= prev  # longer files never give fewer steps
        prev = run.n_steps
        if cut > data_end:
            assert run.n_steps == n and run.stop_reason == "completed" and "summary section" in run.note
    assert 0 < read_run(tmp_path / f"cut_{size // 2}.mcap").n_steps < n


def test_not_mcap_refused(tmp_path):
    bad = tmp_path / "run.mcap"
    bad.write_text("name: not an mcap\n")
    with pytest.raises(RailsimInputError, match=r"run\.mcap: not an MCAP file \(bad magic\)"):
        read_run(bad)
    with pytest.raises(RailsimInputError, match="not an MCAP file"):
        channels(bad)
    with pytest.raises(RailsimInputError, match="no such file"):
        read_run(tmp_path / "missing.mcap")


def test_info_text(tmp_path):
    path = tmp_path / "run.mcap"
    write_run(path, make_data(9, 50), stop="completed", summary={"max_YQ": 0.4242, "note": "ok"})
    text = info_text(path)
    for s in ("/tf", "foxglove.FrameTransform", "/contacts/ws2/right", "100", "stop reason", "completed",
              "max_YQ", "0.4242", "0.049 s", "git", "abc123"):
        assert s in text, s
    assert "incomplete" not in text


def test_write_speed(tmp_path, capsys):
    lines = []
    for nb, nw, n in ((2, 1, 1000), (7, 2, 1000)):
        t, dist, pose, vel, con, ws = make_data(10, n, nb, nw)
        names = [f"b{i}" for i in range(nb)]
        w = RunWriter(tmp_path / f"speed_{nb}.mcap", metadata={}, body_names=names,
                      wheelset_names=[f"w{i}" for i in range(nw)])
        t0 = time.perf_counter()
        for k in range(n):
            w.write_step(t[k], dist[k], pose[k], vel[k], con[k], ws[k])
        w.close("completed", {})
        dt = time.perf_counter() - t0
        lines.append(f"write cost: {dt / n * 1e6:.0f} us/step for {nb} bodies, {nw} wheelset(s)")
    with capsys.disabled():
        print("\n" + "\n".join(lines))


def _expected_messages(data, k):
    """The messages of step k built field by field with the protobuf classes (the reference
    for the writer's fixed-layout encoding)."""
    from railsim.results import schema as S

    t, dist, pose, vel, con, ws = data
    sec, nanos = divmod(round(t[k] * 1e9), 10**9)
    out = {}
    for i, name in enumerate(BODIES):
        x, y, z, qw, qx, qy, qz = pose[k, i]
        m = S.BodyState(name=name, distance=dist[k])
        m.timestamp.seconds, m.timestamp.nanos = sec, nanos
        m.position.x, m.position.y, m.position.z = x, y, z
        m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w = qx, qy, qz, qw
        m.velocity.x, m.velocity.y, m.velocity.z = vel[k, i, :3]
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = vel[k, i, 3:]
        out[f"/bodies/{name}"] = m
        f = S.FrameTransform(parent_frame_id="world", child_frame_id=name)
        f.timestamp.seconds, f.timestamp.nanos = sec, nanos
        f.translation.x, f.translation.y, f.translation.z = x, y, z
        f.rotation.x, f.rotation.y, f.rotation.z, f.rotation.w = qx, qy, qz, qw
        out.setdefault("/tf", []).append(f)
    for j, name in enumerate(WHEELSETS):
        s, lat, aoa, yl, ql, yr, qr, yql, yqr, yaw_rate = ws[k, j]
        m = S.WheelsetState(name=name, station=s, lateral_displacement=lat, angle_of_attack=aoa, yaw_rate=yaw_rate)
        m.timestamp.seconds, m.timestamp.nanos = sec, nanos
        m.left.lateral_force, m.left.vertical_force, m.left.derailment_ratio = yl, ql, yql
        m.right.lateral_force, m.right.vertical_force, m.right.derailment_ratio = yr, qr, yqr
        out[f"/wheelsets/{name}"] = m
        for side, sname in enumerate(("left", "right")):
            wc = S.WheelContacts(wheelset=name, side=sname, station=s)
            wc.timestamp.seconds, wc.timestamp.nanos = sec, nanos
            for slot in range(L.MAXC):
                r = con[k, j, side, slot]
                if r[L.ACTIVE] <= 0.5:
                    continue
                c = wc.contacts.add(slot=slot, y_wheel=r[L.Y_W], y_rail=r[L.Y_R], s_wheel=r[L.S_W],
                                    s_rail=r[L.S_R], contact_angle=r[L.GAMMA], rolling_radius=r[L.R_ROLL],
                                    normal_force_magnitude=r[L.FN], spin_moment=r[L.MZ], penetration=r[L.DELTA])
                c.position.x, c.position.y, c.position.z = r[L.X], r[L.Y], r[L.Z]
                c.normal.x, c.normal.y, c.normal.z = r[L.NX], r[L.NY], r[L.NZ]
                c.normal_force.x, c.normal_force.y, c.normal_force.z = r[L.FN] * r[L.NX], r[L.FN] * r[L.NY], r[L.FN] * r[L.NZ]
                c.creepage.xi, c.creepage.eta, c.creepage.phi = r[L.XI], r[L.ETA], r[L.PHI]
                c.creep_force.fx, c.creep_force.fy = r[L.FX], r[L.FY]
                c.patch.a, c.patch.b, c.patch.p_max = r[L.A], r[L.B], r[L.PMAX]
            out[f"/contacts/{name}/{sname}"] = wc
    return out


def test_messages_equal_protobuf_built_ones(tmp_path):
    """Every message the writer encodes (fixed layout, explicit zeros) decodes, with the official
    MCAP protobuf decoder, to the message built field by field with the protobuf classes."""
    data = make_data(5, 40)
    data[2][3, 0, :] = 0.0  # zeros, which protobuf itself leaves out
    data[4][4, 0, 0, 0, :] = 0.0
    data[4][4, 0, 0, 0, L.ACTIVE] = 1.0
    path = tmp_path / "run.mcap"
    write_run(path, data)
    n = 0
    with open(path, "rb") as f:
        for _, channel, message, decoded in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages():
            if channel.topic == "/run/stop":
                continue
            k = round(message.log_time * 1e-9 / DT)
            want = _expected_messages(data, k)[channel.topic]
            if channel.topic == "/tf":
                want = want[BODIES.index(decoded.child_frame_id)]
            # the decoder's class is built from the file's own schema: compare by content
            assert type(want).FromString(decoded.SerializeToString()) == want, channel.topic
            assert type(want).FromString(message.data) == want, channel.topic
            n += 1
    assert n == 40 * (2 * len(BODIES) + len(WHEELSETS) * 3)
