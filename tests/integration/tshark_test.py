"""Wireshark as the independent decoder: tshark captures the loopback interface (capture filter
on this test's port) while node_a.toml and node_b.toml run for a few seconds. Every datagram on
the port must decode as a DIS Entity State PDU, none may be malformed, the counts must match the
senders' summaries, each aircraft's last PDU must be marked deactivated, and each PDU's
timestamp, ECEF location, velocity and orientation (as tshark decodes them) must be the owner's
truth of that frame in local.csv (converted to ECEF here, by this test's own WGS-84).
Needs root for the capture; skips (77) otherwise.
"""

import csv
import io
import math
import os
import subprocess
import time
import tomllib

import harness
from harness import EXERCISES

DURATION_S = 6.0
TIMESTAMP_TOL_S = 3e-6  # a DIS timestamp unit is 1.676 us; tshark prints microseconds
LOCATION_TOL_M = 1e-3  # f64 on the wire, 8 decimals printed
VELOCITY_TOL_MPS = 0.01  # f32 on the wire, 6 significant digits printed
ORIENTATION_TOL_RAD = 1e-4  # f32 on the wire, 6 significant digits printed
DEACTIVATED = 1 << 23  # appearance bit 23

FIELDS = ["frame.protocols", "ip.src", "ip.dst", "ip.ttl", "dis.proto_ver", "dis.exer_id",
          "dis.pdu_type", "dis.pdu_length", "dis.timestamp", "dis.entity_id_site",
          "dis.entity_id_application", "dis.entity_id_entity", "dis.appearance",
          "dis.entity_location.x", "dis.entity_location.y", "dis.entity_location.z",
          "dis.entity_linear_velocity.x", "dis.entity_linear_velocity.y",
          "dis.entity_linear_velocity.z", "dis.entity_orientation.psi",
          "dis.entity_orientation.theta", "dis.entity_orientation.phi"]


def dcm_from_euler(psi, theta, phi):
    """The reference-to-body matrix of 3-2-1 angles (psi = atan2(M01, M00), theta = -asin(M02),
    phi = atan2(M12, M22))."""
    cs, ss = math.cos(psi), math.sin(psi)
    ct, st = math.cos(theta), math.sin(theta)
    cf, sf = math.cos(phi), math.sin(phi)
    return ((ct * cs, ct * ss, -st),
            (sf * st * cs - cf * ss, sf * st * ss + cf * cs, sf * ct),
            (cf * st * cs + sf * ss, cf * st * ss - sf * cs, cf * ct))


def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def transpose(a):
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def angle_between(a, b):
    """The rotation angle of a b^T."""
    m = matmul(a, transpose(b))
    return math.acos(max(-1.0, min(1.0, (m[0][0] + m[1][1] + m[2][2] - 1) / 2)))


def truth_on_the_wire(row, plane):
    """What an ESPDU should carry for a local.csv row: ECEF location and velocity and the
    ECEF-to-body matrix."""
    location = plane.ecef((row["x_n"], row["y_e"], row["z_d"]))
    ned_to_body = dcm_from_euler(row["psi"], row["theta"], row["phi"])
    body_velocity = (row["u"], row["v"], row["w"])
    ned_velocity = [sum(ned_to_body[j][i] * body_velocity[j] for j in range(3)) for i in range(3)]
    ecef_velocity = tuple(sum(plane.r[i][j] * ned_velocity[i] for i in range(3))
                          for j in range(3))
    return location, ecef_velocity, matmul(ned_to_body, plane.r)


def body(checks):
    if os.geteuid() != 0:
        harness.skip("capturing on lo needs root")
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    network = {"group": group, "port": port}
    files = {n: harness.write_exercise(EXERCISES / f"node_{n}.toml", checks.work / f"{n}.toml",
                                       network) for n in "ab"}

    # the capture around the run
    tshark, pcap = harness.start_capture(checks, "lo", port)
    try:
        nodes = {n: checks.node(files[n], n, duration_s=DURATION_S) for n in "ab"}
        status = harness.wait_all(nodes.values(), timeout_s=DURATION_S + 20)
        time.sleep(0.5)
    finally:
        harness.stop_capture(tshark)
    checks.check(status == [0, 0], "both nodes exit 0", f"{status}")

    # what tshark makes of it
    decode = ["tshark", "-r", str(pcap), "-d", f"udp.port=={port},dis"]
    text = subprocess.run(decode + ["-T", "fields", "-E", "header=y", "-E", "separator=,",
                                    "-E", "quote=d"] + sum((["-e", f] for f in FIELDS), []),
                          capture_output=True, text=True, check=True).stdout
    frames = list(csv.DictReader(io.StringIO(text)))
    malformed = subprocess.run(decode + ["-Y", "_ws.malformed"], capture_output=True, text=True,
                               check=True).stdout.strip().splitlines()
    checks.check(len(malformed) == 0, "tshark finds no malformed packet (-Y _ws.malformed)",
                 f"{len(malformed)} malformed")
    not_dis = [f["frame.protocols"] for f in frames if not f["frame.protocols"].endswith(":dis")]
    checks.check(frames and not not_dis, "every datagram on the port decodes as DIS",
                 f"{len(frames)} frames, {len(not_dis)} not DIS: {not_dis[:3]}")
    wrong = [f for f in frames if (f["ip.src"], f["ip.dst"], f["ip.ttl"]) != ("127.0.0.1", group,
                                                                            "0")]
    checks.check(not wrong, f"every datagram goes 127.0.0.1 -> {group} with TTL 0",
                 f"{len(wrong)} otherwise")
    header = {(f["dis.proto_ver"], f["dis.exer_id"], f["dis.pdu_type"], f["dis.pdu_length"])
              for f in frames}
    checks.check(header == {("7", "1", "1", "144")},
                 "every PDU is a 144-byte DIS 7 Entity State PDU of exercise 1", f"{header}")

    # the counts against the senders' summaries
    truth = harness.Truth()
    expected = {}
    for n, node in nodes.items():
        summary = node.summary()
        site = summary["site"]
        truth.add(site, node.local())
        by_site = sum(f["dis.entity_id_site"] == str(site) for f in frames)
        checks.check(by_site == summary["pdus_sent"],
                     f"{n}: PDUs captured from site {site} = summary pdus_sent",
                     f"{by_site} captured, {summary['pdus_sent']} sent")
        for local in summary["local"]:
            expected[(site, local["entity"])] = local["pdus_sent"]
    captured = {}
    for f in frames:
        key = (int(f["dis.entity_id_site"]), int(f["dis.entity_id_entity"]))
        captured.setdefault(key, []).append(f)
    counts = {k: len(v) for k, v in captured.items()}
    checks.check(counts == expected, "PDUs captured per aircraft = the summaries' local pdus_sent",
                 f"captured {counts}, sent {expected}")

    # each aircraft's last PDU, and only that, is marked deactivated
    for key, pdus in sorted(captured.items()):
        flags = [bool(int(f["dis.appearance"], 16) & DEACTIVATED) for f in pdus]
        checks.check(flags[-1] and not any(flags[:-1]),
                     f"{key}: the last PDU and only it is marked deactivated",
                     f"{sum(flags)} of {len(flags)} marked")

    # each PDU carries the truth of the frame its timestamp names
    with open(files["a"], "rb") as f:
        origin = tomllib.load(f)["exercise"]["origin"]
    plane = harness.TangentPlane(origin["latitude_deg"], origin["longitude_deg"],
                                 origin["altitude_m"])
    unmatched, worst = 0, [0.0, 0.0, 0.0]
    for key, pdus in captured.items():
        rows = {round(r["t"] % 3600, 6): r for r in truth.rows.get(key, [])}
        for f in pdus:
            stamp = float(f["dis.timestamp"])
            row = min(rows.items(), key=lambda item: abs(item[0] - stamp), default=(None, None))
            if row[0] is None or abs(row[0] - stamp) > TIMESTAMP_TOL_S:
                unmatched += 1
                continue
            location, velocity, ecef_to_body = truth_on_the_wire(row[1], plane)
            wire_location = [float(f[f"dis.entity_location.{c}"]) for c in "xyz"]
            wire_velocity = [float(f[f"dis.entity_linear_velocity.{c}"]) for c in "xyz"]
            wire_orientation = dcm_from_euler(*(float(f[f"dis.entity_orientation.{c}"])
                                             for c in ("psi", "theta", "phi")))
            worst[0] = max(worst[0], math.dist(location, wire_location))
            worst[1] = max(worst[1], math.dist(velocity, wire_velocity))
            worst[2] = max(worst[2], angle_between(ecef_to_body, wire_orientation))
    checks.check(unmatched == 0, "every PDU's timestamp is a frame time of its owner's local.csv",
                 f"{unmatched} of {len(frames)} without a frame")
    checks.check(worst[0] <= LOCATION_TOL_M, "ECEF locations = the owners' truth",
                 f"worst {worst[0]:.2e} m")
    checks.check(worst[1] <= VELOCITY_TOL_MPS, "ECEF velocities = the owners' truth",
                 f"worst {worst[1]:.2e} m/s")
    checks.check(worst[2] <= ORIENTATION_TOL_RAD, "DIS orientations = the owners' truth",
                 f"worst {worst[2]:.2e} rad")


if __name__ == "__main__":
    harness.run_test("tshark", __doc__, body)
