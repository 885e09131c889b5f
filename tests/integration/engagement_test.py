"""An engagement between two nodes on loopback, decoded by tshark: node A's aircraft fires a
missile at node B's (config/exercises/engagement_{a,b}.toml). The missile flies as an entity of
its own, detonates within its fuze distance of the target, and B, which owns the target, marks
it destroyed (A never does); it falls and crashes. Both nodes' events.csv name the same DIS event
ID; tshark decodes every PDU of the engagement, none malformed, with the values the nodes logged,
and the detonation's location is within the fuze distance of the target's truth in B's
local.csv (an independent check of the miss distance). Needs root for the capture; skips (77)
otherwise.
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

DURATION_S = 30.0  # the missile is fired at 8 s and the target hits the ground about 14 s later
FUZE_M = 30 * 0.3048  # the A-4's missile (config/aircraft/a4.dat)
DEACTIVATED = 1 << 23

FIELDS = ["frame.time_epoch", "frame.protocols", "dis.pdu_type", "dis.entity_id_site",
          "dis.entity_id_application", "dis.entity_id_entity", "dis.site", "dis.application",
          "dis.event_number", "dis.entityKind", "dis.appearance", "dis.detonation.result",
          "dis.detonation.location.x", "dis.detonation.location.y", "dis.detonation.location.z",
          "dis.warhead", "dis.fuse"]


def ids(frame):
    """The entity IDs of a frame, in wire order, as "site:application:entity"."""
    parts = [frame[f"dis.entity_id_{k}"].split("|") for k in ("site", "application", "entity")]
    return [":".join(p) for p in zip(*parts)]


def event_of(frame):
    return ":".join(frame[f"dis.{k}"].split("|")[0] for k in ("site", "application",
                                                               "event_number"))


def body(checks):
    if os.geteuid() != 0:
        harness.skip("capturing on lo needs root")
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    network = {"group": group, "port": port}
    files = {n: harness.write_exercise(EXERCISES / f"engagement_{n}.toml",
                                       checks.work / f"{n}.toml", network) for n in "ab"}

    tshark, pcap = harness.start_capture(checks, "lo", port)
    try:
        nodes = {"b": checks.node(files["b"], "b", duration_s=DURATION_S)}
        nodes["a"] = checks.node(files["a"], "a", duration_s=DURATION_S)
        status = harness.wait_all(nodes.values(), timeout_s=DURATION_S + 30)
        time.sleep(0.5)
    finally:
        harness.stop_capture(tshark)
    checks.check(status == [0, 0], "both nodes exit 0", f"{status}")

    # the logs: A fired and its missile detonated; B's aircraft was hit, destroyed, crashed
    a_events = [e for e in nodes["a"].events() if e["kind"] not in ("sent", "received")]
    b_events = [e for e in nodes["b"].events() if e["kind"] not in ("sent", "received")]
    fired = [e for e in a_events if e["kind"] == "fired"]
    checks.check(len(fired) == 1 and fired[0]["other"] == "2:1:1",
                 "A logs one shot, at B's aircraft 2:1:1", f"{fired}")
    if len(fired) != 1:
        return
    event = fired[0]["event"]
    detonated = [e for e in a_events if e["kind"] == "detonation"]
    checks.check([(e["event"], e["other"]) for e in detonated] == [(event, "2:1:1")],
                 f"A logs one detonation of event {event} at 2:1:1", f"{detonated}")
    for kind in ("hit", "destroyed"):
        rows = [e for e in b_events if e["kind"] == kind]
        checks.check([(e["event"], e["other"], e["entity"]) for e in rows] == [(event, "1:1:1", 1)],
                     f"B logs its aircraft {kind} by 1:1:1 in event {event}", f"{rows}")
    checks.check(not any(e["kind"] in ("hit", "destroyed") for e in a_events),
                 "A decides nothing of what befell B's aircraft", f"{a_events}")
    destroyed_t = next((e["t"] for e in b_events if e["kind"] == "destroyed"), None)
    crashed_t = next((e["t"] for e in b_events if e["kind"] == "crashed"), None)
    checks.check(destroyed_t is not None and crashed_t is not None and crashed_t > destroyed_t,
                 "B's destroyed aircraft falls and crashes", f"destroyed {destroyed_t}, "
                 f"crashed {crashed_t}")

    a_summary, b_summary = nodes["a"].summary(), nodes["b"].summary()
    checks.check((a_summary["battle"]["missiles_fired"], a_summary["battle"]["detonations_sent"],
                  a_summary["local"][0]["missiles_left"], a_summary["local"][0]["damage"])
                 == (1, 1, 1, "none"),
                 "A's summary: one missile fired and detonated, one left, A undamaged",
                 f"{a_summary['battle']}, {a_summary['local'][0]}")
    checks.check((b_summary["battle"]["destroyed"], b_summary["local"][0]["damage"],
                  (b_summary["local"][0]["ground"] or {}).get("touchdown"))
                 == (1, "destroyed", "crashed"),
                 "B's summary: its aircraft destroyed, then crashed",
                 f"{b_summary['battle']}, {b_summary['local'][0]}")

    # tshark: every PDU of the engagement, none malformed, with the values logged
    decode = ["tshark", "-r", str(pcap), "-d", f"udp.port=={port},dis"]
    text = subprocess.run(decode + ["-T", "fields", "-E", "header=y", "-E", "separator=,",
                                    "-E", "quote=d", "-E", "aggregator=|"]
                          + sum((["-e", f] for f in FIELDS), []),
                          capture_output=True, text=True, check=True).stdout
    frames = list(csv.DictReader(io.StringIO(text)))
    malformed = subprocess.run(decode + ["-Y", "_ws.malformed"], capture_output=True, text=True,
                               check=True).stdout.strip().splitlines()
    checks.check(not malformed, "tshark finds no malformed packet", f"{len(malformed)} malformed")
    checks.check(frames and all(f["frame.protocols"].endswith(":dis") for f in frames),
                 "every datagram on the port decodes as DIS", f"{len(frames)} frames")
    by_type = {}
    for f in frames:
        by_type.setdefault(f["dis.pdu_type"], []).append(f)
    fires, detonations = by_type.get("2", []), by_type.get("3", [])
    checks.check(len(fires) == 1 and len(detonations) == 1,
                 "one Fire PDU (type 2) and one Detonation PDU (type 3)",
                 f"{len(fires)} fires, {len(detonations)} detonations")
    if len(fires) != 1 or len(detonations) != 1:
        return
    fire, detonation = fires[0], detonations[0]
    munition = ids(fire)[2]
    checks.check(ids(fire)[:2] == ["1:1:1", "2:1:1"] and event_of(fire) == event,
                 f"the Fire PDU: 1:1:1 at 2:1:1, event {event}",
                 f"{ids(fire)}, event {event_of(fire)}")
    checks.check(ids(detonation) == ["1:1:1", "2:1:1", munition] and event_of(detonation) == event
                 and detonation["dis.detonation.result"] == "2",
                 f"the Detonation PDU: same IDs and event, result 2 (entity proximate detonation)",
                 f"{ids(detonation)}, event {event_of(detonation)}, "
                 f"result {detonation['dis.detonation.result']}")
    checks.check((fire["dis.warhead"], fire["dis.fuse"]) == ("1620", "3700"),
                 "the burst: warhead 1620 (HE blast fragmentation), fuse 3700 (proximity, IR)",
                 f"{fire['dis.warhead']}, {fire['dis.fuse']}")

    # the missile: a munition entity (kind 2) of A's, announced until it detonated, then gone
    states = by_type.get("1", [])
    missile = [f for f in states if ids(f)[0] == munition]
    checks.check(len(missile) >= 2 and all(f["dis.entityKind"].split("|")[0] == "2"
                                           for f in missile),
                 f"the missile {munition} is announced as a munition (kind 2)",
                 f"{len(missile)} PDUs")
    checks.check(missile and int(missile[-1]["dis.appearance"], 16) & DEACTIVATED,
                 "its last PDU is marked deactivated", "")

    # damage bits (3-4) of each aircraft's PDUs: B's destroyed from the detonation on, A's never
    detonation_t = float(detonation["frame.time_epoch"])
    damage = {}
    for f in states:
        if ids(f)[0] in ("1:1:1", "2:1:1"):
            damage.setdefault(ids(f)[0], []).append(
                (float(f["frame.time_epoch"]), (int(f["dis.appearance"], 16) >> 3) & 3))
    checks.check(all(d == 0 for _, d in damage.get("1:1:1", [])),
                 "A's aircraft is never announced damaged", "")
    b_pdus = damage.get("2:1:1", [])
    before = [d for t, d in b_pdus if t < detonation_t]
    after = [d for t, d in b_pdus if t > detonation_t]
    checks.check(before and all(d == 0 for d in before) and after and all(d == 3 for d in after),
                 "B announces its aircraft undamaged before the detonation, destroyed after it",
                 f"before {before[-3:]}, after {after[:3]}")
    checks.check(after and min(t for t, _ in b_pdus if t > detonation_t) - detonation_t < 0.1,
                 "B's first PDU after the detonation goes out at once", "")

    # the detonation's location against B's truth at that moment (local.csv, to ECEF here)
    with open(files["b"], "rb") as f:
        origin = tomllib.load(f)["exercise"]["origin"]
    plane = harness.TangentPlane(origin["latitude_deg"], origin["longitude_deg"],
                                 origin["altitude_m"])
    rows = nodes["b"].local()
    row = min(rows, key=lambda r: abs(r["t"] - detonation_t))
    target = plane.ecef((row["x_n"], row["y_e"], row["z_d"]))
    at = [float(detonation[f"dis.detonation.location.{c}"]) for c in "xyz"]
    speed = math.hypot(row["u"], row["v"], row["w"])
    miss = math.dist(at, target)
    checks.check(miss <= FUZE_M + speed * 0.02,
                 "the detonation is within the fuze distance of the target's truth (B's log)",
                 f"{miss:.2f} m (fuze {FUZE_M:.2f} m)")


if __name__ == "__main__":
    harness.run_test("engagement", __doc__, body)
