"""Make the README's figures under docs/ with railsim's own commands (runs take a few minutes).

Run:  python docs/make_figures.py [--quick]

* seed 001 (Manchester wagon, 120 m track, R = 450 m at 60 km/h and R = 100 m at 10 km/h):
  angle of attack and flange-contact lead of the leading wheelset, Hunt-Crossley (Hertz) against
  Kik-Piotrowski, each pair in one figure (``railsim plot runs``);
* seed 000 (trailer, 18.3 m/s, curved contact patch): Fig. 4, the contact points on the right
  wheel of the leading wheelset over the run and the patch shapes at t = 1, 6, 20, 36.4 s
  (``railsim plot patches``).

The MCAP files go to a temporary folder; only the PNGs are kept. ``--quick`` skips the
10 km/h R = 100 m pair (the slowest runs).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def sh(*args):
    print("$", " ".join(str(a) for a in args), flush=True)
    subprocess.run([str(a) for a in args], check=True, cwd=ROOT)


def main(quick: bool = False):
    exe = shutil.which("railsim") or "railsim"
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cases = [("seed001_R450", [])] + ([] if quick else [("seed001_R100", [])])
        for case, extra in cases:
            runs = []
            for model in ("hunt_crossley", "kik_piotrowski"):
                out = tmp / f"{case}_{model}.mcap"
                sh(exe, "run", ROOT / "scenarios" / f"{case}.yaml", "-o", out,
                   "--set", f"contact.normal_model={model}", "--set", "output.rate_hz=100", *extra)
                runs.append(out)
            sh(exe, "plot", "runs", *runs, "--wheelset", "ws1", "--labels", "Hunt-Crossley (Hertz),Kik-Piotrowski",
               "-o", DOCS / f"{case}_hc_vs_kp.png")
        out = tmp / "seed000_trailer_curved_patch.mcap"
        sh(exe, "run", ROOT / "scenarios" / "seed000_trailer_curved_patch.yaml", "-o", out)
        sh(exe, "plot", "patches", out, "--wheelset", "ws1", "--side", "right", "--times", "1,6,20,36.4",
           "-o", tmp / "fig4")
        for png in sorted((tmp / "fig4").glob("*.png")):
            shutil.copy(png, DOCS / png.name.replace("seed000_trailer_curved_patch_", "seed000_fig4_"))
            print("wrote", DOCS / png.name.replace("seed000_trailer_curved_patch_", "seed000_fig4_"))


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
