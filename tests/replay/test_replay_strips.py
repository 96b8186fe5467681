"""Strip patches in the replay: fast decoder = read_run on strip files, patch geometry, .rrd entities.

Real runs (Kik-Piotrowski, curved patch) of a short track; Rerun writes nothing to the home
folder (HOME and XDG folders in the test's tmp folder, CI set); no viewer is spawned.
"""

from pathlib import Path

import numpy as np
import pytest

from railsim.contact import layout as L
from railsim.results import RunWriter, read_run
from railsim.results import schema as S
from railsim.results.writer import encode_strips

from tests.replay.test_replay import _chunks, _rows, _verify, no_home_writes  # noqa: F401 (autouse fixture)

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"
MODELS = ("kik_piotrowski", "curved_patch")


@pytest.fixture(scope="module")
def strip_runs(tmp_path_factory):
    from railsim.simulate import run_scenario

    d = tmp_path_factory.mktemp("strip_runs")
    out = {}
    for m in MODELS:
        p = d / f"{m}.mcap"
        run_scenario(SCEN, p, ["distance=3", f"contact.normal_model={m}"])
        out[m] = p
    return out


@pytest.mark.parametrize("model", MODELS)
def test_fast_reader_matches_read_run_with_strips(strip_runs, model):
    from railsim.replay import read_for_replay

    fast, how = read_for_replay(strip_runs[model])
    ref = read_run(strip_runs[model])
    assert how == "fast" and ref.strips.total > 0
    for k in ("values", "start", "count"):
        assert np.array_equal(getattr(fast.strips, k), getattr(ref.strips, k)), k
    for k in ref.contacts:
        assert np.array_equal(fast.contacts[k], ref.contacts[k], equal_nan=True), k
    for k in ("t", "distance", "body_pose", "body_vel", "wheelsets"):
        assert np.array_equal(getattr(fast, k), getattr(ref, k), equal_nan=True), k


def _varint(v: int) -> bytes:
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


def _unknown_fields() -> bytes:
    """Fields 40-43 (not in the schema) of every wire type the decoder must skip."""
    return (_varint(40 << 3 | 0) + _varint(300) + _varint(41 << 3 | 1) + bytes(range(8))
            + _varint(42 << 3 | 2) + _varint(5) + b"hello" + _varint(43 << 3 | 5) + bytes(4))


def test_fast_decoder_skips_unknown_fields():
    """Unknown fields (a later schema) inside WheelContacts, Contact and PatchStrip are skipped."""
    from railsim.replay import decoder as D

    TAB, SPEC, NCF = D.tables()

    rng = np.random.default_rng(5)
    rows = rng.normal(size=(4, L.NSP))
    c = S.Contact(slot=1, y_wheel=0.003, contact_angle=0.2, normal_force_magnitude=5e4, penetration=1e-4)
    c.position.x, c.position.y, c.normal.z, c.creep_force.fy, c.patch.a = 1e-3, 0.75, 1.0, 123.0, 5e-3
    head = S.WheelContacts(wheelset="ws1", side="left", station=12.0).SerializeToString()
    ext = _unknown_fields()

    def wheel(contact_body: bytes, extra: bytes) -> np.ndarray:
        return np.frombuffer(head + extra + b"\x2a" + _varint(len(contact_body)) + contact_body + extra, np.uint8)

    plain = c.SerializeToString() + encode_strips(rows)
    # the unknown fields also inside each strip record (its length grows)
    strips_ext = b"".join(b"\x8a\x01" + _varint(len(rec[3:]) + len(ext)) + rec[3:] + ext
                          for rec in (encode_strips(rows[i:i + 1]) for i in range(4)))
    odd = ext + c.SerializeToString() + ext + strips_ext + ext
    assert len(S.Contact.FromString(odd).strips) == 4  # protobuf itself agrees on the content
    out = []
    for buf in (wheel(plain, b""), wheel(odd, ext)):
        cons = np.full((NCF, 1, 1, L.MAXC), np.nan)
        acts = np.zeros((1, 1, L.MAXC), np.bool_)
        svals = np.zeros((4, L.NSP))
        sstart = np.zeros((1, 1, L.MAXC), np.int64)
        scount = np.zeros((1, 1, L.MAXC), np.int64)
        scur = np.zeros(1, np.int64)
        ok = D._contacts(buf, 0, buf.shape[0], TAB, SPEC, cons, acts, 0, 0, np.zeros(NCF), svals, sstart, scount,
                         scur)
        assert ok
        out.append((cons, acts, svals, scount))
    (c0, a0, s0, n0), (c1, a1, s1, n1) = out
    assert np.array_equal(c0, c1, equal_nan=True) and np.array_equal(a0, a1) and a0[0, 0, 1]
    assert np.array_equal(s0, rows) and np.array_equal(s1, rows) and n1[0, 0, 1] == 4
    assert c1[12, 0, 0, 1] == 5e4 and c1[0, 0, 0, 1] == 0.003  # normal force, y_wheel
    # a group (wire type 3) is not skippable: the decoder says so and read_run takes over
    bad = wheel(plain + _varint(44 << 3 | 3), b"")
    assert not D._contacts(bad, 0, bad.shape[0], TAB, SPEC, cons, acts, 0, 0, np.zeros(NCF), np.zeros((4, L.NSP)),
                           sstart, scount, np.zeros(1, np.int64))


def test_strip_patch_geometry():
    """An elliptic patch cut in strips: closed outline, mesh area pi a b, step-local triangles."""
    from railsim.replay.geometry import strip_patches

    a, b, m = 5e-3, 10e-3, 40
    w = 2 * b / m
    yc = -b + w * (np.arange(m) + 0.5)
    one = np.zeros((m, L.NSP))
    one[:, L.SP_U] = yc
    one[:, L.SP_W] = w
    one[:, L.SP_XL] = a * np.sqrt(1 - (yc / b) ** 2)
    one[:, L.SP_XC] = 1e-3
    one[:, L.SP_PY] = 0.75 + yc
    one[:, L.SP_NZ] = 1.0                      # flat patch: tangent (0, 1, 0)
    one[:, L.SP_P0] = 1e9 * one[:, L.SP_XL] / a
    rows = np.vstack([one, one, one[::-1]])   # step 0: one contact; step 1: two (one listed backwards)
    cnt = np.array([m, m, m])
    cid = np.repeat(np.arange(3), m)
    g = strip_patches(rows, cid, cnt, np.array([0, 1, 1]), 2)
    assert g.contacts_per_step.tolist() == [1, 2]
    assert g.vertices_per_step.tolist() == [3 * m + 2, 2 * (3 * m + 2)]
    assert g.triangles_per_step.tolist() == [4 * m, 8 * m]
    assert g.triangles[:4 * m].max() < 3 * m + 2 and g.triangles[4 * m:].max() < 2 * (3 * m + 2)
    V = g.vertices
    v1 = V[g.vertices_per_step[0]:]           # the vertices of step 1
    for tri, verts in ((g.triangles[:4 * m], V[:3 * m + 2]), (g.triangles[4 * m:], v1)):
        p = verts[tri.astype(int)]
        e1, e2 = p[:, 1, :2] - p[:, 0, :2], p[:, 2, :2] - p[:, 0, :2]
        area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
        n_c = tri.shape[0] // (4 * m)
        assert abs(area / n_c - np.pi * a * b) < 0.02 * np.pi * a * b
    ol = np.split(V[g.outline], np.cumsum(g.outline_lengths)[:-1])
    assert [len(o) for o in ol] == [2 * m + 3] * 3
    for o in ol:
        assert np.array_equal(o[0], o[-1])
        assert np.isclose(o[:, 1].min(), 0.75 - b) and np.isclose(o[:, 1].max(), 0.75 + b)
        assert np.isclose(o[:, 0].max(), 1e-3 + one[:, L.SP_XL].max())
    assert g.pressure.max() == pytest.approx(one[:, L.SP_P0].max())


def _patch_rows(chunks, entity, column):
    """Values of ``column`` of ``entity`` per step (sim_time order)."""
    return _rows(chunks, entity, column)[0]


def test_replay_draws_strip_patches(strip_runs, tmp_path):
    from railsim.replay import replay

    path = strip_runs["kik_piotrowski"]
    run = read_run(path)
    rrd = tmp_path / "kp.rrd"
    rep = replay(path, save=rrd)
    assert rep.frames == run.n_steps and rep.reader == "fast" and rep.warnings == []
    chunks = _chunks(rrd)
    ents = {c.entity_path for c in chunks}
    n = run.n_steps
    for w in run.wheelset_names:
        j = run.wheelset(w)
        for s, side in enumerate(("left", "right")):
            base = f"/world/contacts/{w}/{side}"
            assert {f"{base}/patch_surface", f"{base}/patch_outline", f"{base}/points"} <= ents
            assert f"{base}/patch" not in ents            # every contact is a strip patch: no ellipses
            lines = _patch_rows(chunks, f"{base}/patch_outline", "LineStrips3D:strips")
            assert len(lines) == n
            act = run.contacts["active"][:, j, s]
            assert [len(x) for x in lines] == act.sum(axis=1).tolist()
            pts = _patch_rows(chunks, f"{base}/points", "Points3D:positions")
            verts = _patch_rows(chunks, f"{base}/patch_surface", "Mesh3D:vertex_positions")
            tris = _patch_rows(chunks, f"{base}/patch_surface", "Mesh3D:triangle_indices")
            cnt = run.strips.count[:, j, s]
            assert [len(v) for v in verts] == (3 * cnt + 2 * (cnt > 0)).sum(axis=1).tolist()
            for k in (0, n - 1):
                p = np.array(pts[k])
                for line in lines[k]:
                    ln = np.array(line)
                    assert np.allclose(ln[0], ln[-1])             # closed
                    # the outline surrounds its contact point, within the patch size
                    d = np.min(np.linalg.norm(p[:, None, :] - ln.mean(axis=0)[None, None, :], axis=-1))
                    assert d < 0.01
                assert np.max(np.array(tris[k])) < len(verts[k])
    _verify(rrd, tmp_path)
    assert any(p.endswith("/patch_surface") for p in rep.entity_paths)


def test_replay_mixed_ellipses_and_strips(strip_runs, tmp_path):
    """Strips on even steps only: ellipses on the odd steps, strip patches on the even ones."""
    from railsim.replay import replay

    full = read_run(strip_runs["curved_patch"])
    ca, sa = np.nan_to_num(full.contact_array()), full.strip_array()
    ca[1::2, ..., L.NSTRIP] = 0.0
    p = tmp_path / "mixed.mcap"
    with RunWriter(p, metadata=full.metadata, body_names=full.body_names, wheelset_names=full.wheelset_names) as w:
        for k in range(full.n_steps):
            w.write_step(full.t[k], full.distance[k], full.body_pose[k], full.body_vel[k], ca[k], full.wheelsets[k],
                         sa[k])
    run = read_run(p)
    assert np.all(run.strips.count[1::2] == 0) and np.all(run.strips.count[0::2] == full.strips.count[0::2])
    rrd = tmp_path / "mixed.rrd"
    replay(p, save=rrd)
    chunks = _chunks(rrd)
    act = run.contacts["active"][:, 0, 1].sum(axis=1)
    ell = _patch_rows(chunks, "/world/contacts/ws1/right/patch", "Ellipsoids3D:half_sizes")
    lines = _patch_rows(chunks, "/world/contacts/ws1/right/patch_outline", "LineStrips3D:strips")
    assert [len(e) for e in ell] == np.where(np.arange(run.n_steps) % 2 == 1, act, 0).tolist()
    assert [len(x) for x in lines] == np.where(np.arange(run.n_steps) % 2 == 0, act, 0).tolist()
    # a cut file goes through read_run and still draws the strip patches it holds
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(p.read_bytes()[: int(p.stat().st_size * 0.7)])
    rep = replay(cut, save=tmp_path / "cut.rrd")
    assert rep.truncated and rep.reader == "read_run"
    if rep.frames:
        ents = {c.entity_path for c in _chunks(tmp_path / "cut.rrd")}
        assert "/world/contacts/ws1/right/patch_outline" in ents
