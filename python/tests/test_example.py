"""The example script runs, reproduces Fig. 7's committed spectrum and diagnoses
the inner-race spall it simulates."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_example_reproduces_fig07_and_diagnoses_the_spall():
    out = subprocess.run([sys.executable, str(ROOT / "python" / "examples" / "quickstart.py"),
                          "--no-plot"], check=True, capture_output=True, text=True,
                         timeout=300).stdout
    assert "diagnosis: inner" in out, out
    worst = float(re.search(r"largest difference (\S+) of the peak", out).group(1))
    # The committed CSV prints 7 significant digits: agreement to that (measured
    # 1.5e-7), and the figure's VC line, 69.9 Hz (figures/README.md), dominates.
    assert worst < 1e-5, out
    assert "f_vc = 69.93 Hz" in out and out.index(" f_vc\n") < out.index(" f_r\n"), out
