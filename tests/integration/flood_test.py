"""A flood: this test bursts 50,000 datagrams, packed here with struct, at two listening nodes
(listener.toml: no aircraft of their own, entity_limit 100) within a few seconds, 1,000 at a
time as fast as Python sends them, 20 bursts a second:

  2,000  valid ESPDUs of new entities, each once: the first 100 join, the rest must be refused
 30,000  valid updates of those 100 (increasing timestamps, each a new position)
  6,000  malformed: cut short, shorter than a header, a wrong length field, a NaN, an infinity,
         an unknown protocol version, a wrong protocol family
  6,000  of exercise 2: ESPDUs and Fire PDUs (foreign)
  6,000  of exercise 1 but not Entity State: Fire, Detonation, Collision and Data PDUs

The main node (the default 4 MiB receive buffer) must keep its frame rate: the flood may take
at most a quarter of a core, and under 2% of its frames may be late (judged only when a third,
idle node on another group loses under 1% meanwhile: on a busy machine a real-time loop loses
frames to the scheduler, flood or not, and a frame with a burst to read is preempted more
often). It must account for every datagram (received + malformed + foreign + other types +
dropped = sent, each counter within what was sent of its kind, exactly so when nothing was
dropped), stay within its entity limit, keep the known entities working (each drawn where its
last update put it) and keep its memory bounded (VmRSS during and after the flood at most
50 MiB over its baseline). The second node has a 32 KiB receive buffer: it must drop
datagrams, count the drops and still account for every datagram.
"""

import math
import random
import signal
import struct
import time

import harness
from harness import espdu, other_pdu

HERE = harness.Path(__file__).resolve().parent
BACKSTOP_S = 60.0  # --duration; the test stops the nodes with SIGINT after the flood
AFTER_S = 1.5  # the nodes run on after the flood
IDLE_GROUP = harness.NET.group(2)  # of the idle node, on the flood's port + 1
ENTITY_LIMIT = 100  # listener.toml
SMALL_BUFFER_BYTES = 32768

N_NEW, N_UPDATE, N_MALFORMED, N_FOREIGN, N_OTHER = 2000, 30000, 6000, 6000, 6000
N_TOTAL = N_NEW + N_UPDATE + N_MALFORMED + N_FOREIGN + N_OTHER
FLOOD_S = 2.5  # paced over this long, in chunks
CHUNK = 1000  # a burst: as fast as Python sends, every FLOOD_S / 50
SITE, APPLICATION = 500, 1  # of the flood's entities

MAX_LATE_FRACTION = 0.02
BUSY_FRACTION = 0.01  # an idle node late this often: the machine is too busy to judge frame rate
MAX_CPU_FRACTION = 0.25  # of one core, during the flood and the 1.5 s after
MAX_RSS_GROWTH_KIB = 50 * 1024
POSITION_TOL_M = 1e-3


def flood(plane, start_unix_s):
    """The 50,000 datagrams with their kinds, in sending order, timestamped as if sent
    evenly over FLOOD_S from start_unix_s; and the last position sent of each known entity."""
    rng = random.Random(4)
    kinds = (["new"] * (N_NEW - ENTITY_LIMIT) + ["update"] * N_UPDATE +
             ["malformed"] * N_MALFORMED + ["foreign"] * N_FOREIGN + ["other"] * N_OTHER)
    rng.shuffle(kinds)
    kinds = ["new"] * ENTITY_LIMIT + kinds  # the first hundred join
    updates = [0] * (ENTITY_LIMIT + 1)  # per known entity
    last_position = {}
    next_new = 1
    out = []
    for i, kind in enumerate(kinds):
        stamp = harness.dis_timestamp(start_unix_s + i * FLOOD_S / N_TOTAL)
        variant = i % 7
        if kind == "new":
            entity = next_new
            next_new += 1
            ned = (0.0, entity * 10.0, -1000.0)
            if entity <= ENTITY_LIMIT:
                last_position[entity] = ned
            data = espdu(SITE, APPLICATION, entity, timestamp=stamp,
                         location_ecef_m=plane.ecef(ned))
        elif kind == "update":
            entity = rng.randint(1, ENTITY_LIMIT)
            updates[entity] += 1
            ned = (float(updates[entity]), entity * 10.0, -1000.0)
            last_position[entity] = ned
            data = espdu(SITE, APPLICATION, entity, timestamp=stamp,
                         location_ecef_m=plane.ecef(ned))
        elif kind == "malformed":
            good = espdu(SITE, APPLICATION, 1, timestamp=stamp,
                         location_ecef_m=plane.ecef((0, 0, 0)))
            data = [
                good[:100],  # shorter than an ESPDU
                good[:8],  # shorter than a header
                good[:8] + struct.pack(">H", 160) + good[10:],  # length field 160
                good[:48] + struct.pack(">d", math.nan) + good[56:],  # NaN location x
                good[:36] + struct.pack(">f", math.inf) + good[40:],  # infinite velocity x
                bytes([9]) + good[1:],  # protocol version 9
                good[:3] + bytes([2]) + good[4:],  # family 2
            ][variant]
        elif kind == "foreign":
            data = (other_pdu(2, 2, 96, exercise=2, timestamp=stamp) if variant == 0 else
                    espdu(SITE, APPLICATION, 1 + i % ENTITY_LIMIT, exercise=2, timestamp=stamp,
                          location_ecef_m=plane.ecef((0, 0, 0))))
        else:
            pdu_type, family, length = [(2, 2, 96), (3, 2, 104), (4, 1, 60), (20, 5, 40)][i % 4]
            data = other_pdu(pdu_type, family, length, version=6 + variant % 2, timestamp=stamp)
        out.append((kind, data))
    return out, last_position


def check_accounting(checks, name, s, sent, datagrams, limit):
    """A node's summary against what was sent of each kind."""
    dropped = s["dropped"]
    # the other types: Fire, Detonation and Collision go to the battle (interactions_received),
    # the data PDU (type 20) is counted and left (other_pdu_types)
    interactions = sum(kind == "other" and data[2] in (2, 3, 4) for kind, data in datagrams)
    other = s["interactions_received"] + s["other_pdu_types"]
    seen = s["pdus_received"] + s["malformed"] + s["foreign"] + other
    checks.check(seen + dropped == N_TOTAL and s["own"] == 0,
                 f"{name}: received + malformed + foreign + other types + dropped = sent",
                 f"{s['pdus_received']} + {s['malformed']} + {s['foreign']} + "
                 f"{other} + {dropped} = {seen + dropped} of {N_TOTAL}")
    counts = dict(s, other=other)
    for counter, count in (("pdus_received", sent["new"] + sent["update"]),
                           ("malformed", sent["malformed"]), ("foreign", sent["foreign"]),
                           ("other", sent["other"]),
                           ("interactions_received", interactions),
                           ("other_pdu_types", sent["other"] - interactions)):
        low = count if dropped == 0 else max(0, count - dropped)
        checks.check(low <= counts[counter] <= count, f"{name}: '{counter}' within what was sent",
                     f"{counts[counter]} in [{low}, {count}]")
    refused_low = sent["new"] - limit - dropped
    checks.check(s["refused"] == sent["new"] - limit if dropped == 0 else
                 s["refused"] >= refused_low,
                 f"{name}: new entities past the limit refused",
                 f"{s['refused']} refused, {sent['new'] - limit} sent past the limit, "
                 f"{dropped} dropped")
    checks.check(s["entities_present"] <= limit and s["entities_seen"] <= limit,
                 f"{name}: within the entity limit",
                 f"{s['entities_present']} present, {s['entities_seen']} seen, limit {limit}")
    checks.check(s["duplicates"] == 0 and s["stale"] == 0,
                 f"{name}: no update taken for a duplicate or a stale one",
                 f"{s['duplicates']} duplicates, {s['stale']} stale")


def body(checks):
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    network = {"group": group, "port": port}
    main_file = harness.write_exercise(HERE / "listener.toml", checks.work / "main.toml", network)
    small_file = harness.write_exercise(HERE / "listener.toml", checks.work / "small.toml",
                                        dict(network, site=91,
                                             receive_buffer_bytes=SMALL_BUFFER_BYTES))
    idle_file = harness.write_exercise(HERE / "listener.toml", checks.work / "idle.toml",
                                       {"group": IDLE_GROUP, "port": port + 1, "site": 92})
    nodes = [checks.node(f, name, duration_s=BACKSTOP_S)
             for f, name in ((main_file, "main"), (small_file, "small"), (idle_file, "idle"))]
    main, small, idle = nodes
    if not all(n.wait_started() for n in nodes):
        raise RuntimeError("the nodes did not start")
    plane = harness.TangentPlane(36.597, -121.874, 0.0)  # listener.toml's origin
    datagrams, last_position = flood(plane, time.time() + 0.5)
    time.sleep(0.5)  # the nodes' first frames
    baseline_kib = main.rss_kib()
    cpu_before_s, cpu_start = main.cpu_s(), time.monotonic()

    # the flood, paced in bursts; memory sampled between them
    start = time.time()
    sent = {k: 0 for k in ("new", "update", "malformed", "foreign", "other")}
    rss = []
    with harness.sender_socket() as s:
        for c in range(0, N_TOTAL, CHUNK):
            harness.sleep_until(start + c * FLOOD_S / N_TOTAL)
            for kind, data in datagrams[c:c + CHUNK]:
                s.sendto(data, (group, port))
                sent[kind] += 1
            rss.append(main.rss_kib())
    flood_s = time.time() - start
    flood_end = time.time()
    while time.time() < flood_end + AFTER_S:
        rss.append(main.rss_kib())
        time.sleep(0.1)
    cpu_s, cpu_wall_s = main.cpu_s() - cpu_before_s, time.monotonic() - cpu_start
    for n in nodes:
        n.signal(signal.SIGINT)
    status = harness.wait_all(nodes, timeout_s=10)
    checks.check(status == [0, 0, 0], "the nodes exit 0 on SIGINT", f"{status}")
    checks.check(sum(sent.values()) == N_TOTAL and flood_s < 2 * FLOOD_S,
                 f"{N_TOTAL} datagrams sent within a few seconds",
                 f"{sum(sent.values())} in {flood_s:.2f} s")

    # the main node: frame rate, accounting, limit, memory
    s = main.summary()
    cpu = f"{cpu_s:.2f} s of CPU in {cpu_wall_s:.2f} s, {cpu_s / N_TOTAL * 1e6:.1f} us a datagram"
    if harness.SANITIZED:
        print(f"note main: CPU not judged under a sanitizer: {cpu}", flush=True)
    else:
        checks.check(cpu_s <= MAX_CPU_FRACTION * cpu_wall_s,
                     f"main: the flood takes under {MAX_CPU_FRACTION:.0%} of a core", cpu)
    i = idle.summary()
    late = f"{s['late_frames']} of {s['frames']} frames late, the idle node {i['late_frames']}"
    if i["late_frames"] > BUSY_FRACTION * i["frames"]:
        print(f"note main: frame rate not judged, the machine is busy: {late}", flush=True)
    else:
        checks.check(s["late_frames"] <= MAX_LATE_FRACTION * s["frames"],
                     f"main: keeps its frame rate (late frames under {MAX_LATE_FRACTION:.0%})",
                     late)
    check_accounting(checks, "main", s, sent, datagrams, ENTITY_LIMIT)
    peak_kib = max(r for r in rss if r is not None)
    memory = f"baseline {baseline_kib / 1024:.1f} MiB, peak {peak_kib / 1024:.1f} MiB"
    if harness.SANITIZED:
        print(f"note main: memory not judged under a sanitizer: {memory}", flush=True)
    else:
        checks.check(peak_kib - baseline_kib <= MAX_RSS_GROWTH_KIB,
                     "main: VmRSS during and after the flood within 50 MiB of its baseline",
                     memory)
    events = main.events()
    logged = {k: sum(1 for r in events if r["kind"] == k) for k in ("received", "malformed",
                                                                    "refused", "joined")}
    checks.check(logged == {"received": s["pdus_received"], "malformed": s["malformed"],
                            "refused": s["refused"], "joined": s["entities_seen"]},
                 "main: events.csv agrees with summary.json", f"{logged}")
    warnings = main.output().count("malformed datagram")
    checks.check(1 <= warnings <= math.ceil(flood_s) + 1,
                 "main: malformed datagrams logged at most once a second", f"{warnings} lines")

    # known entities keep working: each drawn last where its last update put it
    final = {}
    for r in main.remote():
        final[int(r["entity"])] = r
    misplaced = [e for e, r in final.items() if e not in last_position or
                 math.dist(last_position[e], (r["x_n"], r["y_e"], r["z_d"])) > POSITION_TOL_M]
    checks.check(len(final) == s["entities_present"] and
                 (s["dropped"] > 0 or not misplaced),
                 "main: every entity present drawn where its last update put it",
                 f"{len(final)} drawn, {len(misplaced)} elsewhere: {misplaced[:5]}")

    # the small node: it must drop, and count what it dropped
    t = small.summary()
    checks.check(t["dropped"] > 0, "small buffer: datagrams dropped and counted",
                 f"{t['dropped']} dropped, receive buffer {SMALL_BUFFER_BYTES} bytes asked")
    check_accounting(checks, "small", t, sent, datagrams, ENTITY_LIMIT)
    logged_drops = sum(r["bytes"] for r in small.events() if r["kind"] == "dropped")
    checks.check(0 < logged_drops <= t["dropped"],
                 "small buffer: events.csv 'dropped' rows count drops, up to the summary's",
                 f"{logged_drops} logged, {t['dropped']} in summary.json")


if __name__ == "__main__":
    harness.run_test("flood", __doc__, body)
