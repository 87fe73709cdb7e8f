"""Shared fixtures: the `bearing` binary for the comparisons with the command line.

The binary is $BEARING_BIN, else target/release/bearing of this checkout (built by
`cargo build --release`, as `.ci/run` does before the Python steps). A test that
needs it is skipped when neither exists.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def bearing_bin():
    path = pathlib.Path(os.environ.get("BEARING_BIN", ROOT / "target" / "release" / "bearing"))
    if not path.exists():
        pytest.skip(f"no bearing binary at {path} (cargo build --release, or set BEARING_BIN)")
    return path


@pytest.fixture
def run_bearing(bearing_bin, tmp_path):
    """Run `bearing ARGS...` in a temporary directory; return that directory."""

    def run(*args):
        subprocess.run([str(bearing_bin), *map(str, args)], cwd=tmp_path, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        return tmp_path

    return run
