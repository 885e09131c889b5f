"""`cmake --install --component python` puts a module that imports and flies from its prefix
alone: lib/python3/dist-packages/disnode, as Debian's python3 finds it under /usr."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import SOURCE


def test_installed_module_imports_and_flies(tmp_path):
    build, cmake = os.environ.get("DISNODE_BUILD_DIR"), os.environ.get("CMAKE", "cmake")
    if not build:
        pytest.fail("set DISNODE_BUILD_DIR to the build tree")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", prefix, "--component", "python"],
                   check=True, capture_output=True)
    package = prefix / "lib/python3/dist-packages/disnode"
    assert (package / "__init__.py").is_file()
    assert len(list(package.glob("_disnode*.so"))) == 1

    script = ("import disnode, sys; run = disnode.fly(sys.argv[1], duration=1.0); "
              "print(disnode.__file__, len(run['t']))")
    done = subprocess.run([sys.executable, "-c", script, SOURCE / "config/aircraft/a4.dat"],
                          cwd=tmp_path, capture_output=True, text=True, check=True,
                          env={"PYTHONPATH": str(package.parent), "PATH": os.environ["PATH"]})
    where, rows = done.stdout.split()
    assert pathlib.Path(where).parent == package
    assert int(rows) == 61
