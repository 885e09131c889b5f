"""Fixtures of the Python module's tests: the disnode program they compare with (environment
DISNODE, set by ctest: tests/python/CMakeLists.txt) and a way to run it.

  PYTHONPATH=build/python DISNODE=build/bin/disnode python3 -m pytest tests/python
"""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]
AIRCRAFT = sorted((SOURCE / "config/aircraft").glob("*.dat"))
EXERCISES = sorted((SOURCE / "config/exercises").glob("*.toml"))


@pytest.fixture(scope="session")
def program():
    """Runs `disnode ARGS...` from the source folder; returns the CompletedProcess (text)."""
    path = os.environ.get("DISNODE")
    if not path:
        pytest.fail("set DISNODE to the disnode program (build/bin/disnode)")

    def run(*args, check=True):
        done = subprocess.run([path, *map(str, args)], cwd=SOURCE, capture_output=True, text=True,
                              check=False)
        if check and done.returncode != 0:
            pytest.fail(f"disnode {' '.join(map(str, args))} exited {done.returncode}: "
                        f"{done.stderr.strip()}")
        return done

    return run


@pytest.fixture(autouse=True)
def in_source(monkeypatch):
    """Every test runs in the source folder, as the program does, so that paths read alike."""
    monkeypatch.chdir(SOURCE)
