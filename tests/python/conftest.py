"""Shared fixtures of the checks of trackride's files by independent tools.

`tools/test` builds the command and names it in TRACKRIDE_BIN; run by hand,
the release build of the workspace is used.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def trackride_bin() -> pathlib.Path:
    """The trackride executable under test."""
    path = pathlib.Path(os.environ.get("TRACKRIDE_BIN", ROOT / "target" / "release" / "trackride"))
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `cargo build --release` or run tools/test")
    return path


@pytest.fixture(scope="session")
def run(trackride_bin):
    """Run trackride with arguments; fail the test with its stderr if it fails."""

    def _run(*args, cwd=None):
        done = subprocess.run(
            [str(trackride_bin), *map(str, args)],
            cwd=cwd,
            capture_output=True,
            text=True,
        )
        if done.returncode != 0:
            pytest.fail(f"trackride {' '.join(map(str, args))} exited {done.returncode}:\n{done.stderr}")
        return done

    return _run
