"""`railsim plot patches` and `railsim plot runs` through the real CLI, on real short runs."""

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from railsim.cli import app
from railsim.contact import layout as L
from railsim.results import RunWriter, read_run

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"
runner = CliRunner()
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """3 m of seed 001's wagon with Hunt-Crossley (Hertz ellipses) and Kik-Piotrowski (strips)."""
    from railsim.simulate import run_scenario

    d = tmp_path_factory.mktemp("plot_runs")
    out = {}
    for m in ("hunt_crossley", "kik_piotrowski"):
        p = d / f"{m}.mcap"
        run_scenario(SCEN, p, ["distance=3", f"contact.normal_model={m}"])
        out[m] = p
    return out


def _is_png(p: Path, min_size: int = 15_000) -> bool:
    return p.is_file() and p.read_bytes()[:8] == PNG and p.stat().st_size > min_size


def _text(res) -> str:
    return " ".join(res.output.split())


@pytest.mark.parametrize("model", ["kik_piotrowski", "hunt_crossley"])
def test_plot_patches_writes_pngs(runs, tmp_path, model):
    out = tmp_path / "figs"
    res = runner.invoke(app, ["plot", "patches", str(runs[model]), "--wheelset", "ws1", "--side", "right",
                              "--times", "0,0.1,0.18", "-o", str(out)])
    assert res.exit_code == 0, res.output
    pngs = sorted(out.glob("*.png"))
    names = [p.name for p in pngs]
    assert names == [f"{model}_ws1_right_a_location.png", f"{model}_ws1_right_b_t0.000s.png",
                     f"{model}_ws1_right_c_t0.100s.png", f"{model}_ws1_right_d_t0.180s.png"], names
    assert all(_is_png(p) for p in pngs), [(p.name, p.stat().st_size) for p in pngs]
    assert _text(res).count("wrote ") == 4


def test_patch_outline_strips_and_ellipse(runs):
    from railsim.plots import load_run, patch_outline

    kp = load_run(runs["kik_piotrowski"])
    sh = patch_outline(kp, 5, 0, 1, 0)
    rows = kp.strips.of(5, 0, 1, 0)
    assert sh["kind"] == "strips" and sh["n_strips"] == rows.shape[0] > 0
    assert len(sh["u"]) == 2 * rows.shape[0]
    assert np.isclose(np.max(sh["hi"] - sh["lo"]), 2e3 * rows[:, L.SP_XL].max())
    hc = load_run(runs["hunt_crossley"])
    sh = patch_outline(hc, 5, 0, 1, 0)
    a, b = hc.contacts["a"][5, 0, 1, 0] * 1e3, hc.contacts["b"][5, 0, 1, 0] * 1e3
    assert sh["kind"] == "ellipse" and np.isclose(np.max(sh["hi"] - sh["lo"]), 2 * a)
    assert np.isclose(np.ptp(sh["u"]), 2 * b)


def test_plot_patches_bad_inputs(runs, tmp_path):
    p = str(runs["kik_piotrowski"])
    res = runner.invoke(app, ["plot", "patches", p, "--times", "0.1,36.4", "-o", str(tmp_path)])
    assert res.exit_code == 2, res.output
    t = _text(res)
    assert "--times" in t and "36.4" in t and "outside the run" in t and "Traceback" not in t
    assert not list(tmp_path.glob("*.png"))
    for args, word in ((["--times", "0.1,abc"], "--times"), (["--times", "0.1", "--wheelset", "ws9"], "--wheelset"),
                       (["--times", "0.1", "--side", "middle"], "--side")):
        res = runner.invoke(app, ["plot", "patches", p, *args, "-o", str(tmp_path)])
        assert res.exit_code == 2 and word in _text(res), (args, res.output)
    bad = tmp_path / "x.mcap"
    bad.write_text("not an mcap")
    res = runner.invoke(app, ["plot", "patches", str(bad), "--times", "1"])
    assert res.exit_code == 2 and "not an MCAP file" in _text(res)


def test_plot_runs_writes_png(runs, tmp_path):
    out = tmp_path / "cmp.png"
    res = runner.invoke(app, ["plot", "runs", str(runs["hunt_crossley"]), str(runs["kik_piotrowski"]),
                              "--wheelset", "ws1", "--labels", "hunt_crossley,kik_piotrowski", "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert _is_png(out, 20_000)
    res = runner.invoke(app, ["plot", "runs", str(runs["hunt_crossley"]), str(runs["kik_piotrowski"]),
                              "--labels", "only_one", "-o", str(out)])
    assert res.exit_code == 2 and "--labels" in _text(res)
    res = runner.invoke(app, ["plot", "runs", str(runs["hunt_crossley"]), "--wheelset", "front", "-o", str(out)])
    assert res.exit_code == 2 and "--wheelset" in _text(res) and "ws1" in _text(res)
    res = runner.invoke(app, ["plot", "runs", str(runs["hunt_crossley"]), "-o", str(tmp_path / "no" / "x.png")])
    assert res.exit_code == 2 and "folder" in _text(res)


def test_flange_lead_ahead_of_the_axle(runs, tmp_path):
    """Synthetic flange contact on the outer (right) wheel of a left curve: the lead ahead of the
    yawed axle line, NaN below 30 deg; the track's own curvature picks the outer wheel."""
    from railsim.plots import flange_lead

    ref = read_run(runs["hunt_crossley"])
    n = 6
    p = tmp_path / "flange.mcap"
    aoa = 5e-3                                   # left curve: yaw = -aoa
    with RunWriter(p, metadata=ref.metadata, body_names=["ws1"], wheelset_names=["ws1"]) as w:
        for k in range(n):
            con = np.zeros((1, 2, L.MAXC, L.NF))
            con[0, :, 0, L.ACTIVE] = 1.0
            con[0, 1, 1, L.ACTIVE] = 1.0
            con[0, 1, 1, L.GAMMA] = math.radians(35.0 if k % 2 == 0 else 20.0)
            con[0, 1, 1, L.X] = 1e-3 * k
            con[0, 1, 1, L.Y] = -0.72
            con[0, 0, 0, L.GAMMA] = math.radians(60.0)  # the inner wheel does not count
            ws = np.zeros((1, 10))
            ws[0, 0] = 100.0                    # station in the R = 450 m left curve
            ws[0, 1] = -0.006
            ws[0, 2] = aoa
            pose = np.zeros((1, 7))
            pose[0, 3] = 1.0
            w.write_step(k * 1e-2, 0.0, pose, np.zeros((1, 6)), con, ws)
    run = read_run(p)
    lead = flange_lead(run, 0)
    want = 1e-3 * np.arange(n) + np.tan(-aoa) * (-0.72 + 0.006)
    assert np.allclose(lead[0::2], want[0::2]) and np.all(np.isnan(lead[1::2]))
    raw = flange_lead(run, 0, "track")
    assert np.allclose(raw[0::2], 1e-3 * np.arange(0, n, 2))


def test_plots_need_neither_rerun_nor_pyplot(runs, tmp_path):
    import subprocess
    import sys

    code = (f"import sys; from railsim.plots import plot_patches, plot_runs; "
            f"plot_patches({str(runs['kik_piotrowski'])!r}, times=[0.1], out_dir={str(tmp_path)!r}); "
            f"plot_runs([{str(runs['kik_piotrowski'])!r}], out={str(tmp_path / 'r.png')!r}); "
            "bad = [m for m in ('rerun', 'matplotlib.pyplot') if m in sys.modules]; assert not bad, bad")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert _is_png(tmp_path / "r.png")
