"""Hostile and careless input: every numeric option of every command, every file input and the
write failures answer at once, in one line, with the right exit status.

- Every numeric option against nan, inf, -inf, 1e308, 0, a negative number and an absurdly large
  one (where the value is not valid for it): exit 2 within seconds, and exactly one line on
  stderr, `error: ...` naming the option.
- Every file input (the input of fly, snapshot, run and replay, fly --controls, an exercise's
  aircraft_files and controls) as a directory, a FIFO, /dev/zero through a symlink, a symlink
  loop and a file over the size limit: exit 2 within seconds, one line naming the file, never a
  hang, never a read of the whole device.
- A write that fails (--out /dev/full, --pdus /dev/full): exit 1, one line naming what failed.

Nothing here joins a group or sends: every bad input is refused before the network is touched.
"""

import os
import subprocess

import harness
from harness import EXERCISES

ANSWER_TIMEOUT_S = 10.0  # a refusal is at once; a hang is caught here
SOLO = str(EXERCISES / "a4_solo.toml")
SCENARIO = str(EXERCISES.parent / "scenarios" / "circles.toml")

# the values tried against every numeric option
HOSTILE = ["nan", "inf", "-inf", "1e308", "0", "-1", "1e12"]

# command, the arguments before the option, the option, the values of HOSTILE that are valid
# for it (and so are not tried)
NUMERIC_OPTIONS = [
    (["fly", SOLO], "--duration", []),
    (["fly", SOLO], "--rate", []),
    (["fly", SOLO], "--dis-version", []),
    (["snapshot", SOLO, "--out", "x.png"], "--at", ["0"]),
    (["snapshot", SOLO, "--out", "x.png", "--at", "0"], "--trail", ["0"]),
    (["snapshot", SOLO, "--out", "x.png", "--at", "0"], "--size", []),
    (["run", SOLO], "--duration", []),
    (["run", SOLO], "--rate", []),
    (["run", SOLO, "--render", "frames"], "--fps", []),
    (["run", SOLO, "--render", "frames"], "--trail", ["0"]),
    (["run", SOLO], "--site", []),
    (["run", SOLO], "--application", []),
    (["inspect"], "--duration", []),
    (["inspect"], "--exercise-id", ["0"]),
    (["inspect"], "--port", []),
    (["record", "--out", "x.pcap"], "--duration", []),
    (["record", "--out", "x.pcap"], "--port", []),
    (["replay", "in.pcap"], "--speed", []),
    (["replay", "in.pcap"], "--ttl", ["0"]),
    (["replay", "in.pcap"], "--port", []),
    (["run", SOLO, "--log", "logs"], "--log-limit", []),
    (["trim", SOLO], "--airspeed", []),
    (["trim", SOLO], "--altitude", ["0", "-1"]),
    (["trim", SOLO], "--flight-path-deg", ["0", "-1"]),
    (["modes", SOLO], "--airspeed", []),
    (["modes", SOLO], "--altitude", ["0", "-1"]),
    (["modes", SOLO], "--flight-path-deg", ["0", "-1"]),
    (["plot", "run.csv"], "--size", []),
    (["sweep", SCENARIO], "--jobs", []),
    (["sweep", SCENARIO], "--live", []),
]


def answer(checks, args):
    """Runs disnode with args in the work folder: (exit status or None on a hang, stderr)."""
    try:
        done = subprocess.run([checks.disnode, *args], cwd=checks.work, capture_output=True,
                              text=True, errors="replace", timeout=ANSWER_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, "(no answer: it hung)"
    return done.returncode, done.stderr


def expect_one_line(checks, what, args, status, words):
    """disnode args exits `status` with exactly one stderr line `error: ...` holding words."""
    code, err = answer(checks, args)
    lines = err.splitlines()
    clear = (len(lines) == 1 and lines[0].startswith("error: ") and len(lines[0]) < 400 and
             all(w in lines[0] for w in words))
    checks.check(code == status and clear, f"{what}: exit {status} with one error line",
                 f"exit {code}: {err.strip()[:300]!r}")


def numeric_options(checks):
    (checks.work / "in.pcap").write_bytes(b"")
    (checks.work / "run.csv").write_bytes(b"")
    for before, option, valid in NUMERIC_OPTIONS:
        for value in HOSTILE:
            if value in valid:
                continue
            # --size takes WIDTHxHEIGHT: the value as both
            text = f"{value}x{value}" if option == "--size" else value
            expect_one_line(checks, f"{before[0]} {option} {text}", [*before, f"{option}={text}"],
                            2, [option])


def file_inputs(checks):
    work = checks.work
    os.mkfifo(work / "fifo.toml")
    (work / "zero.toml").symlink_to("/dev/zero")
    (work / "loop_a.toml").symlink_to(work / "loop_b.toml")
    (work / "loop_b.toml").symlink_to(work / "loop_a.toml")
    (work / "dir.toml").mkdir()
    with open(work / "big.toml", "wb") as big:
        big.truncate(64 * 1024 * 1024 + 1)  # sparse: one byte over the limit, no disk

    # the same kinds of file as .dat, .csv and .pcap
    for kind in ["fifo", "zero", "loop_a", "dir", "big"]:
        for extension in [".dat", ".csv", ".pcap"]:
            (work / f"{kind}{extension}").symlink_to(work / f"{kind}.toml")
    kinds = {"fifo": "a FIFO", "zero": "a device", "loop_a": "", "dir": "", "big": "at most"}

    for kind, words in kinds.items():
        for command in ["fly", "snapshot", "run"]:
            extra = ["--out", "x.png", "--at", "1"] if command == "snapshot" else []
            for extension in [".toml", ".dat"]:
                name = f"{kind}{extension}"
                expect_one_line(checks, f"{command} {name}", [command, name, *extra], 2,
                                [name, words])
        expect_one_line(checks, f"fly --controls {kind}.csv",
                        ["fly", SOLO, "--controls", f"{kind}.csv"], 2, [f"{kind}.csv", words])
        if kind != "big":  # a capture is read as it goes: any size
            expect_one_line(checks, f"replay {kind}.pcap", ["replay", f"{kind}.pcap"], 2,
                            [f"{kind}.pcap", words])

        # named from inside an exercise
        aircraft = work / f"names_{kind}_aircraft.toml"
        aircraft.write_text(f'[exercise]\naircraft_files = ["{kind}.dat"]\n')
        named = "" if kind == "big" else "not a regular file" if kind in ("fifo", "zero", "dir") \
            else "no such file"
        expect_one_line(checks, f"aircraft_files = [{kind}.dat]", ["fly", aircraft.name], 2,
                        [f"{kind}.dat", named])
        controls = work / f"names_{kind}_controls.toml"
        controls.write_text((EXERCISES / "a4_solo.toml").read_text()
                            .replace('"../aircraft/', f'"{EXERCISES.parent}/aircraft/')
                            .replace('"maneuver.csv"', f'"{kind}.csv"'))
        expect_one_line(checks, f"controls = {kind}.csv", ["fly", controls.name], 2,
                        [f"{kind}.csv", named])


def write_failures(checks):
    expect_one_line(checks, "fly --out /dev/full", ["fly", SOLO, "--out", "/dev/full"], 1,
                    ["/dev/full", "write failed"])
    expect_one_line(checks, "fly --pdus /dev/full",
                    ["fly", SOLO, "--out", "/dev/null", "--pdus", "/dev/full"], 1,
                    ["/dev/full", "write failed"])


def body(checks):
    numeric_options(checks)
    file_inputs(checks)
    write_failures(checks)
    # the report that started it: two lines, no prefix, DBL_MAX in 309 digits
    expect_one_line(checks, "fly --duration 0 says what it expects", ["fly", SOLO, "--duration",
                                                                      "0"], 2,
                    ["--duration", "(0, 1e+07] s", "'0'"])


harness.run_test("hostile_input", __doc__, body)
