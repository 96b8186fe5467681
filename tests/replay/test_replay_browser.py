"""The replay in a real browser: Rerun's web viewer in headless Chromium (``tools/screenshot_replay.py``).

Marked ``browser``; skipped, with the reason, where the system Chromium (Debian ``chromium``) or
the playwright package (``pip install -e .[browser]``) is missing. A short seed-001 run is
replayed, served with ``rerun --serve-web`` and rendered with WebGL through SwiftShader; the
frames at the start and at the end must not be blank, must show the vehicle inside the 3D view
(pixels of the carbody's and the bogie frames' colours there) and the page must log no error.
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.replay.test_replay import no_home_writes, short_run  # noqa: F401 (fixtures)

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("screenshot_replay", ROOT / "tools" / "screenshot_replay.py")
shot = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("screenshot_replay", shot)
_spec.loader.exec_module(shot)

pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(shot.missing() is not None, reason=f"browser test: {shot.missing()}")]

SIZE = (1280, 720)


def _mask(img: np.ndarray, rgb, tol: int = 25) -> np.ndarray:
    return np.all(np.abs(img[..., :3].astype(int) - np.array(rgb)) <= tol, axis=-1)


def test_replay_renders_in_chromium(short_run, tmp_path):
    from PIL import Image

    from railsim.replay import replay, style

    rrd = tmp_path / "r.rrd"
    rep = replay(short_run, save=rrd, panels="collapsed")
    shots = shot.screenshots(rrd, ["start", "end"], tmp_path / "shot", size=SIZE, timeout=900,
                             log=tmp_path / "rerun.log", verbose=False)
    assert shots.errors == [], shots.errors
    assert len(shots.files) == 2 and shots.times[0] == 0.0
    assert shots.times[1] == pytest.approx(rep_end(short_run), abs=1e-6)
    for f in shots.files:
        img = np.asarray(Image.open(f).convert("RGB"))
        assert img.shape[:2] == (SIZE[1], SIZE[0])
        # not blank: many distinct colours, not one flat background
        assert len(np.unique(img.reshape(-1, 3)[::7], axis=0)) > 200, f
        # the vehicle in the 3D view: the top-left view (3/5 of the width, 3/5 of the height)
        h, w = img.shape[:2]
        view = img[int(0.06 * h):int(0.55 * h), : int(0.58 * w)]
        car = _mask(view, style.COL["carbody"])
        bogie = _mask(view, style.COL["bogie"])
        assert car.sum() > 150, (f, car.sum())
        assert bogie.sum() > 40, (f, bogie.sum())
        # ... and inside it, not at its edge
        ys, xs = np.nonzero(car)
        assert 0.05 * view.shape[1] < xs.mean() < 0.95 * view.shape[1]
        assert 0.05 * view.shape[0] < ys.mean() < 0.95 * view.shape[0]
    assert rep.follow == "/world/bodies/carbody/geometry"


def rep_end(path) -> float:
    from railsim.results import read_run

    return float(read_run(path).t[-1])
