"""Fixtures of the trackride Python package's suite.

`tools/test` builds the command-line tool and names it in TRACKRIDE_BIN (the
suite compares the package with it); run by hand, the release build of the
workspace is used.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    """The repository."""
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Run the trackride command; return the finished process (no check)."""
    path = pathlib.Path(os.environ.get("TRACKRIDE_BIN", ROOT / "target" / "release" / "trackride"))
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `cargo build --release` or run tools/test")

    def _run(*args, cwd=None, ok=True):
        done = subprocess.run([str(path), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        if ok and done.returncode != 0:
            pytest.fail(f"trackride {' '.join(map(str, args))} exited {done.returncode}:\n{done.stderr}")
        return done

    return _run


def cli_error(done) -> str:
    """The message of a failed command: its stderr without `error: `."""
    assert done.returncode == 2, (done.returncode, done.stderr)
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), done.stderr
    return line[len("error: ") :]
