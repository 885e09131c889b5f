"""The node on a real network: workstations as network namespaces on one bridge (netns.py), each
running `disnode run` on its own address in 198.18.0.0/24 with TTL 1, as on a LAN.

    python3 tests/integration/lan_test.py --disnode build/bin/disnode --case four

Cases (one ctest test each; each its own namespaces, so they may run in parallel):
  four         four hosts, each its own aircraft: everyone sees everyone within the thresholds;
               a fifth host that has not joined the group receives nothing; on the bridge every
               packet carries TTL 1 and its sender's own address (tshark on the bridge)
  partition    a host's cable out for 20 s: its aircraft leave the others' tables 12 +- 1 s
               after the last PDU heard, and theirs leave its table; plugged back in, everyone
               rejoins within one heartbeat (5 s); no node fails or logs an error
  slow_link    a host flying 200 aircraft behind a 96 kbit/s token bucket: it keeps 60 Hz (late
               frames under 2 %), counts what the kernel refuses, and within 12 s the others see
               every aircraft
  late_joiner  a host that starts 30 s after the others sees every aircraft within a heartbeat
  shared_host  two nodes on one host and one on another: all see each other
  identity     two hosts started from one exercise file (interface eth0): both warn of the
               identity conflict; after --application sets them apart both see each other
               (identity.py)
  manage       three hosts flying, a fourth whose cable is out, an instructor on a fifth:
               `disnode manage` freeze, resume and stop are acknowledged by the three, remove
               and create by the one asked (its aircraft leaves and joins again), positions do
               not advance while frozen, the unreachable one is reported as never answering;
               tshark decodes every management PDU
  interest     area of interest on an IGMP-snooping switch with its querier: interest over
               everything, every host sees every other; 20 km of it, two hosts 5 km apart see
               each other and nothing of a third 100 km away, and the switch carries no
               datagram between them and it (tshark on the switch's ports)
  crossing     the same switch, 1 km cells: a host's aircraft flies 4 km east at 250 m/s from
               over one circling aircraft towards another; it joins the cells ahead and leaves
               those behind when its own track says, hears the first from the start and not
               after its cell is beyond radius + margin, the second only once its cell is
               within the radius, and the switch carries it the second's datagrams only then
Skipped (77) when not root or when namespaces cannot be made here.
"""

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402
import identity  # noqa: E402
import netns  # noqa: E402

GROUP, PORT = harness.own_network()
HEARTBEAT_S = harness.HEARTBEAT_S
TIMEOUT_S = harness.TIMEOUT_S
EXERCISES = harness.EXERCISES
DEMO = ["node_a", "node_b", "node_c"]  # the demo's exercises, host k flies DEMO[(k-1) % 3]
FRAME_S = harness.FRAME_S
BUSY_FRACTION = 0.01  # a light node late this often: the machine is too busy to judge frame rate


def lan_exercise(checks, lan, k, source=None, aircraft=None, name=None):
    """An exercise for host k: the demo's (or `source`'s) aircraft, on host k's address, TTL 1."""
    source = source or EXERCISES / f"{DEMO[(k - 1) % 3]}.toml"
    target = checks.work / f"{name or f'ws{k}'}.toml"
    network = {"group": GROUP, "port": PORT, "interface": lan.address(k), "ttl": 1}
    return harness.write_exercise(source, target, network, aircraft)


def start(checks, lan, k, name=None, site=None, duration_s=None, exercise=None):
    """`disnode run` on host k as DIS site `site` (default k)."""
    exercise = exercise or lan_exercise(checks, lan, k, name=name)
    return checks.node(exercise, name or f"ws{k}", duration_s=duration_s, site=site or k,
                       wrap=lambda argv: lan.on(k, argv))


def local_keys(node):
    """(site, application, entity) of a node's own aircraft, from its summary."""
    s = node.summary()
    return {(s["site"], s["application"], a["entity"]) for a in s["local"]}


def seen_keys(node):
    """Remote entities a node's summary lists with at least one PDU."""
    return {harness.entity_key(r) for r in node.summary()["remote"] if r["pdus"] > 0}


def no_errors(checks, nodes, status):
    for n, rc in zip(nodes, status):
        text = n.output()
        bad = [line for line in text.splitlines() if "[error]" in line or "[critical]" in line]
        checks.check(rc == 0 and not bad, f"{n.folder.name}: exits 0 and logs no error",
                     f"exit {rc}; {bad[:2]}")


def everyone_sees_everyone(checks, nodes):
    for viewer in nodes:
        others = set().union(*(local_keys(n) for n in nodes if n is not viewer))
        missing = others - seen_keys(viewer)
        checks.check(not missing, f"{viewer.folder.name} sees every other host's aircraft",
                     f"{len(others) - len(missing)} of {len(others)}; missing {sorted(missing)}")


# --- cases ----------------------------------------------------------------------------------


def case_four(checks, lan):
    duration_s = 14
    tshark, pcap = harness.start_capture(checks, "br0", PORT, wrap=lan.on_switch)

    # host 5 listens on the port without joining the group
    listener = subprocess.Popen(lan.on(5, [sys.executable, "-c", (
        "import socket, sys, time\n"
        "s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)\n"
        "s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)\n"
        f"s.bind(('', {PORT})); s.settimeout(0.2); n = 0\n"
        f"end = time.monotonic() + {duration_s + 4}\n"
        "while time.monotonic() < end:\n"
        "    try:\n"
        "        s.recv(9000); n += 1\n"
        "    except socket.timeout:\n"
        "        pass\n"
        "print(n)\n")]), stdout=subprocess.PIPE, text=True)

    try:
        nodes = [start(checks, lan, k, duration_s=duration_s) for k in range(1, 5)]
        status = harness.wait_all(nodes, timeout_s=duration_s + 20)
    finally:
        time.sleep(0.5)
        harness.stop_capture(tshark)
    heard = int(listener.communicate(timeout=30)[0].strip() or -1)

    no_errors(checks, nodes, status)
    everyone_sees_everyone(checks, nodes)
    truth = harness.Truth()
    for n in nodes:
        truth.add(n.summary()["site"], n.local())
    for n in nodes:
        harness.check_dead_reckoning(checks, n.folder.name, n, truth, owners=nodes)
    checks.check(heard == 0, "host 5, not in the group, receives nothing on the port",
                 f"{heard} datagrams")

    # the bridge: TTL 1, each sender's own address, every PDU the senders counted
    fields = subprocess.run(["tshark", "-r", str(pcap), "-d", f"udp.port=={PORT},dis", "-T",
                             "fields", "-E", "separator=,", "-e", "ip.src", "-e", "ip.dst",
                             "-e", "ip.ttl", "-e", "dis.entity_id_site", "-e", "frame.time_epoch"],
                            capture_output=True, text=True, check=True).stdout.splitlines()
    rows = [line.split(",") for line in fields if line]
    wrong = [r for r in rows if r[2] != "1" or r[1] != GROUP or r[0] != lan.address(int(r[3]))]
    checks.check(rows and not wrong,
                 "every packet on the bridge: TTL 1, to the group, from its site's host address",
                 f"{len(rows)} packets, {len(wrong)} otherwise: {wrong[:2]}")
    for n in nodes:
        site = n.summary()["site"]
        on_wire = sum(1 for r in rows if r[3] == str(site))
        checks.check(on_wire == n.summary()["pdus_sent"],
                     f"site {site}: PDUs on the bridge = its pdus_sent",
                     f"{on_wire} on the bridge, {n.summary()['pdus_sent']} sent")
    if rows:
        times = [float(r[4]) for r in rows]
        span = max(times) - min(times)
        print(f"figure: {len(rows)} PDUs on the bridge in {span:.1f} s = "
              f"{len(rows) / max(span, 1e-9):.2f} PDUs/s (four hosts, six aircraft)", flush=True)


def events_of(node, kind, site=None):
    return [e for e in node.events() if e["kind"] == kind and (site is None or e["site"] == site)]


def case_partition(checks, lan):
    cut_at_s, cut_s, after_s = 8.0, 20.0, 8.0
    duration_s = cut_at_s + cut_s + after_s
    nodes = [start(checks, lan, k, duration_s=duration_s) for k in range(1, 4)]
    for n in nodes:
        checks.check(n.wait_started(), f"{n.folder.name} started")
    t0 = time.time()
    harness.sleep_until(t0 + cut_at_s)
    lan.set_link(3, False)
    cut_unix_s = time.time()
    harness.sleep_until(cut_unix_s + cut_s)
    lan.set_link(3, True)
    heal_unix_s = time.time()
    status = harness.wait_all(nodes, timeout_s=duration_s + 20)
    no_errors(checks, nodes, status)

    cut, healed = nodes[2], nodes[:2]
    drop_times = []
    for viewer, sites in [(v, [3]) for v in healed] + [(cut, [1, 2])]:
        for site in sites:
            heard = [e["t"] for e in events_of(viewer, "received", site) if e["t"] < cut_unix_s]
            left = [e["t"] for e in events_of(viewer, "left", site)
                    if cut_unix_s < e["t"] < heal_unix_s + 1]
            keys = {harness.entity_key(e) for e in events_of(viewer, "left", site)
                    if cut_unix_s < e["t"] < heal_unix_s + 1}
            expected = {k for n in nodes for k in local_keys(n) if k[0] == site}
            if not heard or not left:
                checks.check(False, f"{viewer.folder.name}: site {site} leaves during the cut",
                             f"{len(heard)} PDUs before, {len(left)} left events")
                continue
            after = max(left) - max(heard)
            drop_times.append(after)
            checks.check(keys == expected and abs(after - TIMEOUT_S) <= 1.0,
                         f"{viewer.folder.name}: site {site}'s aircraft leave "
                         f"{TIMEOUT_S:.0f} +- 1 s after the last PDU heard",
                         f"{after:.2f} s, {sorted(keys)}")
            joined = [e["t"] for e in events_of(viewer, "joined", site) if e["t"] > heal_unix_s]
            rejoined = {harness.entity_key(e) for e in events_of(viewer, "joined", site)
                        if e["t"] > heal_unix_s}
            late = max(joined) - heal_unix_s if joined else math.inf
            checks.check(rejoined == expected and late <= HEARTBEAT_S + 0.5,
                         f"{viewer.folder.name}: site {site}'s aircraft rejoin within a heartbeat "
                         "of the cable going back in", f"{late:.2f} s, {sorted(rejoined)}")
    if drop_times:
        print(f"figure: dropped {min(drop_times):.2f}..{max(drop_times):.2f} s after the last "
              f"PDU heard; link down {cut_s:.0f} s", flush=True)


def autonomous_fleet(count):
    """`count` A-4s in steady level turns, spread on a grid, one DIS entity each."""
    return [{"id": i + 1, "type": 4, "status": 1, "airspeed_mps": 150.0, "bank_deg": 20.0,
             "position_ned_m": [300.0 * (i % 20), 300.0 * (i // 20), -1500.0 - 10.0 * i],
             "attitude_deg": [float(i * 7 % 360), 0.0, 0.0], "marking": f"FLEET {i + 1}"}
            for i in range(count)]


def case_slow_link(checks, lan):
    aircraft, duration_s = 200, 18.0
    lan.limit_egress(1, "96kbit")
    watcher = start(checks, lan, 2, duration_s=duration_s + 2)
    checks.check(watcher.wait_started(), "the watching host started")
    fleet = lan_exercise(checks, lan, 1, source=EXERCISES / "node_a.toml",
                         aircraft=autonomous_fleet(aircraft), name="fleet")
    flyer = checks.node(fleet, "fleet", duration_s=duration_s, site=1,
                        wrap=lambda argv: lan.on(1, argv))
    checks.check(flyer.wait_started(), "the fleet's host started")
    start_unix_s = time.time()
    status = harness.wait_all([flyer, watcher], timeout_s=duration_s + 25)
    no_errors(checks, [flyer, watcher], status)

    # frame rate: judged only when the watcher, a light node, shows the machine could keep 60 Hz
    # (as the flood test judges it)
    s, w = flyer.summary(), watcher.summary()
    late = f"{s['late_frames']} late, {s['frames_skipped']} skipped of {s['frames']}"
    if w["late_frames"] > BUSY_FRACTION * w["frames"]:
        print(f"note: frame rate not judged, the machine is busy (the watcher was late "
              f"{w['late_frames']} times in {w['frames']} frames): {late}", flush=True)
    else:
        checks.check(s["late_frames"] < 0.02 * s["frames"],
                     "the capped host keeps 60 Hz (late frames under 2 %)", late)
    refused = len(events_of(flyer, "send_error"))
    checks.check(refused == s["send_errors"],
                 "what the kernel refused is counted (send_error events = send_errors)",
                 f"{refused} events, {s['send_errors']} counted")
    joined = {}
    for e in events_of(watcher, "joined", 1):
        joined.setdefault(harness.entity_key(e), e["t"])
    last = max(joined.values()) - start_unix_s if joined else math.inf
    checks.check(len(joined) == aircraft and last <= 12.0,
                 "within 12 s the other host sees every aircraft",
                 f"{len(joined)} of {aircraft}, the last {last:.1f} s after the start")
    qdisc = lan.tc_stats(1).split("\n")[1:3]
    print(f"figure: capped link: {s['late_frames']} late frames of {s['frames']}, "
          f"{s['send_errors']} sends refused, all {len(joined)} seen after {last:.1f} s; "
          f"tbf: {' '.join(' '.join(qdisc).split())}", flush=True)


def case_late_joiner(checks, lan):
    late_s, stay_s = 30.0, 8.0
    early = [start(checks, lan, k, duration_s=late_s + stay_s + 2) for k in (1, 2)]
    for n in early:
        checks.check(n.wait_started(), f"{n.folder.name} started")
    harness.sleep_until(time.time() + late_s)
    joiner = start(checks, lan, 3, duration_s=stay_s)
    checks.check(joiner.wait_started(), "the late joiner started")
    start_unix_s = time.time()
    status = harness.wait_all(early + [joiner], timeout_s=late_s + stay_s + 25)
    no_errors(checks, early + [joiner], status)
    expected = local_keys(early[0]) | local_keys(early[1])
    joined = {}
    for e in events_of(joiner, "joined"):
        joined.setdefault(harness.entity_key(e), e["t"])
    last = max(joined.values()) - start_unix_s if joined else math.inf
    checks.check(set(joined) == expected and last <= HEARTBEAT_S + 0.5,
                 "the late joiner sees every aircraft within one heartbeat",
                 f"{len(joined)} of {len(expected)}, the last {last:.2f} s after its start")
    everyone_sees_everyone(checks, early + [joiner])


def case_shared_host(checks, lan):
    duration_s = 9
    a = start(checks, lan, 1, name="ws1_a", site=1, duration_s=duration_s)
    b = start(checks, lan, 1, name="ws1_b", site=2, duration_s=duration_s,
              exercise=lan_exercise(checks, lan, 1, source=EXERCISES / "node_b.toml",
                                    name="ws1_b"))
    c = start(checks, lan, 2, name="ws2", site=3, duration_s=duration_s,
              exercise=lan_exercise(checks, lan, 2, source=EXERCISES / "node_c.toml"))
    status = harness.wait_all([a, b, c], timeout_s=duration_s + 20)
    no_errors(checks, [a, b, c], status)
    everyone_sees_everyone(checks, [a, b, c])


def case_identity(checks, lan):
    # one file for both hosts, as copied from one workstation to the other: the interface by
    # its name, which each host has
    network = {"group": GROUP, "port": PORT, "interface": "eth0", "ttl": 1}
    shared = harness.write_exercise(EXERCISES / "node_a.toml", checks.work / "shared.toml",
                                    network)

    def start_on(k, name, extra):
        node = checks.node(shared, name, duration_s=identity.DURATION_S, extra=extra,
                           wrap=lambda argv: lan.on(k, argv))
        node.wait_started()
        return node

    identity.scenario(checks, start_on, {k: lan.address(k) for k in (1, 2)})


def manage(checks, lan, k, exercise, *arguments):
    """`disnode manage` on host k: its exit status and output."""
    done = subprocess.run(lan.on(k, [checks.disnode, "manage", str(exercise), *arguments]),
                          capture_output=True, text=True, timeout=60)
    print(done.stdout + done.stderr, flush=True)
    return done.returncode, done.stdout


def answers(output):
    """{"site:application": "acknowledged: able to comply" | "never answered" | ...} of manage's
    output."""
    found = {}
    for line in output.splitlines():
        words = line.split(maxsplit=1)
        if line.startswith("  ") and len(words) == 2 and ":" in words[0]:
            found[words[0]] = words[1].split(" (")[0]
    return found


def case_manage(checks, lan):
    able = "acknowledged: able to comply"
    tshark, pcap = harness.start_capture(checks, "br0", PORT, wrap=lan.on_switch)
    try:
        # hosts 1-3 fly; host 5 runs a node whose cable is out; host 4 is the instructor
        lan.set_link(5, False)
        nodes = [start(checks, lan, k, duration_s=60) for k in (1, 2, 3, 5)]
        for n in nodes:
            n.wait_started()
        time.sleep(2)
        instructor = lan_exercise(checks, lan, 4, name="instructor")
        rc, out = manage(checks, lan, 4, instructor, "freeze", "--timeout", "8")
        checks.check(rc == 0 and answers(out) == {"1:1": able, "2:1": able, "3:1": able},
                     "manage freeze: the three reachable nodes acknowledge, exit 0",
                     f"exit {rc}, {answers(out)}")
        time.sleep(3)
        rc, out = manage(checks, lan, 4, instructor, "freeze", "--to", "1:1", "--to", "2:1",
                         "--to", "3:1", "--to", "5:1", "--timeout", "3")
        checks.check(rc == 1 and answers(out) == {"1:1": able, "2:1": able, "3:1": able,
                                                  "5:1": "never answered"},
                     "manage freeze --to four: the unreachable one never answered, exit 1",
                     f"exit {rc}, {answers(out)}")
        rc, out = manage(checks, lan, 4, instructor, "resume", "--timeout", "8")
        checks.check(rc == 0 and answers(out) == {"1:1": able, "2:1": able, "3:1": able},
                     "manage resume: the three acknowledge, exit 0", f"exit {rc}, {answers(out)}")
        # one aircraft of host 2 out of the exercise and back; one it does not have
        time.sleep(1)
        rc, out = manage(checks, lan, 4, instructor, "remove", "--to", "2:1:5", "--timeout", "8")
        checks.check(rc == 0 and answers(out) == {"2:1:5": able},
                     "manage remove --to 2:1:5: acknowledged, exit 0", f"exit {rc}, {answers(out)}")
        rc, out = manage(checks, lan, 4, instructor, "remove", "--to", "2:1:9", "--to", "2:1:5",
                         "--timeout", "4")
        unable = "acknowledged: unable to comply"
        checks.check(rc == 1 and answers(out) == {"2:1:9": unable, "2:1:5": unable},
                     "manage remove of an aircraft host 2 lacks or removed: unable, exit 1",
                     f"exit {rc}, {answers(out)}")
        time.sleep(2)
        rc, out = manage(checks, lan, 4, instructor, "create", "--to", "2:1:5", "--timeout", "8")
        checks.check(rc == 0 and answers(out) == {"2:1:5": able},
                     "manage create --to 2:1:5: acknowledged, exit 0", f"exit {rc}, {answers(out)}")
        time.sleep(2)
        rc, out = manage(checks, lan, 4, instructor, "stop", "--timeout", "8")
        checks.check(rc == 0, "manage stop: exit 0", f"exit {rc}")
        status = harness.wait_all(nodes[:3], timeout_s=10)
        nodes[3].signal(signal.SIGINT)
        nodes[3].wait()
    finally:
        time.sleep(0.5)
        harness.stop_capture(tshark)

    no_errors(checks, nodes[:3], status)
    # host 1 saw host 2's aircraft 5 leave (deactivated) and join again (then leave at the
    # stop, if it heard that); host 2 logged why
    seen = [e["kind"] for e in nodes[0].events()
            if (e["site"], e["application"], e["entity"]) == (2, 1, 5)
            and e["kind"] in ("joined", "left")]
    checks.check(seen[:3] == ["joined", "left", "joined"] and len(seen) <= 4,
                 "ws1: host 2's aircraft 5 joined, left when removed, joined when created",
                 str(seen))
    changes = [(e["kind"], e["other"]) for e in nodes[1].events()
               if e["kind"] in ("created", "removed")]
    checks.check(changes == [("removed", "1:65533:0"), ("created", "1:65533:0")],
                 "ws2: events.csv says who removed and created its aircraft", str(changes))
    present = {a["entity"]: a["present"] for a in nodes[1].summary()["local"]}
    checks.check(present == {2: True, 5: True}, "ws2: both aircraft present at the end",
                 str(present))
    for n in nodes[:3]:
        name = n.folder.name
        checks.check(n.summary()["management"]["ended_by"] == "termination by 1:65533",
                     f"{name}: summary.json says the stop ended its run",
                     str(n.summary()["management"]))
        frozen = [e["t"] for e in n.events() if e["kind"] == "frozen"]
        resumed = [e["t"] for e in n.events() if e["kind"] == "resumed"]
        if not checks.check(len(frozen) == 1 and len(resumed) == 1,
                            f"{name}: one frozen and one resumed event", f"{frozen}, {resumed}"):
            continue
        rows = n.local()
        still = [r for r in rows if frozen[0] < r["t"] < resumed[0]]
        after = [r for r in rows if r["t"] > resumed[0] + 0.5]
        moved_frozen = max((abs(r["x_n"] - still[0]["x_n"]) + abs(r["y_e"] - still[0]["y_e"])
                            for r in still if r["id"] == still[0]["id"]), default=None)
        checks.check(len(still) > 100 and moved_frozen == 0,
                     f"{name}: positions do not advance while frozen",
                     f"{len(still)} rows frozen, moved {moved_frozen} m")
        checks.check(after and abs(after[-1]["x_n"] - after[0]["x_n"]) +
                     abs(after[-1]["y_e"] - after[0]["y_e"]) > 10,
                     f"{name}: they fly on after the resume", f"{len(after)} rows")

    # Wireshark's decoder: every management PDU well formed, each acknowledgement answering one
    # of the requests by its request ID
    fields = subprocess.run(["tshark", "-r", str(pcap), "-d", f"udp.port=={PORT},dis", "-T",
                             "fields", "-E", "separator=,", "-e", "dis.pdu_type", "-e",
                             "dis.request_id", "-e", "dis.response_flag", "-e", "_ws.malformed"],
                            capture_output=True, text=True, check=True).stdout.splitlines()
    rows = [line.split(",") for line in fields if line and not line.startswith("1,")]
    requests = {r[1] for r in rows if r[0] in ("11", "12", "13", "14")}
    acks = [r for r in rows if r[0] == "15"]
    malformed = [r for r in rows if r[3]]
    kinds = {r[0] for r in rows}
    checks.check(requests and acks and not malformed and all(a[1] in requests for a in acks)
                 and {"11", "12", "13", "14", "15"} <= kinds,
                 "tshark: the requests and acknowledgements decode, each ack names a request",
                 f"{len(requests)} requests, {len(acks)} acks, {len(malformed)} malformed")


def case_interest(checks, lan):
    """Area of interest on an IGMP-snooping switch: host 1 at the origin, host 3 5 km east of it,
    host 2 100 km north. Interest over everything (radius 200 km): every host sees every
    aircraft. Then 20 km: hosts 1 and 3 see each other and nothing of host 2, which sees
    neither, and the switch carries no datagram of hosts 1 and 3 to host 2's port nor of host 2
    to host 1's (counted on the ports, tshark)."""
    offsets_m = {1: (0.0, 0.0), 2: (100000.0, 0.0), 3: (0.0, 5000.0)}
    with open(EXERCISES / "node_a.toml", "rb") as f:
        source = harness.tomllib.load(f)

    def exercise(k, radius_m, run):
        aircraft = []
        for a in source["aircraft"]:
            a = dict(a)
            x, y, z = a["position_ned_m"]
            a["position_ned_m"] = [x + offsets_m[k][0], y + offsets_m[k][1], z]
            if "controls" in a:
                a["controls"] = str(EXERCISES / a["controls"])
            aircraft.append(a)
        network = {"group": GROUP, "port": PORT, "interface": lan.address(k), "ttl": 1,
                   "area_of_interest": {"cell_m": 10000.0, "radius_m": radius_m,
                                        "margin_m": 2000.0, "groups": "239.2.0.0/16"}}
        return harness.write_exercise(EXERCISES / "node_a.toml",
                                      checks.work / f"ws{k}-{run}.toml", network, aircraft)

    def fly(radius_m, run):
        captures = {k: harness.start_capture(checks, f"ws{k}", PORT, wrap=lan.on_switch)
                    for k in (1, 2)}
        try:
            nodes = {k: start(checks, lan, k, name=f"ws{k}-{run}", duration_s=8,
                              exercise=exercise(k, radius_m, run)) for k in (1, 2, 3)}
            status = harness.wait_all(list(nodes.values()), timeout_s=30)
        finally:
            time.sleep(0.5)
            for tshark, _ in captures.values():
                harness.stop_capture(tshark)
        no_errors(checks, list(nodes.values()), status)
        heard = {k: {r["site"] for r in n.summary()["remote"] if r["pdus"] > 0}
                 for k, n in nodes.items()}
        # the sources of the DIS datagrams the switch sent out of each port (to its host)
        sent_to = {}
        for k, (_, pcap) in captures.items():
            rows = subprocess.run(["tshark", "-r", str(pcap), "-T", "fields", "-e", "ip.src",
                                   "-e", "ip.dst"], capture_output=True, text=True,
                                  check=True).stdout.split()
            sources = rows[0::2]
            sent_to[k] = {src: sources.count(src) for src in set(sources)
                          if src != lan.address(k)}
        return nodes, heard, sent_to

    _, heard, sent_to = fly(200000.0, "all")
    checks.check(heard == {1: {2, 3}, 2: {1, 3}, 3: {1, 2}},
                 "interest over everything: every host sees every other", str(heard))
    # the control of the port counts: then the switch did carry them to host 2
    checks.check(sent_to[2].get(lan.address(1), 0) > 0 and sent_to[2].get(lan.address(3), 0) > 0,
                 "interest over everything: the switch sent host 2 hosts 1's and 3's datagrams",
                 str(sent_to[2]))
    nodes, heard, sent_to = fly(20000.0, "near")
    checks.check(heard == {1: {3}, 2: set(), 3: {1}},
                 "20 km of interest: hosts 1 and 3 see each other, host 2 none, none host 2",
                 str(heard))
    checks.check(sent_to[2] == {}, "the switch sent host 2 nothing of hosts 1 and 3",
                 str(sent_to[2]))
    checks.check(sent_to[1].get(lan.address(3), 0) > 0 and lan.address(2) not in sent_to[1],
                 "the switch sent host 1 host 3's datagrams and none of host 2's",
                 str(sent_to[1]))
    area = nodes[1].summary()["area_of_interest"]
    checks.check(area["groups_joined"] >= 20 and area["receiving_sockets"] >= 2
                 and area["join_failures"] == 0,
                 "host 1 holds its cells' groups on more than one socket (20 a socket here)",
                 str(area))


# the crossing: a small grid, so that 16 s at 250 m/s crosses four cells
CROSS_CELL_M, CROSS_RADIUS_M, CROSS_MARGIN_M = 1000.0, 1000.0, 500.0
CROSS_GROUPS = "239.2.0.0/16"  # 256 x 256 cells: no group comes round again within this flight
CROSS_SPEED_MPS, CROSS_FLIGHT_S = 250.0, 16.0
# everyone's: a circling aircraft is heard within 1.5 s of a join; and not a divisor of the 4 s
# between host 1's crossings, so that its heartbeats do not fall on them
CROSS_HEARTBEAT_S = 1.5
INTEREST_PERIOD_S = 0.5  # the node's update of what it holds (docs/area-of-interest.md)
LATE_S = 0.25  # a frame or a few late on a busy machine
LAST_MEMBER_S = 2.0  # the bridge's last-member queries (2 x mcast_last_member_interval 1 s)


def cross_group(cell):
    """The group of cell (i, j) in CROSS_GROUPS, as docs/area-of-interest.md lays it out."""
    first, bits = CROSS_GROUPS.split("/")
    b = 32 - int(bits)
    rows, columns = 2 ** ((b + 1) // 2), 2 ** (b // 2)
    a = [int(x) for x in first.split(".")]
    n = (a[0] << 24 | a[1] << 16 | a[2] << 8 | a[3]) + (cell[0] % rows) * columns \
        + cell[1] % columns
    return ".".join(str(n >> s & 255) for s in (24, 16, 8, 0))


def cross_cell(row):
    return (math.floor(row["x_n"] / CROSS_CELL_M), math.floor(row["y_e"] / CROSS_CELL_M))


def cell_distance(cell, row):
    """Horizontal distance from a local.csv row's position to the nearest point of the cell."""
    lo_n, lo_e = cell[0] * CROSS_CELL_M, cell[1] * CROSS_CELL_M
    dn = max(lo_n - row["x_n"], 0.0, row["x_n"] - lo_n - CROSS_CELL_M)
    de = max(lo_e - row["y_e"], 0.0, row["y_e"] - lo_e - CROSS_CELL_M)
    return math.hypot(dn, de)


def first_time(rows, condition, after=-math.inf):
    """t of the first row after `after` for which condition(row) holds, or None."""
    return next((r["t"] for r in rows if r["t"] > after and condition(r)), None)


def case_crossing(checks, lan):
    """Area of interest on an IGMP-snooping switch, flying across it: host 1's aircraft flies
    due east at 250 m/s over 1 km cells (1 km of interest, 0.5 km of margin) from above host 3's
    aircraft, circling, towards host 2's, circling 4 km east. Host 1 joins each column of cells
    ahead and leaves each behind, at the times its own track (local.csv) gives; it hears host 3
    from the start and not once it is beyond radius + margin of its cell, host 2 only once its
    cell comes within the radius, and the switch carries host 2's datagrams to host 1's port only
    then (tshark on the port)."""
    # circles of 60 m/s banked 45 deg: 367 m of radius round a cell's middle, inside the cell
    turn_m = 60.0 ** 2 / (9.80665 * math.tan(math.radians(45.0)))
    places = {1: (500.0, 300.0), 3: (500.0, 500.0 - turn_m), 2: (500.0, 4500.0 - turn_m)}
    marking = {1: "CROSSER", 2: "AHEAD", 3: "BEHIND"}

    def exercise(k):
        if k == 1:  # straight and level, due east
            a = {"id": 1, "status": 1, "airspeed_mps": CROSS_SPEED_MPS, "bank_deg": 0.0,
                 "attitude_deg": [90.0, 0.0, 0.0], "position_ned_m": [*places[k], -3000.0]}
        else:  # a level turn to the right, heading north at the west of its circle
            a = {"id": 1, "status": 1, "airspeed_mps": 60.0, "bank_deg": 45.0,
                 "position_ned_m": [*places[k], -1000.0]}
        a["marking"] = marking[k]
        network = {"group": GROUP, "port": PORT, "interface": lan.address(k), "ttl": 1,
                   "heartbeat_s": CROSS_HEARTBEAT_S,
                   "area_of_interest": {"cell_m": CROSS_CELL_M, "radius_m": CROSS_RADIUS_M,
                                        "margin_m": CROSS_MARGIN_M, "groups": CROSS_GROUPS}}
        return harness.write_exercise(EXERCISES / "node_a.toml", checks.work / f"ws{k}.toml",
                                      network, [a])

    tshark, pcap = harness.start_capture(checks, "ws1", PORT, wrap=lan.on_switch)
    try:
        # the circling ones first, so that they are on the air when host 1 starts; they stop
        # when it has flown (SIGINT), their duration only a bound
        circling = {k: start(checks, lan, k, duration_s=CROSS_FLIGHT_S + 10,
                             exercise=exercise(k)) for k in (2, 3)}
        for n in circling.values():
            checks.check(n.wait_started(), f"{n.folder.name} started")
        crosser = start(checks, lan, 1, duration_s=CROSS_FLIGHT_S, exercise=exercise(1))
        status = harness.wait_all([crosser], timeout_s=CROSS_FLIGHT_S + 15)
        for n in circling.values():
            n.signal(signal.SIGINT)
        status += harness.wait_all(list(circling.values()), timeout_s=10)
    finally:
        time.sleep(0.5)
        harness.stop_capture(tshark)
    nodes = [crosser, circling[2], circling[3]]
    no_errors(checks, nodes, status)

    # the oracle: each aircraft's own positions, and the cells' squares
    track = [r for r in crosser.local() if r["id"] == 1]
    if not checks.check(len(track) > 100, "host 1's track in its local.csv", f"{len(track)} rows"):
        return
    start_s, end_s = track[0]["t"], track[-1]["t"]
    at = {}  # host -> the cell its circling aircraft stays in
    for k in (2, 3):
        cells = {cross_cell(r) for r in circling[k].local()}
        checks.check(len(cells) == 1, f"host {k}'s aircraft circles inside one cell",
                     str(sorted(cells)))
        at[k] = min(cells)
    east = track[-1]["y_e"] - track[0]["y_e"]
    checks.check(abs(east - CROSS_SPEED_MPS * (end_s - start_s)) < 50.0 and
                 abs(track[-1]["x_n"] - track[0]["x_n"]) < 1.0,
                 "host 1's aircraft flies due east at 250 m/s",
                 f"{east:.0f} m east in {end_s - start_s:.2f} s")

    # when each cell near the track came within the radius, and went beyond radius + margin
    near = [(i, j) for i in range(-3, 4) for j in range(-3, 10)]
    reach, beyond = {}, {}
    for cell in near:
        t = first_time(track, lambda r: cell_distance(cell, r) <= CROSS_RADIUS_M)
        if t is None:
            continue
        reach[cell] = t
        out = first_time(track, lambda r: cell_distance(cell, r) > CROSS_RADIUS_M +
                         CROSS_MARGIN_M, after=t)
        if out is not None:
            beyond[cell] = out
    cell_of_group = {cross_group(c): c for c in near}
    checks.check(len(cell_of_group) == len(near), "no two cells near the track share a group")

    events = crosser.events()
    joined = [(e["t"], e["group"]) for e in events if e["kind"] == "group_joined"]
    left = [(e["t"], e["group"]) for e in events if e["kind"] == "group_left"]
    first_update_s = joined[0][0] if joined else math.inf
    later = [(t, g) for t, g in joined if t > first_update_s]
    initial = len(joined) - len(later)
    # the cells reached by the last update the node surely made, and those it may have
    sure = end_s - INTEREST_PERIOD_S - LATE_S
    must_join = {cross_group(c) for c, t in reach.items() if t <= sure}
    may_join = {cross_group(c) for c in reach}
    must_leave = {cross_group(c) for c, t in beyond.items() if t <= sure}
    may_leave = {cross_group(c) for c in beyond}
    groups_joined = [g for _, g in joined]
    groups_left = [g for _, g in left]
    checks.check(len(later) >= 8 and len(left) >= 6,
                 "host 1 joins and leaves groups as it flies, more than at the start",
                 f"{initial} joined at the start, {len(later)} joined and {len(left)} left later")

    def check_once_each(groups, must, may, claim, noun, outside):
        """Each of `must` among `groups` once, and nothing beyond `may`; cells named as cells."""
        held = set(groups)

        def cells(gs):
            return sorted(str(cell_of_group.get(g, g)) for g in gs)

        checks.check(len(held) == len(groups) and must <= held <= may, claim,
                     f"{len(groups)} {noun}; missing {cells(must - held)}, "
                     f"{outside} {cells(held - may)}")

    check_once_each(groups_joined, must_join, may_join,
                    "host 1 joins each cell's group that came within the radius of its track, once",
                    "joins", "beyond reach")
    check_once_each(groups_left, must_leave, may_leave,
                    "host 1 leaves each cell's group that went beyond radius + margin, once",
                    "leaves", "still near")

    def late_by(events_at, oracle):
        """Each event's time after the oracle's (a cell's reach or its going beyond)."""
        return [t - oracle[cell_of_group[g]] for t, g in events_at
                if cell_of_group.get(g) in oracle]

    join_lag, leave_lag = late_by(joined, reach), late_by(left, beyond)
    checks.check(join_lag and all(-FRAME_S <= d <= INTEREST_PERIOD_S + LATE_S
                                  for d in join_lag),
                 "each join within an interest update (0.5 s) of its cell coming within the radius",
                 f"{min(join_lag, default=math.nan):.3f}..{max(join_lag, default=math.nan):.3f} s")
    checks.check(leave_lag and all(-FRAME_S <= d <= INTEREST_PERIOD_S + LATE_S
                                   for d in leave_lag),
                 "each leave within an interest update of its cell going beyond radius + margin",
                 f"{min(leave_lag, default=math.nan):.3f}..{max(leave_lag, default=math.nan):.3f}"
                 " s")

    # in the direction of flight: the cells joined later lie ahead of the aircraft (east), in
    # order of their column, those left behind it (west), in order too
    def y_at(t):
        return min(track, key=lambda r: abs(r["t"] - t))["y_e"]

    ahead = [(cell_of_group[g][1], cell_of_group[g][1] * CROSS_CELL_M - y_at(t))
             for t, g in later if g in cell_of_group]
    behind = [(cell_of_group[g][1], y_at(t) - (cell_of_group[g][1] + 1) * CROSS_CELL_M)
              for t, g in left if g in cell_of_group]
    checks.check(ahead and all(d > 0 for _, d in ahead) and
                 all(a[0] <= b[0] for a, b in zip(ahead, ahead[1:])),
                 "each group joined in flight is a cell ahead, column after column",
                 f"columns {[c for c, _ in ahead]}, ahead by {min(d for _, d in ahead):.0f} m "
                 "or more" if ahead else "none")
    checks.check(behind and all(d > 0 for _, d in behind) and
                 all(a[0] <= b[0] for a, b in zip(behind, behind[1:])),
                 "each group left is a cell behind, column after column",
                 f"columns {[c for c, _ in behind]}, behind by {min(d for _, d in behind):.0f} m "
                 "or more" if behind else "none")

    # summary.json against the events
    area = crosser.summary()["area_of_interest"]
    held, held_max = 0, 0
    for e in events:
        if e["kind"] in ("group_joined", "group_left"):
            held += 1 if e["kind"] == "group_joined" else -1
            held_max = max(held_max, held)
    expected = {"joins": len(joined), "leaves": len(left), "groups_joined": held,
                "groups_joined_max": held_max, "join_failures": 0}
    checks.check(all(area.get(k) == v for k, v in expected.items()),
                 "summary.json's area_of_interest agrees with events.csv",
                 f"summary {area}; events {expected}")

    # whom it heard, when: host 3 (behind) from the start until it is beyond radius + margin of
    # its cell, host 2 (ahead) from when its cell came within the radius
    heard = {k: [e["t"] for e in events_of(crosser, "received", k)] for k in (2, 3)}
    truth = harness.Truth()
    for k in (2, 3):
        truth.add(k, circling[k].local())

    def apart(k, r):
        """Horizontal distance from host 1's aircraft at a row of its track to host k's."""
        state = truth.at((k, 1), r["t"])
        return math.inf if state is None else math.hypot(state[0][0] - r["x_n"],
                                                         state[0][1] - r["y_e"])

    if not checks.check(heard[3] and heard[2], "host 1 hears both circling aircraft",
                        f"{len(heard[3])} PDUs of host 3, {len(heard[2])} of host 2"):
        return
    bound_s = INTEREST_PERIOD_S + CROSS_HEARTBEAT_S + LATE_S
    first3, last3, first2 = heard[3][0], heard[3][-1], heard[2][0]
    checks.check(first3 - start_s <= bound_s,
                 "host 1 hears host 3's aircraft, within its radius at the start, within an "
                 "update and a heartbeat", f"{first3 - start_s:.2f} s after its start")
    gone3 = beyond.get(at[3])
    checks.check(gone3 is not None and
                 gone3 - CROSS_HEARTBEAT_S - LATE_S <= last3 <= gone3 + INTEREST_PERIOD_S + LATE_S,
                 "host 1 hears host 3 until its cell is beyond radius + margin, and no PDU after",
                 f"last PDU {last3 - gone3:+.2f} s from the cell going beyond, "
                 f"{last3 - start_s:.2f} s into the flight" if gone3 else "the cell never went")
    dropped = [e["t"] for e in events_of(crosser, "left", 3)]
    timeout_s = 2.4 * CROSS_HEARTBEAT_S
    checks.check(len(dropped) == 1 and abs(dropped[0] - last3 - timeout_s) <= LATE_S,
                 "host 1's table drops host 3's aircraft 2.4 heartbeats after its last PDU",
                 f"{[round(t - last3, 2) for t in dropped]} s after it")
    reach2 = reach.get(at[2])
    checks.check(reach2 is not None and reach2 - FRAME_S <= first2 <= reach2 + bound_s,
                 "host 1 hears host 2's aircraft once its cell is within the radius, within an "
                 "update and a heartbeat", f"{first2 - reach2:+.2f} s after, "
                 f"{first2 - start_s:.2f} s into the flight" if reach2 else "never within")
    checks.check(last3 < first2, "host 1 never hears both at once: host 3 last before host 2 "
                 "first", f"{last3 - start_s:.2f} s, {first2 - start_s:.2f} s")
    near2 = first_time(track, lambda r: apart(2, r) <= CROSS_RADIUS_M)
    checks.check(near2 is None or first2 <= near2 + bound_s,
                 "host 1 hears host 2 within an update and a heartbeat of the aircraft itself "
                 "coming within the radius", f"{first2 - near2:+.2f} s" if near2 else
                 "the aircraft did not come within it")
    # the others see host 1 cross, without waiting for its heartbeat: its PDU at each crossing
    # goes to the old cell's group and the new one's, so host 2 first hears it at the crossing
    # into a cell it holds, host 3 last at the crossing out of the last it holds (a PDU taken
    # between frames is logged at the last frame's time: up to a frame before it was sent)
    crossings = [b["t"] for a, b in zip(track, track[1:]) if cross_cell(a) != cross_cell(b)]
    for k, which, pick in ((2, "first", min), (3, "last", max)):
        t = pick([e["t"] for e in events_of(circling[k], "received", 1)], default=None)
        off = min((t - c for c in crossings), key=abs, default=math.inf) \
            if t is not None else math.inf
        checks.check(-1.1 * FRAME_S <= off <= FRAME_S + LATE_S / 2,
                     f"host {k} {which} hears host 1 at one of its cell crossings",
                     f"{off:+.3f} s from the nearest crossing ({len(crossings)} crossings)")
    far3 = first_time(track, lambda r: CROSS_RADIUS_M + CROSS_MARGIN_M < apart(3, r) < math.inf)

    # the switch: what it sent out of host 1's port, by source and time
    rows = subprocess.run(["tshark", "-r", str(pcap), "-T", "fields", "-E", "separator=,",
                           "-e", "frame.time_epoch", "-e", "ip.src", "-e", "ip.dst"],
                          capture_output=True, text=True, check=True).stdout.splitlines()
    port = [(float(t), src, dst) for t, src, dst in (r.split(",") for r in rows if r)]
    from2 = [t for t, src, _ in port if src == lan.address(2)]
    from3 = [t for t, src, _ in port if src == lan.address(3)]
    join2 = next((t for t, g in joined if g == cross_group(at[2])), math.inf)
    leave3 = next((t for t, g in left if g == cross_group(at[3])), -math.inf)
    checks.check(from2 and min(from2) >= join2 - FRAME_S,
                 "the switch sends host 1 host 2's datagrams only after host 1 joined its cell",
                 f"{len(from2)} datagrams, the first "
                 f"{min(from2, default=math.nan) - start_s:.2f} s into the flight, the join "
                 f"{join2 - start_s:.2f} s")
    checks.check(from3 and max(from3) <= leave3 + LAST_MEMBER_S + LATE_S,
                 "the switch stops sending host 1 host 3's datagrams once it left its cell "
                 "(within the bridge's last-member queries)",
                 f"{len(from3)} datagrams, the last "
                 f"{max(from3, default=math.nan) - leave3:+.2f} s from the leave")
    drop3 = min(dropped, default=None)

    def since(t):
        """Seconds from host 1's start, nan for none."""
        return math.nan if t is None or math.isinf(t) else t - start_s

    def span(values):
        return f"{min(values, default=math.nan):.2f}..{max(values, default=math.nan):.2f} s"

    print(f"figure: crossing {east:.0f} m east in {end_s - start_s:.1f} s: {initial} groups "
          f"joined at the start, {len(later)} joined and {len(left)} left in flight, at most "
          f"{held_max} held; joins {span(join_lag)} after their cell came within "
          f"{CROSS_RADIUS_M:.0f} m, leaves {span(leave_lag)} after it went beyond "
          f"{CROSS_RADIUS_M + CROSS_MARGIN_M:.0f} m", flush=True)
    print(f"figure: host 3 (behind) heard from {since(first3):.2f} s to {since(last3):.2f} s; its "
          f"cell beyond {CROSS_RADIUS_M + CROSS_MARGIN_M:.0f} m at {since(gone3):.2f} s, the "
          f"aircraft itself at {since(far3):.2f} s; dropped at {since(drop3):.2f} s", flush=True)
    print(f"figure: host 2 (ahead) first heard at {since(first2):.2f} s; its cell within "
          f"{CROSS_RADIUS_M:.0f} m at {since(reach2):.2f} s, the aircraft itself at "
          f"{since(near2):.2f} s", flush=True)
    print(f"figure: out of host 1's port: {len(from2)} of host 2's datagrams from "
          f"{since(min(from2, default=None)):.2f} s (joined {since(join2):.2f} s), {len(from3)} of "
          f"host 3's until {since(max(from3, default=None)):.2f} s (left {since(leave3):.2f} s)",
          flush=True)

CASES = {
    "four": (case_four, 5),
    "partition": (case_partition, 3),
    "slow_link": (case_slow_link, 2),
    "late_joiner": (case_late_joiner, 3),
    "shared_host": (case_shared_host, 2),
    "identity": (case_identity, 2),
    "manage": (case_manage, 5),
    "interest": (case_interest, 3),
    "crossing": (case_crossing, 3),
}
SNOOPING_CASES = {"interest", "crossing"}  # on an IGMP-snooping switch with its querier


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--disnode", required=True)
    parser.add_argument("--case", required=True, choices=sorted(CASES))
    parser.add_argument("--keep", action="store_true")
    args = parser.parse_args()
    body, hosts = CASES[args.case]
    checks = harness.Checks(f"lan_{args.case}", args.disnode)
    # this process's own namespaces: another run of the suite on the machine has its own
    prefix = f"dn{os.getpid()}-{args.case.replace('_', '')[:6]}"
    lan = netns.require_lan(prefix, hosts, harness.skip, snooping=args.case in SNOOPING_CASES)
    try:
        body(checks, lan)
    except Exception:
        import traceback
        traceback.print_exc()
        checks.check(False, "the test ran to its end without an exception")
    finally:
        checks.stop_nodes()
        lan.close()
    left = [n for n in netns.namespaces() if n.startswith(prefix + "-")]
    checks.check(not left, "every namespace the test made is gone", str(left))
    return checks.finish(args.keep)


if __name__ == "__main__":
    sys.exit(main())
