"""Patch strips in the results file: real runs of the strip normal models, real mcap/protobuf."""

from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from railsim.contact import layout as L
from railsim.results import RunWriter, info_text, read_run
from railsim.results.writer import encode_strips

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"
MODELS = ("kik_piotrowski", "curved_patch")


@pytest.fixture(scope="module")
def strip_runs(tmp_path_factory):
    """Short real runs (3 m) of seed 001's wagon with the two strip models."""
    from railsim.simulate import run_scenario

    d = tmp_path_factory.mktemp("strips")
    out = {}
    for m in MODELS:
        p = d / f"{m}.mcap"
        s = run_scenario(SCEN, p, ["distance=3", f"contact.normal_model={m}"])
        assert s["stop_reason"] == "completed", s
        out[m] = p
    return out


def _active_contacts(run):
    return list(zip(*np.nonzero(run.contacts["active"])))


@pytest.mark.parametrize("model", MODELS)
def test_strips_of_active_contacts_carry_the_normal_force(strip_runs, model):
    run = read_run(strip_runs[model])
    assert run.n_steps > 10 and run.metadata["normal_model"] == model
    act = run.contacts["active"]
    cnt = run.strips.count
    assert np.all(cnt[~act] == 0)                 # only active contacts have strips
    assert np.all(cnt[act] > 0) and np.all(cnt <= L.MAXSTRIP)
    assert run.strips.total == int(cnt.sum())
    assert np.array_equal(run.contact_array()[..., L.NSTRIP][act], cnt[act])
    for k, j, s, c in _active_contacts(run):
        rows = run.patch_strips(k, run.wheelset_names[j], ("left", "right")[s], c)
        assert rows.shape == (cnt[k, j, s, c], L.NSP)
        fn = run.contacts["normal_force"][k, j, s, c]
        f = rows[:, L.SP_FN]
        assert np.all(f >= 0) and np.all(rows[:, L.SP_W] > 0) and np.all(rows[:, L.SP_XL] >= 0)
        assert np.allclose(np.hypot(rows[:, L.SP_NY], rows[:, L.SP_NZ]), 1.0, atol=1e-12)
        # the contact's force is the VECTOR sum of the strip forces along their own normals
        vec = np.array([np.sum(f * rows[:, L.SP_NY]), np.sum(f * rows[:, L.SP_NZ])])
        assert abs(np.hypot(*vec) - fn) <= 1e-9 * fn, (k, j, s, c)
        n_c = np.array([run.contacts["n_y"][k, j, s, c], run.contacts["n_z"][k, j, s, c]])
        assert np.allclose(vec / fn, n_c, atol=1e-9)
        if model == "kik_piotrowski":  # one plane: strip normals all equal, so the sum is scalar too
            assert abs(f.sum() - fn) <= 1e-9 * fn
        # strip centres lie across the patch around the contact point
        y0 = run.contacts["y"][k, j, s, c]
        assert rows[:, L.SP_PY].min() - 1e-9 <= y0 <= rows[:, L.SP_PY].max() + 1e-9
        assert np.all(np.abs(rows[:, L.SP_XC] - run.contacts["x"][k, j, s, c]) < 0.02)


def test_generic_decoder_reads_the_strips(strip_runs):
    """The hand-packed strip records decode with a decoder built only from the embedded schema."""
    path = strip_runs["curved_patch"]
    run = read_run(path)
    with open(path, "rb") as f:
        msgs = [m for _, _, _, m in make_reader(f, decoder_factories=[DecoderFactory()])
                .iter_decoded_messages(topics=["/contacts/ws1/left"])]
    assert len(msgs) == run.n_steps
    j = run.wheelset("ws1")
    for k in (0, run.n_steps // 2, run.n_steps - 1):
        for c in msgs[k].contacts:
            rows = run.strips.of(k, j, 0, c.slot)
            got = np.array([(q.u, q.width, q.half_length, q.position.x, q.position.y, q.position.z, q.normal.y,
                             q.normal.z, q.penetration, q.p0, q.normal_force, q.fx, q.fy) for q in c.strips])
            assert np.array_equal(got, rows)
            assert all(q.normal.x == 0.0 for q in c.strips)


def _random_step(rng, nw):
    con = rng.normal(size=(nw, 2, L.MAXC, L.NF))
    con[..., L.ACTIVE] = (rng.random((nw, 2, L.MAXC)) < 0.6).astype(float)
    con[..., L.NSTRIP] = rng.integers(0, L.MAXSTRIP + 1, size=(nw, 2, L.MAXC))
    con[0, 0, 0, L.NSTRIP] = np.nan          # a NaN count writes no strips
    con[0, 0, 0, L.ACTIVE] = 1.0
    strips = rng.normal(size=(nw, 2, L.NSTRIPS_WHEEL, L.NSP))
    return con, strips


def test_round_trip_random_strips(tmp_path):
    rng = np.random.default_rng(3)
    nw, n = 2, 40
    steps = [_random_step(rng, nw) for _ in range(n)]
    path = tmp_path / "r.mcap"
    with RunWriter(path, metadata={}, body_names=["car"], wheelset_names=["ws1", "ws2"], chunk_size=8192) as w:
        for k, (con, strips) in enumerate(steps):
            w.write_step(k * 1e-3, 0.0, np.zeros((1, 7)), np.zeros((1, 6)), con, np.zeros((nw, 10)), strips)
    run = read_run(path)
    assert run.n_steps == n
    for k, (con, strips) in enumerate(steps):
        for j in range(nw):
            for s in range(2):
                for c in range(L.MAXC):
                    got = run.strips.of(k, j, s, c)
                    m = con[j, s, c, L.NSTRIP]
                    if con[j, s, c, L.ACTIVE] <= 0.5 or not m == m:
                        assert got.shape[0] == 0
                        continue
                    want = strips[j, s, L.STRIP0[c]:L.STRIP0[c] + int(m)]
                    assert np.array_equal(got, want)
    # strip_array / contact_array give back the writer's input for the written strips
    sa = run.strip_array()
    ca = run.contact_array()
    back = tmp_path / "back.mcap"
    with RunWriter(back, metadata={}, body_names=["car"], wheelset_names=["ws1", "ws2"]) as w:
        for k in range(n):
            w.write_step(k * 1e-3, 0.0, np.zeros((1, 7)), np.zeros((1, 6)), np.nan_to_num(ca[k]),
                         np.zeros((nw, 10)), sa[k])
    again = read_run(back)
    assert np.array_equal(again.strips.values, run.strips.values)
    assert np.array_equal(again.strips.count, run.strips.count)
    # the wrong shape is refused; no strips argument writes none (old callers)
    w = RunWriter(tmp_path / "x.mcap", metadata={}, body_names=["car"], wheelset_names=["ws1", "ws2"])
    with pytest.raises(ValueError, match="strips shape"):
        w.write_step(0.0, 0.0, np.zeros((1, 7)), np.zeros((1, 6)), steps[0][0], np.zeros((nw, 10)),
                     np.zeros((nw, 2, 5, L.NSP)))
    w.write_step(0.0, 0.0, np.zeros((1, 7)), np.zeros((1, 6)), steps[0][0], np.zeros((nw, 10)))
    w.close("completed", {})
    old = read_run(tmp_path / "x.mcap")
    assert old.n_steps == 1 and old.strips.total == 0 and old.strips.count.shape == (1, nw, 2, L.MAXC)
    assert old.patch_strips(0, "ws1", "left", 0).shape == (0, L.NSP)


def test_encode_strips_is_protobuf():
    from railsim.results import schema as S

    rows = np.arange(3 * L.NSP, dtype=float).reshape(3, L.NSP) - 7.5
    c = S.Contact.FromString(encode_strips(rows))
    assert len(c.strips) == 3
    q = c.strips[2]
    r = rows[2]
    assert (q.u, q.width, q.half_length, q.penetration, q.p0, q.normal_force, q.fx, q.fy) == \
        (r[L.SP_U], r[L.SP_W], r[L.SP_XL], r[L.SP_DELTA], r[L.SP_P0], r[L.SP_FN], r[L.SP_FX], r[L.SP_FY])
    assert (q.position.x, q.position.y, q.position.z, q.normal.y, q.normal.z) == \
        (r[L.SP_XC], r[L.SP_PY], r[L.SP_PZ], r[L.SP_NY], r[L.SP_NZ])


def test_cut_strip_file_reads_a_consistent_prefix(strip_runs, tmp_path):
    full = read_run(strip_runs["kik_piotrowski"])
    small = tmp_path / "small.mcap"
    with RunWriter(small, metadata=full.metadata, body_names=full.body_names, wheelset_names=full.wheelset_names,
                   chunk_size=16 * 1024) as w:
        ca, sa = np.nan_to_num(full.contact_array()), full.strip_array()
        for k in range(full.n_steps):
            w.write_step(full.t[k], full.distance[k], full.body_pose[k], full.body_vel[k], ca[k],
                         full.wheelsets[k], sa[k])
    blob = small.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(blob[:len(blob) // 2])
    run = read_run(cut)
    n = run.n_steps
    assert run.truncated and 0 < n < full.n_steps
    assert np.array_equal(run.strips.count, full.strips.count[:n])
    m = int(full.strips.count[:n].sum())
    assert np.array_equal(run.strips.values, full.strips.values[:m])


def test_info_of_a_strip_run(strip_runs):
    text = info_text(strip_runs["kik_piotrowski"])
    assert "/contacts/ws1/right" in text and "railsim.WheelContacts" in text and "completed" in text
