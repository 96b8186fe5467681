"""The replay's parts: decoder tables from the schema, partial files and channel families, the
vehicle from the run's metadata, colours, arrows, the contact views, the one quaternion conversion.

Real runs (the short seed-001 run of ``test_replay``) and files rewritten from them with
:class:`railsim.results.RunWriter`; the .rrd read back with Rerun's own reader.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from railsim.results import RunWriter, read_run
from railsim.results import schema as S

from tests.replay.test_replay import _chunks, _rows, _verify, no_home_writes, short_run  # noqa: F401


def _rewrite(run, path, *, metadata=None, channels=None, chunk_size=None):
    con = np.nan_to_num(run.contact_array())
    kw = {"channels": channels} if channels is not None else {}
    if chunk_size is not None:
        kw["chunk_size"] = chunk_size
    with RunWriter(path, metadata=run.metadata if metadata is None else metadata, body_names=run.body_names,
                   wheelset_names=run.wheelset_names, **kw) as w:
        for k in range(run.n_steps):
            w.write_step(run.t[k], run.distance[k], np.nan_to_num(run.body_pose[k]), np.nan_to_num(run.body_vel[k]),
                         con[k], np.nan_to_num(run.wheelsets[k]))
    return path


def _static(chunks, entity, column):
    for c in chunks:
        if c.entity_path == entity and c.is_static:
            rb = c.to_record_batch()
            if column in rb.schema.names:
                return rb.column(column).to_pylist()[0]
    return None


# ---------------------------------------------------------------------------- decoder
def test_decoder_tables_follow_the_schema():
    """Every column of the decoding tables sits at the field number the schema gives the field."""
    from railsim.contact import layout as L
    from railsim.replay.decoder import tables
    from railsim.results.writer import STORED_CONTACT_FIELDS

    tab, spec, ncf = tables()
    assert ncf == len(STORED_CONTACT_FIELDS) - 1
    f = lambda msg, name: msg.DESCRIPTOR.fields_by_name[name].number  # noqa: E731
    slot, strips, contacts, n_con, n_strip, n_body, n_ws = spec.tolist()
    assert (slot, strips, contacts) == (f(S.Contact, "slot"), f(S.Contact, "strips"), f(S.WheelContacts, "contacts"))
    assert tab[n_body, f(S.BodyState, "distance")] == 13
    assert tab[n_ws, f(S.WheelsetState, "station")] == 0
    assert tab[n_strip, f(S.PatchStrip, "p0")] == L.SP_P0
    assert tab[n_con, f(S.Contact, "penetration")] == ncf - 1
    # nested: BodyState.orientation -> Quaternion w -> pose column 3 (w first)
    node = -2 - tab[n_body, f(S.BodyState, "orientation")]
    assert tab[node, f(S.Quaternion, "w")] == 3 and tab[node, f(S.Quaternion, "x")] == 4
    # the normal-force vector of a contact is not read (its magnitude is)
    assert tab[n_con, f(S.Contact, "normal_force")] == -1


@pytest.mark.parametrize("families", [("wheelsets", "contacts"), ("bodies",), ("bodies", "wheelsets")])
def test_runs_with_some_channels(short_run, tmp_path, families):
    """A run written with only some channel families: the fast reader = read_run, and the replay has
    both timelines (without bodies the distance comes from the leading wheelset's station)."""
    from railsim.replay import read_for_replay, replay

    run = read_run(short_run)
    p = _rewrite(run, tmp_path / "some.mcap", channels=list(families))
    fast, how = read_for_replay(p)
    ref = read_run(p)
    assert how == "fast" and ref.n_steps == run.n_steps
    for k in ("t", "distance", "body_pose", "body_vel", "wheelsets"):
        assert np.array_equal(getattr(fast, k), getattr(ref, k), equal_nan=True), k
    for k in ref.contacts:
        assert np.array_equal(fast.contacts[k], ref.contacts[k], equal_nan=True), k
    rep = replay(p, save=tmp_path / "some.rrd")
    assert rep.frames == run.n_steps
    chunks = _chunks(tmp_path / "some.rrd")
    timelines = set()
    for c in chunks:
        if c.entity_path == "/plots/ws1/angle_of_attack" and not c.is_static:
            timelines |= set(c.timeline_names)
    assert timelines == {"sim_time", "distance_mm"}
    if "bodies" not in families:
        assert any("distance from the station" in w for w in rep.warnings)
        vals, _ = _rows(chunks, "/plots/ws1/angle_of_attack", "Scalars:scalars")
        assert len(vals) == run.n_steps
        dist = None
        for c in chunks:
            if c.entity_path == "/plots/ws1/angle_of_attack" and not c.is_static:
                dist = np.asarray(c.to_record_batch().column("distance_mm").to_pylist(), float)
        np.testing.assert_allclose(dist[-1] * 1e-3, run.distance[-1], atol=2e-3)
        assert rep.follow == "/world/contacts/ws1/left/points"
    else:
        assert rep.follow == "/world/bodies/carbody/geometry"
    if "contacts" in families:
        assert "/contact/ws1/left/points" in rep.entity_paths
    _verify(tmp_path / "some.rrd", tmp_path)


def test_partial_file_of_a_killed_run(short_run, tmp_path):
    """``railsim replay X.mcap`` of a killed run: X.mcap is not there, X.mcap.partial (cut) is."""
    from railsim.replay import replay

    run = read_run(short_run)
    full = _rewrite(run, tmp_path / "full.mcap", chunk_size=4096)
    part = tmp_path / "run.mcap.partial"
    part.write_bytes(full.read_bytes()[: int(full.stat().st_size * 0.6)])
    ref = read_run(part)
    assert ref.truncated and 0 < ref.n_steps < run.n_steps
    rep = replay(tmp_path / "run.mcap", save=tmp_path / "run.rrd")
    assert rep.path == str(part) and rep.truncated and rep.reader == "read_run" and rep.frames == ref.n_steps
    assert any(".partial" in w for w in rep.warnings)
    tr, _ = _rows(_chunks(tmp_path / "run.rrd"), "/world/bodies/carbody", "Transform3D:translation")
    assert len(tr) == ref.n_steps
    # given by its own name, too
    rep = replay(part, save=tmp_path / "run2.rrd")
    assert rep.frames == ref.n_steps and not any(".partial" in w for w in rep.warnings)
    # a run without a single complete step is still a recording (no timeline data)
    head = tmp_path / "head.mcap.partial"
    head.write_bytes(full.read_bytes()[:300])
    rep = replay(tmp_path / "head.mcap", save=tmp_path / "head.rrd")
    assert rep.frames == 0 and rep.truncated


# ---------------------------------------------------------------------------- the vehicle from the metadata
def test_carbody_and_radius_come_from_the_metadata(short_run, tmp_path):
    """Renamed bodies and another wheel radius in the vehicle description: the replay follows the
    drive body (not a name guess) and draws wheels of the described radius."""
    from railsim.replay import replay

    run = read_run(short_run)
    veh = yaml.safe_load(run.metadata["vehicle"])
    ren = {"carbody": "body_a", "bogie_front": "frame_1", "bogie_rear": "frame_2"}

    def rename(x):
        return ren.get(x, x)

    for b in veh["bodies"]:
        b["name"] = rename(b["name"])
    veh["drive_body"] = rename(veh.get("drive_body") or "carbody")
    for e in veh["elements"]:
        e["bodies"] = [rename(x) for x in e["bodies"]]
    for w in veh["wheelsets"]:
        w["nominal_radius"] = 0.43
    meta = {**run.metadata, "vehicle": yaml.safe_dump(veh, sort_keys=False)}
    p = tmp_path / "renamed.mcap"
    con = np.nan_to_num(run.contact_array())
    names = [rename(b) for b in run.body_names]
    with RunWriter(p, metadata=meta, body_names=names, wheelset_names=run.wheelset_names) as w:
        for k in range(run.n_steps):
            w.write_step(run.t[k], run.distance[k], run.body_pose[k], run.body_vel[k], con[k], run.wheelsets[k])
    rep = replay(p, save=tmp_path / "r.rrd")
    assert rep.follow == "/world/bodies/body_a/geometry" and rep.leading == "ws1" and rep.warnings == []
    chunks = _chunks(tmp_path / "r.rrd")
    # carbody and bogie frames: outlines in their colours, the bogie frames see-through
    from railsim.replay import style

    def rgba(c):
        return (c[0] << 24) | (c[1] << 16) | (c[2] << 8) | 255

    assert _static(chunks, "/world/bodies/body_a/geometry", "Boxes3D:colors") == [rgba(style.COL["carbody"])]
    for b in ("frame_1", "frame_2"):
        assert _static(chunks, f"/world/bodies/{b}/geometry", "Boxes3D:colors") == [rgba(style.COL["bogie"])]
        fill = _static(chunks, f"/world/bodies/{b}/geometry", "Boxes3D:fill_mode")
        assert fill == _static(chunks, "/world/bodies/body_a/geometry", "Boxes3D:fill_mode")
        assert fill != _static(chunks, "/world/track/sleepers", "Boxes3D:fill_mode")   # outline, not solid
    v = np.array(_static(chunks, "/world/bodies/ws1/geometry", "Mesh3D:vertex_positions"))
    r = np.hypot(v[:, 0], v[:, 2])
    # tread radius around the tape circle: 0.43 m (the flange reaches about 30 mm more)
    assert 0.425 < np.median(r[r > 0.4]) < 0.445 and r.max() < 0.43 + 0.04


# ---------------------------------------------------------------------------- what is drawn
@pytest.fixture(scope="module")
def short_rrd(short_run, tmp_path_factory):
    from railsim.replay import replay

    d = tmp_path_factory.mktemp("rrd")
    rep = replay(short_run, save=d / "r.rrd")
    return rep, _chunks(d / "r.rrd")


def test_one_colour_per_wheelset(short_rrd):
    """Every plot of a wheelset in its colour; left and right wheels in shades of it, told apart."""
    from railsim.replay import style

    rep, chunks = short_rrd
    run_ws = ["ws1", "ws2", "ws3", "ws4"]
    seen = {}
    for j, w in enumerate(run_ws):
        base = style.wheelset_color(j)
        for q in ("lateral_displacement", "angle_of_attack"):
            c = _static(chunks, f"/plots/{w}/{q}", "SeriesLines:colors")[0]
            assert c >> 8 == (base[0] << 16 | base[1] << 8 | base[2])
        for s in ("left", "right"):
            for q in ("YQ", "Q", "Y", "xi", "eta", "phi"):
                c = _static(chunks, f"/plots/{w}/{s}/{q}", "SeriesLines:colors")[0] >> 8
                seen.setdefault((w, s), set()).add(c)
        assert len(seen[(w, "left")]) == 1 and len(seen[(w, "right")]) == 1
        assert seen[(w, "left")] != seen[(w, "right")]
        axle = _static(chunks, f"/world/bodies/{w}/axle", "Cylinders3D:colors")[0] >> 8
        assert axle == (base[0] << 16 | base[1] << 8 | base[2])
    colours = [next(iter(seen[(w, s)])) for w in run_ws for s in ("left", "right")]
    assert len(set(colours)) == 8


def test_force_arrows_start_at_the_contact_and_point_away_from_the_wheel(short_run, short_rrd):
    run = read_run(short_run)
    rep, chunks = short_rrd
    pts, _ = _rows(chunks, "/world/contacts/ws1/left/points", "Points3D:positions")
    org, _ = _rows(chunks, "/world/contacts/ws1/left/normal_force", "Arrows3D:origins")
    vec, _ = _rows(chunks, "/world/contacts/ws1/left/normal_force", "Arrows3D:vectors")
    k = run.n_steps - 1
    ws = run.body_pose[k, run.body("ws1"), :3]
    for p, o, v in zip(pts[k], org[k], vec[k]):
        np.testing.assert_allclose(o, p, atol=1e-6)
        p, v = np.array(p), np.array(v)
        assert v[2] < 0                                     # tread contact: down, into the rail
        assert np.linalg.norm(p + v - ws) > np.linalg.norm(p - ws)  # away from the axle centre


def test_contact_views_of_the_leading_wheelset(short_run, short_rrd):
    from railsim.replay.contact_view import PLAN_DEPTH

    run = read_run(short_run)
    rep, chunks = short_rrd
    assert rep.leading == "ws1"
    n = run.n_steps
    for s, side in enumerate(("left", "right")):
        base = f"/contact/ws1/{side}"
        wheel, _ = _rows(chunks, f"{base}/wheel", "LineStrips2D:strips")
        pts, _ = _rows(chunks, f"{base}/points", "Points2D:positions")
        plans, _ = _rows(chunks, f"{base}/patch_plan", "LineStrips2D:strips")
        assert len(wheel) == len(pts) == len(plans) == n
        rail = np.array(_static(chunks, f"{base}/rail", "LineStrips2D:strips")[0])
        act = run.contacts["active"][:, 0, s]
        assert [len(x) for x in pts] == act.sum(axis=1).tolist() == [len(x) for x in plans]
        k = n - 1
        prof = np.array(wheel[k][0])
        for p in pts[k]:
            # the contact point lies on the rail head and on the wheel profile (within 1 mm)
            assert np.min(np.linalg.norm(rail - p, axis=1)) < 3.0
            near = prof[np.argsort(np.abs(prof[:, 0] - p[0]))[:2]]
            assert abs(np.mean(near[:, 1]) - p[1]) < 1.0
        for plan in plans[k]:
            pl = np.array(plan)
            # magnified plan below the rail: 5 x (2 a) high, drawn around the axle line
            c = run.contacts
            slot = np.nonzero(act[k])[0][0]
            a = c["a"][k, 0, s, slot]
            assert (pl[:, 1].max() - pl[:, 1].min()) == pytest.approx(2 * 5 * a * 1e3, rel=0.02)
            assert abs(pl[:, 1].mean() - (PLAN_DEPTH - 5 * c["x"][k, 0, s, slot]) * 1e3) < 0.5


def test_frames_quaternions_match_scipy_and_the_simulation():
    """railsim.frames.quaternions: the one conversion, used by the simulation's output and the replay."""
    from scipy.spatial.transform import Rotation

    from railsim.frames import quaternions, quaternions_of

    R = Rotation.random(300, random_state=7)
    mats = np.concatenate([R.as_matrix(), Rotation.from_rotvec(np.pi * 0.999 * np.eye(3)).as_matrix()])
    q = np.zeros((len(mats), 4))
    quaternions(mats, q)
    import railsim.simulate

    assert railsim.simulate.quaternions is quaternions
    back = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()
    np.testing.assert_allclose(back, mats, atol=1e-12)
    xyzw = quaternions_of(mats.reshape(3, -1, 3, 3), scalar_last=True)
    assert xyzw.shape == (3, len(mats) // 3, 4)
    np.testing.assert_array_equal(xyzw.reshape(-1, 4), q[:, [1, 2, 3, 0]])


def test_benchmark_module_imports():
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_replay", Path(__file__).parents[2] / "benchmarks" /
                                                  "bench_replay.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert callable(mod.main) and callable(mod.write_synthetic_run)
