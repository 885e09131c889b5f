"""A node restarted with the same entity IDs is picked up again by the others. node_a.toml runs
throughout (a); node_b.toml (b, site 2) runs three times:

  0 s    b1 starts; a sees b's aircraft join
  3 s    b1 is killed (SIGKILL)
  4 s    b2 starts, within the 12 s timeout: a takes its PDUs as the same aircraft's (no leave,
         no second join) and draws them where b2 flies them
  8 s    b2 gets SIGINT: a drops b's aircraft at once
  9 s    b3 starts: a sees b's aircraft join again, and draws them where b3 flies them
 11 s    the test sends a PDU of its own entity, then a deactivated one with the same timestamp
         (as a node sends whose last frame sent a PDU): a must drop it at once
 14.5 s  b3 ends (--duration), a drops them again; a ends at 16 s

a's summary.json must count every PDU it took from b's aircraft across the three runs, and b2 and
b3 must see a's aircraft.
"""

import signal
import time

import harness
from harness import EXERCISES, entity_key

KILL_AT_S, B2_AT_S, SIGINT_AT_S, B3_AT_S = 3.0, 4.0, 8.0, 9.0
B3_DURATION_S = 5.5
A_DURATION_S = 16.0
BACKSTOP_S = 30.0
HAND_MADE_AT_S = 11.0
HAND_MADE = (7, 1, 1)  # site, application, entity of the test's own PDUs
DEACTIVATED = 1 << 23  # appearance bit 23
JOIN_TOL_S = 0.1  # from a node's first frame (its first PDU) to the join: a few frames
STARTUP_TOL_S = 3.0  # from starting a process to its first PDU, on a busy machine
SIGINT_TOL_S = 0.1


def check_joined_at_start(checks, what, joined_unix_s, run):
    """A join at run's first PDU: within JOIN_TOL_S of its first frame (its first local.csv
    row), or, if its local.csv never got written (killed early), within STARTUP_TOL_S of its
    start, long before its first heartbeat could have made the join."""
    frames = [r["t"] for r in run.local()]
    if frames:
        after_s, tol_s, since = joined_unix_s - min(frames), JOIN_TOL_S, "its first frame"
    else:
        after_s, tol_s, since = joined_unix_s - run.started_unix_s, STARTUP_TOL_S, "its start"
    # (a frame of a's, late on a busy machine, may take a PDU stamped after its own time)
    checks.check(-JOIN_TOL_S <= after_s <= tol_s, what, f"{after_s:.3f} s after {since}")


def body(checks):
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    network = {"group": group, "port": port}
    files = {n: harness.write_exercise(EXERCISES / f"node_{n}.toml", checks.work / f"{n}.toml",
                                       network) for n in "ab"}

    # a first, so that it hears b1's first PDUs
    t0 = time.time()
    a = checks.node(files["a"], "a", duration_s=A_DURATION_S)
    a.wait_started()
    b1 = checks.node(files["b"], "b1", duration_s=BACKSTOP_S)
    harness.sleep_until(t0 + KILL_AT_S)
    b1.signal(signal.SIGKILL)
    harness.sleep_until(t0 + B2_AT_S)
    b2 = checks.node(files["b"], "b2", duration_s=BACKSTOP_S)
    harness.sleep_until(t0 + SIGINT_AT_S)
    b2.signal(signal.SIGINT)
    harness.sleep_until(t0 + B3_AT_S)
    b3 = checks.node(files["b"], "b3", duration_s=B3_DURATION_S)

    # a hand-made node leaves with the timestamp of its last report, as a node does whose
    # last frame sent one
    harness.sleep_until(t0 + HAND_MADE_AT_S)
    plane = harness.TangentPlane(36.597, -121.874, 0.0)  # node_a.toml's origin
    stamp = harness.dis_timestamp(time.time())
    with harness.sender_socket() as s:
        for appearance in (0, DEACTIVATED):
            s.sendto(harness.espdu(*HAND_MADE, timestamp=stamp, appearance=appearance,
                                   location_ecef_m=plane.ecef((0.0, 0.0, -500.0))),
                     (group, port))
            time.sleep(0.2)
    status = harness.wait_all([b1, b2, b3, a], timeout_s=A_DURATION_S + 10)
    checks.check(status == [-signal.SIGKILL, 0, 0, 0],
                 "b1 killed; b2 (SIGINT), b3 and a exit 0", f"{status}")

    # b's aircraft at a: joined at b1's start, kept through the restart, left at the SIGINT,
    # joined at b3's start, left at its end
    bs = [b1, b2, b3]
    theirs = {(2, 1, int(r["id"])) for b in bs for r in b.local()}
    events = a.events()
    a_summary = a.summary()
    summary = {entity_key(r): r for r in a_summary["remote"]}
    checks.check(a_summary["duplicates"] == a_summary["stale"] == 0,
                 "a took every PDU it received (none duplicate or stale)",
                 f"{a_summary['duplicates']} duplicates, {a_summary['stale']} stale")
    for key in sorted(theirs):
        mine = [r for r in events if entity_key(r) == key]
        story = [(r["kind"], r["t"]) for r in mine if r["kind"] in ("joined", "left")]
        kinds = [k for k, _ in story]
        if not checks.check(kinds == ["joined", "left", "joined", "left"],
                            f"{key}: joined, left at b2's SIGINT, joined again, left",
                            f"{kinds}"):
            continue
        times = [t for _, t in story]
        check_joined_at_start(checks, f"{key}: joined as b1 started", times[0], b1)
        checks.check(abs(times[1] - b2.signal_unix_s) <= SIGINT_TOL_S,
                     f"{key}: left at b2's SIGINT",
                     f"{(times[1] - b2.signal_unix_s) * 1000:.1f} ms after")
        check_joined_at_start(checks, f"{key}: joined again as b3 started", times[2], b3)
        from_b2 = [r for r in mine if r["kind"] == "received" and
                   b2.started_unix_s <= r["t"] <= b2.signal_unix_s]
        checks.check(len(from_b2) > 0, f"{key}: b2's PDUs taken, with no rejoin",
                     f"{len(from_b2)} PDUs")
        # every PDU taken counts, in all three runs (both stays end with a deactivation PDU,
        # which is received but not taken)
        taken = sum(r["kind"] == "received" for r in mine) - kinds.count("left")
        listed = summary.get(key, {}).get("pdus")
        checks.check(listed == taken, f"a's summary: {key}'s PDUs over the three runs",
                     f"{listed} listed, {taken} taken")

    kinds = [r["kind"] for r in events if entity_key(r) == HAND_MADE]
    state = summary.get(HAND_MADE, {}).get("state")
    checks.check(kinds == ["received", "joined", "received", "left"] and state == "deactivated",
                 "a drops a deactivated entity whose last two PDUs share a timestamp",
                 f"events {kinds}, state {state}")

    # a draws b's aircraft where each run flies them; b2 and b3 see a's aircraft
    truth = harness.Truth()
    for b in bs:
        truth.add(2, b.local())
    harness.check_dead_reckoning(checks, "a", a, truth, owners=bs)
    mine = {(1, 1, int(r["id"])) for r in a.local()}
    for name, b in (("b2", b2), ("b3", b3)):
        listed = {entity_key(r) for r in b.summary()["remote"]} - {HAND_MADE}
        checks.check(listed == mine, f"{name} sees a's aircraft", f"{sorted(listed)}")


if __name__ == "__main__":
    harness.run_test("restart", __doc__, body)
