"""Loopback integration: three `disnode run` processes, config/exercises/node_a.toml,
node_b.toml and node_c.toml (on this test's own group and port), in one scenario of about 23 s:

  0 s    c, b and a start, in turn; each must see the other two's aircraft
  6.5 s  c is killed (SIGKILL): a and b must drop its aircraft 12 +- 1 s after they last heard it
  19 s   b gets SIGINT: a must drop its aircraft at once, and b exits 0
  22 s   a ends (--duration) and exits 0

and throughout, every position a remote.csv draws must lie within the position threshold plus
one frame of motion of the owner's truth in its local.csv at the same UNIX time, and every
orientation within the orientation threshold plus two frames of rotation (see
harness.check_dead_reckoning). The three exercises share one origin, so the owners' NED frame
is the viewers'.
"""

import signal
import time
import tomllib

import harness
from harness import EXERCISES, FRAME_S, TIMEOUT_S, entity_key

KILL_AT_S = 6.5  # c gets SIGKILL (after its 5 s heartbeat)
SIGINT_AT_S = 19.0  # b gets SIGINT, after c's aircraft timed out at a and b (about 17 s)
A_DURATION_S = 22.0
BACKSTOP_S = 40.0  # --duration of b and c, should the signals never come

TIMEOUT_TOL_S = 1.0  # "drops its aircraft after 12 +- 1 s"
SIGINT_TOL_S = 0.1  # "at once": a few frames, for scheduling on a loaded machine


def local_ids(exercise_path):
    """The aircraft ids an exercise file names in its [[aircraft]] tables."""
    with open(exercise_path, "rb") as f:
        return {a["id"] for a in tomllib.load(f).get("aircraft", [])}


def body(checks):
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    network = {"group": group, "port": port}
    sources = {n: EXERCISES / f"node_{n}.toml" for n in "abc"}
    files = {n: harness.write_exercise(sources[n], checks.work / f"node_{n}.toml", network)
             for n in "abc"}

    # the scenario; c, b, a start in turn, each once the one before has its socket, so that c
    # hears everyone from their first PDU (the others hear c's aircraft from its 5 s heartbeat
    # on; the times count from c's first frame)
    c = checks.node(files["c"], "c", duration_s=BACKSTOP_S)
    c.wait_started()
    t0 = time.time()
    b = checks.node(files["b"], "b", duration_s=BACKSTOP_S)
    b.wait_started()
    a = checks.node(files["a"], "a", duration_s=A_DURATION_S)
    harness.sleep_until(t0 + KILL_AT_S)
    c.signal(signal.SIGKILL)
    harness.sleep_until(t0 + SIGINT_AT_S)
    b.signal(signal.SIGINT)
    rc_b = b.wait(timeout_s=5)
    rc_c = c.wait(timeout_s=5)
    rc_a = a.wait(timeout_s=A_DURATION_S + 10)
    checks.check(rc_a == 0, "a (--duration) exits 0", f"exit status {rc_a}")
    checks.check(rc_b == 0, "b (SIGINT) exits 0", f"exit status {rc_b}")
    checks.check(rc_c == -signal.SIGKILL, "c was killed", f"exit status {rc_c}")

    # who flies what: the exercise files' aircraft, as the owners' local.csv show them
    nodes = {"a": a, "b": b, "c": c}
    truth = harness.Truth()
    owned = {}
    for n, node in nodes.items():
        with open(files[n], "rb") as f:
            site = tomllib.load(f)["network"]["site"]
        rows = node.local()
        truth.add(site, rows)
        owned[n] = {(site, 1, int(r["id"])) for r in rows}
        checks.check({e for _, _, e in owned[n]} == local_ids(sources[n]),
                     f"{n} flies the aircraft of node_{n}.toml",
                     f"{sorted(owned[n])} from local.csv")

    # each sees the other two's aircraft
    for n, node in nodes.items():
        others = set().union(*(owned[m] for m in nodes if m != n))
        drawn = {entity_key(r) for r in node.remote()}
        checks.check(others <= drawn, f"{n} draws the others' aircraft in remote.csv",
                     f"missing {sorted(others - drawn)}" if others - drawn else "")
        if n == "c":
            continue  # killed: no summary, and its events.csv is lost in its buffer
        joined = {entity_key(r) for r in node.events() if r["kind"] == "joined"}
        checks.check(joined == others, f"{n}'s events.csv: the others' aircraft joined",
                     f"joined {sorted(joined)}, expected {sorted(others)}")
        summary = node.summary()
        listed = {entity_key(r) for r in summary["remote"]}
        checks.check(listed == others, f"{n}'s summary.json lists the others' aircraft",
                     f"{sorted(listed)}")

    # SIGKILL: a and b drop c's aircraft 12 +- 1 s after they last heard it, not before
    for n in ("a", "b"):
        node = nodes[n]
        events = node.events()
        remote = node.remote()
        for key in sorted(owned["c"]):
            heard = [r["t"] for r in events if r["kind"] == "received" and entity_key(r) == key]
            left = [r["t"] for r in events if r["kind"] == "left" and entity_key(r) == key]
            if not checks.check(heard and len(left) == 1, f"{n}: {key} left once after the kill",
                                f"{len(left)} left events"):
                continue
            silent_s = left[0] - max(heard)
            checks.check(abs(silent_s - TIMEOUT_S) <= TIMEOUT_TOL_S,
                         f"{n}: {key} dropped {TIMEOUT_S:.0f} +- {TIMEOUT_TOL_S:.0f} s after "
                         "it was last heard",
                         f"{silent_s:.3f} s (left {left[0] - c.signal_unix_s:.3f} s after the "
                         "kill)")
            last_drawn = max(r["t"] for r in remote if entity_key(r) == key)
            checks.check(left[0] - FRAME_S * 1.5 <= last_drawn < left[0],
                         f"{n}: {key} dead-reckoned until it left",
                         f"last drawn {left[0] - last_drawn:.3f} s before it left")
            state = {entity_key(r): r["state"] for r in node.summary()["remote"]}.get(key)
            checks.check(state == "timed out", f"{n}'s summary: {key} timed out", f"{state}")

    # SIGINT: a drops b's aircraft at once
    events = a.events()
    states = {entity_key(r): r["state"] for r in a.summary()["remote"]}
    for key in sorted(owned["b"]):
        left = [r["t"] for r in events if r["kind"] == "left" and entity_key(r) == key]
        if not checks.check(len(left) == 1, f"a: {key} left once after SIGINT to b",
                            f"{len(left)} left events"):
            continue
        delay_s = left[0] - b.signal_unix_s
        checks.check(abs(delay_s) <= SIGINT_TOL_S,
                     f"a: {key} dropped within {SIGINT_TOL_S} s of the SIGINT",
                     f"{delay_s * 1000:.1f} ms")
        checks.check(states.get(key) == "deactivated", f"a's summary: {key} deactivated",
                     f"{states.get(key)}")
    checks.check(b.summary() is not None, "b wrote summary.json after SIGINT")

    # the dead-reckoned picture against the truth
    for n, node in nodes.items():
        harness.check_dead_reckoning(checks, n, node, truth, owners=nodes.values())


if __name__ == "__main__":
    harness.run_test("loopback", __doc__, body)
