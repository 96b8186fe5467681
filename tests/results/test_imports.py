"""railsim.results reads and writes files without the contact engine (issue 7)."""

import subprocess
import sys


def test_results_import_no_engine():
    code = ("import sys, railsim.results.info, railsim.results\n"
            "bad = [m for m in sys.modules if m.startswith('railsim.contact.') and m != 'railsim.contact.layout']\n"
            "print(','.join(bad))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"railsim.results imported {out}"


def test_kernel_modules_do_no_work_at_import():
    code = ("import railsim.contact.engine, railsim.contact.hertz as h, railsim.contact.strip_integrals as s\n"
            "print(h._UNIT_TABLE is None, s._TABLE is None)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out[0] == "True"  # the Hertz unit table is built on first use
    assert out[1] == "True"  # and the strip influence table
