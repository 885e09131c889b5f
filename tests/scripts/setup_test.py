"""scripts/setup on a machine that has none of its packages, as root and through sudo.

Stand-ins first on PATH play the machine: dpkg-query reports every package missing (or, in the
last case, installed), apt-get and sudo record their arguments, and id -u answers the uid of the
case. The test checks that setup exits 0, asks apt-get to update and then to install exactly the
packages its list names, runs apt-get itself as root and through `sudo -E` otherwise, and does
nothing at all when everything is installed. Standard library only.
"""

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SETUP = REPO / "scripts" / "setup"

STAND_INS = {
    # every package missing, unless DISNODE_TEST_INSTALLED is set
    "dpkg-query": '#!/bin/sh\n[ -n "$DISNODE_TEST_INSTALLED" ] && '
                  'printf "install ok installed" && exit 0\nexit 1\n',
    "apt-get": '#!/bin/sh\necho "apt-get $*" >> "$DISNODE_TEST_LOG"\nexit 0\n',
    # records the call, then runs the command as sudo would
    "sudo": '#!/bin/sh\necho "sudo $*" >> "$DISNODE_TEST_LOG"\n'
            '[ "$1" = "-E" ] && shift\nexec "$@"\n',
    "id": '#!/bin/sh\nif [ "$1" = "-u" ]; then echo "$DISNODE_TEST_UID"; exit 0; fi\n'
          'exec /usr/bin/id "$@"\n',
}


def listed_packages():
    """The packages=( ... ) array of scripts/setup, read as text."""
    text = SETUP.read_text()
    body = re.search(r"^packages=\((.*?)^\)", text, re.S | re.M).group(1)
    words = []
    for line in body.splitlines():
        words += line.split("#", 1)[0].split()
    return words


def run_setup(uid, installed=False):
    """Runs scripts/setup with the stand-ins; returns (exit status, output, calls logged)."""
    with tempfile.TemporaryDirectory(prefix="disnode-setup-test-") as shim:
        for name, text in STAND_INS.items():
            path = Path(shim) / name
            path.write_text(text)
            path.chmod(0o755)
        log = Path(shim) / "calls.log"
        env = dict(os.environ, PATH=f"{shim}:{os.environ['PATH']}", DISNODE_TEST_LOG=str(log),
                   DISNODE_TEST_UID=str(uid))
        env.pop("DISNODE_TEST_INSTALLED", None)
        if installed:
            env["DISNODE_TEST_INSTALLED"] = "1"
        done = subprocess.run([str(SETUP)], env=env, capture_output=True, text=True, timeout=60)
        calls = log.read_text().splitlines() if log.exists() else []
        return done.returncode, done.stdout + done.stderr, calls


def main():
    failures = []
    count = 0

    def check(ok, what, detail=""):
        nonlocal count
        count += 1
        print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail else ""), flush=True)
        if not ok:
            failures.append(what)

    packages = listed_packages()
    check(len(packages) > 5, "scripts/setup lists its packages", f"{len(packages)} packages")

    for uid, how in ((0, "as root"), (1000, "through sudo")):
        rc, output, calls = run_setup(uid)
        check(rc == 0, f"{how}: setup exits 0 when every package is missing",
              f"exit {rc}" + (f": {output.strip().splitlines()[-1][-200:]}" if rc else ""))
        apt = [c for c in calls if c.startswith("apt-get ")]
        sudo = [c for c in calls if c.startswith("sudo ")]
        check(len(apt) == 2 and apt[0].split()[1] == "update",
              f"{how}: apt-get update runs first", str(apt))
        install = apt[1].split() if len(apt) == 2 else []
        asked = [w for w in install[2:] if not w.startswith("-")]
        check(install[1:2] == ["install"] and "-y" in install and sorted(asked) == sorted(packages),
              f"{how}: apt-get installs exactly the missing packages",
              f"asked {len(asked)} of {len(packages)}: {' '.join(install[:6])} ...")
        if uid == 0:
            check(not sudo, "as root: sudo is not used", str(sudo))
        else:
            check(len(sudo) == 2 and all(c.startswith("sudo -E apt-get ") for c in sudo),
                  "through sudo: each apt-get runs as sudo -E apt-get", str(sudo))

    rc, output, calls = run_setup(0, installed=True)
    check(rc == 0 and not calls and not output.strip(),
          "with everything installed: exit 0, no apt-get, nothing printed",
          f"exit {rc}, calls {calls}, output {output.strip()[:200]!r}")

    print(f"{count - len(failures)} passed, {len(failures)} failed", flush=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
