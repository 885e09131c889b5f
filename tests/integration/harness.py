"""Shared code of the end-to-end tests of `disnode run` (tests/integration/*_test.py).

Standard library only, and a second code path on purpose: ESPDUs are packed here with struct from
the IEEE 1278.1 layout (docs/wire-format.md), WGS-84 is worked out here from its formulas, and
the logs are read as plain CSV and JSON, never through disnode's own code.

Network safety: every socket sends on loopback only (IP_MULTICAST_IF 127.0.0.1, TTL 0), and the
ones that receive join their group on 127.0.0.1; each test process draws its own groups and ports
(OwnNetwork below), so ctest may run the tests in parallel and two runs of the suite may share
the machine.
"""

import argparse
import csv
import json
import math
import os
import random
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import tomllib
import traceback
from pathlib import Path

SKIP = 77  # ctest's SKIP_RETURN_CODE
REPO = Path(__file__).resolve().parents[2]
EXERCISES = REPO / "config" / "exercises"
LOOPBACK = "127.0.0.1"
IP_MULTICAST_ALL = getattr(socket, "IP_MULTICAST_ALL", 49)  # linux/in.h

# Each test process draws its own groups and ports (own_network below): two runs of the suite at
# once (two clones on one machine, CI beside a developer's run) and the tests of one run under
# ctest --parallel never hear each other.
OWN_GROUPS_FIRST_OCTET = range(100, 200)  # 239.100-199.x.x: clear of the shipped 239.1.2.3
OWN_PORTS = range(20000, 50000, 10)       # a block of 10 ports each


def _ports_free(first, count):
    """Whether UDP and TCP ports first..first+count-1 are free on 127.0.0.1 right now."""
    for port in range(first, first + count):
        for kind in (socket.SOCK_DGRAM, socket.SOCK_STREAM):
            with socket.socket(socket.AF_INET, kind) as s:
                try:
                    s.bind((LOOPBACK, port))
                except OSError:
                    return False
    return True


class OwnNetwork:
    """This process's multicast groups 239.A.B.1..254 and ports P..P+9, drawn at random (from the
    OS's entropy, so processes started at once differ) with the ports free when drawn."""

    def __init__(self):
        rng = random.SystemRandom()
        self.prefix = f"239.{rng.choice(OWN_GROUPS_FIRST_OCTET)}.{rng.randrange(256)}"
        while True:
            self.first_port = rng.choice(OWN_PORTS)
            if _ports_free(self.first_port, 10):
                break

    def group(self, k=1):
        """The k-th group of this process (1..254)."""
        return f"{self.prefix}.{k}"

    def port(self, k=0):
        """The k-th port of this process's block (0..9)."""
        assert 0 <= k < 10, k
        return self.first_port + k


NET = OwnNetwork()


def own_network():
    """The group and port a test's nodes use (NET.group(1), NET.port(0)); further ones for
    control nodes, web servers and held sockets come from NET.group(k) and NET.port(k)."""
    return NET.group(1), NET.port(0)

FRAME_S = 1.0 / 60  # disnode run's default frame period
# set by scripts/sanitize: the binary runs under ASan/UBSan, so CPU and memory figures are not its
SANITIZED = bool(os.environ.get("DISNODE_SANITIZED"))
HEARTBEAT_S = 5.0  # [network] heartbeat_s default
TIMEOUT_S = 2.4 * HEARTBEAT_S  # a silent entity is dropped after this


# --- running a test -------------------------------------------------------------------------


def parse_args(description):
    """Command line of every test: --disnode BINARY [--keep]."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--disnode", required=True, help="the disnode executable")
    parser.add_argument("--keep", action="store_true", help="keep the logs even when passing")
    return parser.parse_args()


def skip(reason):
    """Ends the test as skipped (exit 77) with a reason."""
    print(f"SKIPPED: {reason}", flush=True)
    sys.exit(SKIP)


class Checks:
    """Collects named assertions, prints each, and turns them into an exit status. Owns the
    test's work folder and the disnode processes it started."""

    def __init__(self, name, disnode):
        self.name = name
        self.disnode = disnode
        self.failures = []
        self.count = 0
        self.nodes = []
        self.work = Path(tempfile.mkdtemp(prefix=f"disnode-{name}-"))
        self.started = time.monotonic()

    def check(self, ok, what, detail=""):
        """Records one assertion: `what` says what should hold, `detail` what was measured."""
        self.count += 1
        status = "ok  " if ok else "FAIL"
        print(f"{status} {what}" + (f": {detail}" if detail else ""), flush=True)
        if not ok:
            self.failures.append(what)
        return ok

    def node(self, exercise, name, **options):
        """Starts `disnode run exercise` with its logs in work/name (see Node)."""
        n = Node(self.disnode, exercise, self.work / name, **options)
        self.nodes.append(n)
        return n

    def stop_nodes(self):
        """Kills what is still running of the nodes started (after a failed check, say)."""
        for n in self.nodes:
            if n.process.poll() is None:
                n.process.kill()
            n.wait()

    def finish(self, keep=False):
        """Prints the verdict; removes the work folder unless a check failed or keep is set."""
        elapsed = time.monotonic() - self.started
        if self.failures:
            print(f"{self.name}: {len(self.failures)} of {self.count} checks failed "
                  f"({elapsed:.1f} s); logs kept in {self.work}", flush=True)
            return 1
        if keep:
            print(f"{self.name}: all {self.count} checks passed ({elapsed:.1f} s); logs in "
                  f"{self.work}", flush=True)
        else:
            shutil.rmtree(self.work, ignore_errors=True)
            print(f"{self.name}: all {self.count} checks passed ({elapsed:.1f} s)", flush=True)
        return 0


def run_test(name, description, body):
    """Runs body(checks) as the test `name` and exits with its status: 0 passed, 1 failed
    (an exception counts as a failed check), 77 skipped."""
    args = parse_args(description)
    checks = Checks(name, args.disnode)
    try:
        body(checks)
    except SystemExit as e:  # skip()
        checks.stop_nodes()
        shutil.rmtree(checks.work, ignore_errors=True)
        sys.exit(e.code)
    except Exception:
        traceback.print_exc()
        checks.check(False, "the test ran to its end without an exception")
    checks.stop_nodes()
    sys.exit(checks.finish(args.keep))


# --- loopback multicast ---------------------------------------------------------------------


def sender_socket():
    """A UDP socket that sends to multicast groups over loopback only, from 127.0.0.1."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton(LOOPBACK))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    s.bind((LOOPBACK, 0))
    return s


def member_socket(group, port, reuse=True):
    """A UDP socket bound to group:port and joined to the group on 127.0.0.1 (and able to send
    there the same way as sender_socket)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    if reuse:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton(LOOPBACK))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    s.setsockopt(socket.IPPROTO_IP, IP_MULTICAST_ALL, 0)
    s.bind((group, port))
    membership = socket.inet_aton(group) + socket.inet_aton(LOOPBACK)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, membership)
    return s


def require_loopback_multicast(group, port):
    """Skips the test (77) unless a datagram sent to group:port over loopback comes back."""
    probe = b"disnode integration probe"
    try:
        with member_socket(group, port) as s:
            s.settimeout(1.0)
            s.sendto(probe, (group, port))
            deadline = time.monotonic() + 1.0
            while time.monotonic() < deadline:
                if s.recv(2048) == probe:
                    return
    except OSError as e:
        skip(f"loopback multicast does not work here ({group}:{port}: {e})")
    skip(f"loopback multicast does not work here (nothing came back on {group}:{port})")


# --- exercise files -------------------------------------------------------------------------


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string for ASCII text
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"no TOML for {v!r}")


def dump_toml(doc):
    """The TOML text of an exercise document: [exercise], [network], then [[aircraft]]."""
    lines = []
    for table in ("exercise", "network"):
        if table in doc:
            lines.append(f"[{table}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in doc[table].items()]
            lines.append("")
    for aircraft in doc.get("aircraft", []):
        lines.append("[[aircraft]]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in aircraft.items()]
        lines.append("")
    return "\n".join(lines)


def write_exercise(source, target, network=None, aircraft=None):
    """Writes a copy of the exercise `source` to `target` with its file names made absolute, the
    [network] keys of `network` replaced and, if given, `aircraft` instead of its [[aircraft]]."""
    source = Path(source)
    with open(source, "rb") as f:
        doc = tomllib.load(f)
    folder = source.parent.resolve()
    exercise = doc.setdefault("exercise", {})
    exercise["aircraft_files"] = [str(folder / p) for p in exercise.get("aircraft_files", [])]
    for a in doc.get("aircraft", []):
        if "controls" in a:
            a["controls"] = str(folder / a["controls"])
    doc.setdefault("network", {}).update(network or {})
    if aircraft is not None:
        doc["aircraft"] = aircraft
    Path(target).write_text(dump_toml(doc))
    return Path(target)


# --- disnode processes ----------------------------------------------------------------------


class Node:
    """One `disnode run` process (or `command`: `crowd`, say), its log folder and its output
    (stdout and stderr, one file).
    `wrap`, when given, turns the command into the one to run (on a host of netns.Lan, say);
    `preexec` runs in the child before the exec (limits for the test)."""

    def __init__(self, disnode, exercise, folder, duration_s=None, site=None, extra=(),
                 wrap=None, preexec=None, command="run"):
        self.folder = Path(folder)
        self.log = self.folder / "log"
        self.folder.mkdir(parents=True, exist_ok=True)
        command = [disnode, command, str(exercise), "--log", str(self.log)]
        if duration_s is not None:
            command += ["--duration", str(duration_s)]
        if site is not None:
            command += ["--site", str(site)]
        command += list(extra)
        if wrap is not None:
            command = wrap(command)
        self.out = open(self.folder / "output.txt", "wb")
        self.started_unix_s = time.time()
        self.process = subprocess.Popen(command, stdout=self.out, stderr=subprocess.STDOUT,
                                        preexec_fn=preexec)
        self.signal_unix_s = None

    @property
    def pid(self):
        return self.process.pid

    def signal(self, number):
        """Sends a signal and notes when (UNIX time)."""
        self.signal_unix_s = time.time()
        self.process.send_signal(number)

    def wait(self, timeout_s=30):
        """The exit status; kills the process if it has not ended within timeout_s."""
        try:
            rc = self.process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.process.kill()
            rc = self.process.wait()
        self.out.close()
        return rc

    def rss_kib(self):
        """VmRSS of the running process, KiB, or None when it is gone."""
        try:
            for line in Path(f"/proc/{self.pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        except OSError:
            return None
        return None

    def wait_started(self, timeout_s=10):
        """Waits until the node has opened its socket (its "node S:A exercise E" log line);
        False if it did not within timeout_s."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.process.poll() is None:
            if "] node " in self.output():
                return True
            time.sleep(0.02)
        return False

    def cpu_s(self):
        """User plus system CPU time of the running process, s, or None when it is gone."""
        try:
            fields = Path(f"/proc/{self.pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            return None
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def output(self):
        """What the process wrote to standard output and standard error (its log lines)."""
        return (self.folder / "output.txt").read_text(errors="replace")

    def summary(self):
        """summary.json, or None when the node wrote none."""
        path = self.log / "summary.json"
        return json.loads(path.read_text()) if path.exists() else None

    def events(self):
        return read_csv(self.log / "events.csv", numeric=("t", "site", "application", "entity",
                                                          "bytes"))

    def local(self):
        return read_csv(self.log / "local.csv")

    def remote(self):
        return read_csv(self.log / "remote.csv")


def read_csv(path, numeric=None):
    """Rows of a CSV log as dicts; the `numeric` columns (all when None) as floats. A killed
    node may leave its last row cut short: rows with missing cells are left out."""
    rows = []
    if not Path(path).exists():
        return rows
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        for row in reader:
            if None in row.values() or None in row:
                continue
            try:
                rows.append({k: (float(v) if numeric is None or k in numeric else v)
                             for k, v in row.items()})
            except ValueError:
                continue
    return rows


def entity_key(row):
    """(site, application, entity) of a log row or summary entry."""
    return (int(row["site"]), int(row["application"]), int(row["entity"]))


def wait_all(nodes, timeout_s=30):
    """Exit statuses of the nodes, in order."""
    return [n.wait(timeout_s) for n in nodes]


def sleep_until(unix_s):
    time.sleep(max(0.0, unix_s - time.time()))


# --- captures -------------------------------------------------------------------------------

CAPTURE_START_TIMEOUT_S = 20.0


def start_capture(checks, interface, port, wrap=None):
    """tshark writing the interface's datagrams on the port to work/INTERFACE.pcap, returned once
    it says it is capturing; `wrap` turns the command into the one to run (in a namespace)."""
    pcap = checks.work / f"{interface}.pcap"
    err_path = checks.work / f"tshark-{interface}.txt"
    command = ["tshark", "-i", interface, "-f", f"udp port {port}", "-w", str(pcap)]
    with open(err_path, "wb") as err:
        tshark = subprocess.Popen(wrap(command) if wrap else command,
                                  stdout=subprocess.DEVNULL, stderr=err)
    deadline = time.monotonic() + CAPTURE_START_TIMEOUT_S
    while time.monotonic() < deadline and tshark.poll() is None:
        if b"Capturing on" in err_path.read_bytes():
            return tshark, pcap
        time.sleep(0.1)
    tshark.kill()
    tshark.wait()
    raise RuntimeError(f"tshark did not start capturing on {interface}: {err_path.read_text()}")


def stop_capture(tshark):
    """Ends a capture (SIGINT, so that tshark writes out what it has)."""
    tshark.send_signal(signal.SIGINT)
    try:
        tshark.wait(timeout=10)
    except subprocess.TimeoutExpired:
        tshark.kill()
        tshark.wait()


# --- WGS-84 and attitudes (IEEE 1278.1 world coordinates) ------------------------------------

WGS84_A_M = 6378137.0
WGS84_F = 1 / 298.257223563
WGS84_E2 = WGS84_F * (2 - WGS84_F)


def ecef_from_geodetic(lat_deg, lon_deg, h_m):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = WGS84_A_M / math.sqrt(1 - WGS84_E2 * math.sin(lat) ** 2)
    return ((n + h_m) * math.cos(lat) * math.cos(lon),
            (n + h_m) * math.cos(lat) * math.sin(lon),
            (n * (1 - WGS84_E2) + h_m) * math.sin(lat))


def ecef_to_ned_matrix(lat_deg, lon_deg):
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    return ((-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la)),
            (-math.sin(lo), math.cos(lo), 0.0),
            (-math.cos(la) * math.cos(lo), -math.cos(la) * math.sin(lo), -math.sin(la)))


class TangentPlane:
    """The flat NED frame of an exercise origin: ned = R (ecef - origin)."""

    def __init__(self, lat_deg, lon_deg, h_m):
        self.origin = ecef_from_geodetic(lat_deg, lon_deg, h_m)
        self.r = ecef_to_ned_matrix(lat_deg, lon_deg)

    def ned(self, ecef):
        d = [ecef[i] - self.origin[i] for i in range(3)]
        return tuple(sum(self.r[i][j] * d[j] for j in range(3)) for i in range(3))

    def ecef(self, ned):
        return tuple(self.origin[j] + sum(self.r[i][j] * ned[i] for i in range(3))
                     for j in range(3))


def quaternion_from_euler(psi, theta, phi):
    """Body-to-reference quaternion (w, x, y, z) of 3-2-1 angles (yaw, pitch, roll)."""
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def rotation_angle_rad(qa, qb):
    """The angle of the rotation between two unit quaternions (q and -q alike)."""
    dot = abs(sum(a * b for a, b in zip(qa, qb)))
    norm = math.sqrt(sum(a * a for a in qa) * sum(b * b for b in qb))
    return 2 * math.acos(min(1.0, dot / norm))


# --- truth of the owners --------------------------------------------------------------------


class Truth:
    """The truth of aircraft from owners' local.csv files, by (site, entity), interpolated in
    time. Rows of one aircraft more than 1.5 frames apart are a gap (a restart): no truth there."""

    def __init__(self):
        self.rows = {}  # (site, entity) -> rows sorted by t
        self.starts = {}  # (site, entity) -> segment_starts

    def add(self, site, local_rows):
        for r in local_rows:
            self.rows.setdefault((site, int(r["id"])), []).append(r)
        for rows in self.rows.values():
            rows.sort(key=lambda r: r["t"])
        self.starts.clear()

    def segment_starts(self, key):
        """Times at which the truth of key starts after nothing or a gap."""
        if key not in self.starts:
            rows = self.rows.get(key, [])
            self.starts[key] = [b["t"] for a, b in zip([None] + rows, rows)
                                if a is None or b["t"] - a["t"] > 1.5 * FRAME_S]
        return self.starts[key]

    def at(self, key, t):
        """(position (n, e, d), body-to-NED quaternion, speed m/s, body rate rad/s) at t, or
        None outside the truth."""
        rows = self.rows.get(key)
        if not rows or t < rows[0]["t"] or t > rows[-1]["t"]:
            return None
        lo, hi = 0, len(rows) - 1
        while hi - lo > 1:  # rows[lo].t <= t <= rows[hi].t
            mid = (lo + hi) // 2
            if rows[mid]["t"] <= t:
                lo = mid
            else:
                hi = mid
        a, b = rows[lo], rows[hi]
        if b["t"] - a["t"] > 1.5 * FRAME_S:
            return None
        w = 0.0 if b["t"] == a["t"] else (t - a["t"]) / (b["t"] - a["t"])
        near = a if w < 0.5 else b
        position = tuple(a[c] + w * (b[c] - a[c]) for c in ("x_n", "y_e", "z_d"))
        attitude = tuple(near[c] for c in ("q0", "q1", "q2", "q3"))
        rate = math.sqrt(near["p"] ** 2 + near["q"] ** 2 + near["r"] ** 2)
        return position, attitude, near["vt"], rate


POSITION_THRESHOLD_M = 1.0  # [network] position_threshold_m default
ORIENTATION_THRESHOLD_RAD = math.radians(3.0)  # orientation_threshold_deg default
SETTLE_S = 0.1  # remote rows this soon after an owner's truth starts are not compared
MIN_COMPARED_FRACTION = 0.8  # of the remote rows inside an owner's truth


def late_frames(nodes):
    """Frames the nodes ran late or skipped, from their summary.json files."""
    late = 0
    for n in nodes:
        summary = n.summary() or {}
        late += summary.get("late_frames", 0) + summary.get("frames_skipped", 0)
    return late


MAX_LATE_SLACK_FRAMES = 4  # the most frames of slack late frames add to the bounds below


def check_dead_reckoning(checks, name, viewer, truth, owners=()):
    """Every remote.csv row of viewer against the owner's truth at its time.

    Position: within the position threshold plus one frame of motion (the dead-reckoning error
    grows far slower than the aircraft moves). Orientation: within the orientation threshold
    plus two frames of rotation, because an aircraft announced with a fixed-orientation
    algorithm (FPW) is drawn unrotated, so its error grows at the full rotation rate: for up to
    a frame before its owner's once-a-frame check sends a PDU, and up to one more before the
    viewer's once-a-frame read takes it. A frame the viewer or an owner ran late (a busy
    machine) delays that check or that read by as much: each adds a frame to both bounds, up to
    MAX_LATE_SLACK_FRAMES, still far below what a wrong dead reckoning makes. Rows just after an
    owner's truth starts (a restart) are left out: the viewer cannot know of it before the
    first PDU arrives."""
    slack = min(late_frames([viewer, *owners]), MAX_LATE_SLACK_FRAMES)
    position_frames, orientation_frames = 1 + slack, 2 + slack
    rows = viewer.remote()
    inside = compared = 0
    worst_pos = worst_ori = -math.inf  # error minus bound, the worst
    worst_pos_text = worst_ori_text = ""
    for r in rows:
        key = (int(r["site"]), int(r["entity"]))
        state = truth.at(key, r["t"])
        if state is None:
            continue
        inside += 1
        if any(0 <= r["t"] - t0 < SETTLE_S for t0 in truth.segment_starts(key)):
            continue
        compared += 1
        position, attitude, speed_mps, rate_rps = state
        error_m = math.dist(position, (r["x_n"], r["y_e"], r["z_d"]))
        bound_m = POSITION_THRESHOLD_M + speed_mps * position_frames * FRAME_S
        if error_m - bound_m > worst_pos:
            worst_pos = error_m - bound_m
            worst_pos_text = (f"worst {error_m:.3f} m of {bound_m:.3f} m allowed "
                              f"(entity {key}, t {r['t']:.3f})")
        drawn = quaternion_from_euler(r["psi"], r["theta"], r["phi"])
        error_rad = rotation_angle_rad(attitude, drawn)
        bound_rad = ORIENTATION_THRESHOLD_RAD + orientation_frames * rate_rps * FRAME_S
        if error_rad - bound_rad > worst_ori:
            worst_ori = error_rad - bound_rad
            worst_ori_text = (f"worst {math.degrees(error_rad):.3f} deg of "
                              f"{math.degrees(bound_rad):.3f} deg allowed (entity {key}, "
                              f"t {r['t']:.3f})")
    checks.check(inside > 0 and compared >= MIN_COMPARED_FRACTION * inside,
                 f"{name}: remote.csv rows compared with the owners' truth",
                 f"{compared} of {inside} rows inside the truth")
    late = f" ({slack} frames late among them)" if slack else ""
    checks.check(worst_pos <= 0,
                 f"{name}: dead-reckoned positions within threshold + {position_frames} "
                 f"frame(s){late}", worst_pos_text)
    checks.check(worst_ori <= 0,
                 f"{name}: dead-reckoned orientations within threshold + {orientation_frames} "
                 f"frames{late}", worst_ori_text)


# --- Entity State PDUs, packed by hand (docs/wire-format.md) ---------------------------------

ESPDU_SIZE = 144
_ESPDU = struct.Struct(">BBBBIHBB HHHBB BBHBBBB BBHBBBB 3f 3d 3f I B15s 3f 3f B11s I")
assert _ESPDU.size == ESPDU_SIZE


def dis_timestamp(unix_s, absolute=True):
    """A DIS timestamp: units of 3600 / 2^31 s past the hour, low bit 1 when absolute."""
    units = int(round((unix_s % 3600.0) / (3600.0 / 2 ** 31))) % 2 ** 31
    return (units << 1) | (1 if absolute else 0)


def espdu(site, application, entity, *, exercise=1, version=7, timestamp=0,
          location_ecef_m=(0.0, 0.0, 0.0), velocity_ecef_mps=(0.0, 0.0, 0.0),
          orientation_rad=(0.0, 0.0, 0.0), appearance=0, dr_algorithm=2,
          entity_type=(1, 2, 225, 2, 1, 0, 0), marking=b"FLOOD", length=None):
    """An Entity State PDU without parameter records; `length` overrides the length field."""
    return _ESPDU.pack(
        version, exercise, 1, 1, timestamp, ESPDU_SIZE if length is None else length, 0, 0,
        site, application, entity, 1, 0,
        *entity_type, *entity_type,
        *velocity_ecef_mps, *location_ecef_m, *orientation_rad,
        appearance, dr_algorithm, bytes(15), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        1, marking.ljust(11, b"\0")[:11], 0)


def other_pdu(pdu_type, family, length, *, exercise=1, version=7, timestamp=0):
    """A PDU of another type: its 12-byte header, then zeros up to `length`."""
    header = struct.pack(">BBBBIHBB", version, exercise, pdu_type, family, timestamp, length, 0, 0)
    return header + bytes(length - len(header))
