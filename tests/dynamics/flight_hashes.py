#!/usr/bin/env python3
"""Checks the SHA-256 of 60 s flights against tests/dynamics/flight_hashes.txt.

Each `state` line there names an aircraft or exercise file and an orientation method: the
flight_csv program (tests/dynamics/flight_csv) built for one CPU variant flies it, and the hash
of its output must be the stored one, on every variant (x86-64 clones forced one by one, the
portable kernel, aarch64 under qemu). Each `fly` line is the hash of `disnode fly FILE`'s CSV,
checked where the program is given (--disnode). Exit 0 when all agree, 1 naming each that does
not, 77 (skipped) when --require names a CPU flag this machine lacks.

  python3 tests/dynamics/flight_hashes.py --program build/bin/flight_csv [--runner 'qemu-aarch64 \
      -L /usr/aarch64-linux-gnu'] [--disnode build/bin/disnode] [--require avx512f]
"""
import argparse
import hashlib
import pathlib
import shlex
import subprocess
import sys

SOURCE = pathlib.Path(__file__).resolve().parents[2]


def cpu_flags():
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("flags"):
            return set(line.split(":", 1)[1].split())
    return set()


def sha256_of(command):
    run = subprocess.run(command, cwd=SOURCE, capture_output=True, check=False)
    if run.returncode != 0:
        sys.exit(f"{shlex.join(command)} failed ({run.returncode}): "
                 f"{run.stderr.decode(errors='replace').strip()}")
    return hashlib.sha256(run.stdout).hexdigest(), len(run.stdout)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--program", required=True, help="a flight_csv executable")
    parser.add_argument("--runner", default="", help="command that runs it (say qemu-aarch64)")
    parser.add_argument("--disnode", help="the disnode program, to check the `fly` lines too")
    parser.add_argument("--require", action="append", default=[], help="CPU flag needed")
    parser.add_argument("--hashes", default=str(SOURCE / "tests/dynamics/flight_hashes.txt"))
    args = parser.parse_args()

    missing = [flag for flag in args.require if flag not in cpu_flags()]
    if missing:
        print(f"skipped: this CPU lacks {', '.join(missing)}")
        return 77

    runner = shlex.split(args.runner)
    checked, wrong = 0, []
    for number, line in enumerate(pathlib.Path(args.hashes).read_text().splitlines(), 1):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "state" and len(words) == 4:
            _, expected, path, method = words
            command = runner + [args.program, path, method]
        elif words[0] == "fly" and len(words) == 3:
            if not args.disnode:
                continue
            _, expected, path = words
            command = [args.disnode, "fly", path]
        else:
            sys.exit(f"error: {args.hashes}:{number}: expected `state SHA256 FILE METHOD` or "
                     "`fly SHA256 FILE`")
        actual, size = sha256_of(command)
        checked += 1
        if actual == expected:
            print(f"ok    {actual}  {' '.join(words[2:])} ({size} bytes)")
        else:
            print(f"WRONG {actual}  {' '.join(words[2:])} ({size} bytes), stored {expected}")
            wrong.append(line)
    if checked == 0:
        sys.exit(f"error: {args.hashes}: no flight checked")
    if wrong:
        print(f"{len(wrong)} of {checked} flights differ from the stored hashes")
        return 1
    print(f"all {checked} flights give the stored hashes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
