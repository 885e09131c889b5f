#!/usr/bin/env python3
"""The web seat under load: a node with 10,000 remote entities (its default entity_limit; hand-made
Entity State PDUs from this test on loopback, each entity again every 4 s) and two open pages
(WebSocket clients reading every update and frame, and polling /api/summary once a second as
the page does) keeps 60 Hz: its late and skipped frames over the measured 12 s, read from its
/api/summary, under 2 % more than a crowd control's (a node on the same group with the same
10,000 entities and no page open), judged when an idle control node (no entities, no pages)
loses under 1 % in the same run: the pages cost the frame loop under 2 % of its frames. The pages get at least 5 updates a second; the updates carry at most 200 entities and say how many there are; /api/summary stays small (one
page of the remote history) and pages through all of it; /api/entities still lists every
entity. Neither node writes logs (--log would cost the seat 600,000 remote.csv rows a second)."""

import json
import math
import signal
import threading
import time
import tomllib

import harness
import web_client
from web_client import WebSocket, get_json, http_get

GROUP, PORT = harness.own_network()
WEB_PORT, CONTROL_PORT, CROWD_PORT = PORT + 5, PORT + 6, PORT + 7
CONTROL_GROUP = harness.NET.group(2)
ENTITIES = 10000
SITE, APPLICATION = 500, 1
REFRESH_S = 4.0  # each entity's PDU again, well inside the 12 s timeout
CHUNK = 250  # PDUs sent back to back
WINDOW_S = 12.0
DURATION_S = 40.0  # a backstop: the test stops the nodes when done
MAX_SHOWN = 200  # kMaxEntitiesPerUpdate
MIN_UPDATES_PER_S = 5  # of the 10 a second, on a busy machine too
MAX_SUMMARY_BYTES = 200_000
MAX_LOST_FRACTION = 0.02  # late and skipped frames the pages add, of the seat's frames
BUSY_FRACTION = 0.01  # the control node losing this often: the machine is too busy to judge
NETWORK = {"group": GROUP, "port": PORT, "interface": "127.0.0.1", "ttl": 0}
PILOTED = {"id": 1, "status": 0, "position_ned_m": [0.0, 0.0, -1000.0], "airspeed_mps": 150.0,
           "attitude_deg": [0.0, 0.0, 0.0], "trim": True, "marking": "SEAT 1"}


def without_log(command):
    """The node's command without harness's --log DIR."""
    at = command.index("--log")
    return command[:at] + command[at + 2:]


class Page:
    """One open page: reads every message on its own thread, counting updates and frames."""

    def __init__(self, port):
        self.ws = WebSocket(port, timeout_s=10)
        self.updates, self.frames, self.most_shown, self.totals = 0, 0, 0, set()
        self.error = None
        self.stop = False
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        try:
            while not self.stop:
                opcode, payload = self.ws.recv()
                if opcode == web_client.BINARY:
                    self.frames += 1
                elif opcode == web_client.TEXT:
                    message = json.loads(payload)
                    if message.get("type") == "entities":
                        self.updates += 1
                        self.most_shown = max(self.most_shown, len(message["entities"]))
                        self.totals.add(message.get("entities_total"))
                elif opcode == web_client.CLOSE:
                    raise ConnectionError("closed by the server")
        except Exception as e:  # noqa: BLE001 - reported by the test
            if not self.stop:
                self.error = e

    def close(self):
        self.stop = True
        self.ws.close()
        self.thread.join(timeout=5)


class Injector:
    """Keeps ENTITIES entities alive on the seat's group from a thread: each sent every REFRESH_S
    with an increasing timestamp, in chunks spread over the period."""

    def __init__(self, plane):
        side = math.ceil(math.sqrt(ENTITIES))
        self.places = [plane.ecef(((k // side - side / 2) * 500.0, (k % side - side / 2) * 500.0,
                                   -1500.0)) for k in range(ENTITIES)]
        self.sent = 0
        self.stop = False
        self.first_round = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        with harness.sender_socket() as s:
            start = time.time()
            rounds = 0
            while not self.stop:
                for c in range(0, ENTITIES, CHUNK):
                    harness.sleep_until(start + rounds * REFRESH_S + c / ENTITIES * REFRESH_S / 4)
                    stamp = harness.dis_timestamp(time.time())
                    for k in range(c, min(c + CHUNK, ENTITIES)):
                        s.sendto(harness.espdu(SITE, APPLICATION, k + 1, timestamp=stamp,
                                               location_ecef_m=self.places[k], marking=b"LOAD"),
                                 (GROUP, PORT))
                        self.sent += 1
                    if self.stop:
                        return
                self.first_round.set()
                rounds += 1
                harness.sleep_until(start + rounds * REFRESH_S)


def lost(summary):
    return summary["late_frames"] + summary["frames_skipped"]


def body(checks):
    harness.require_loopback_multicast(GROUP, PORT)
    seat_file = harness.write_exercise(harness.EXERCISES / "node_a.toml", checks.work / "seat.toml",
                                       network={**NETWORK, "site": 1}, aircraft=[PILOTED])
    control_file = harness.write_exercise(
        harness.EXERCISES / "node_a.toml", checks.work / "control.toml",
        network={**NETWORK, "group": CONTROL_GROUP, "port": PORT + 1, "site": 2},
        aircraft=[PILOTED])
    crowd_file = harness.write_exercise(harness.EXERCISES / "node_a.toml", checks.work / "crowd.toml",
                                        network={**NETWORK, "site": 3}, aircraft=[PILOTED])
    seat = checks.node(seat_file, "seat", duration_s=DURATION_S, wrap=without_log,
                       extra=["--web", f"127.0.0.1:{WEB_PORT}", "--size", "320x240"])
    control = checks.node(control_file, "control", duration_s=DURATION_S, wrap=without_log,
                          extra=["--web", f"127.0.0.1:{CONTROL_PORT}", "--size", "320x240"])
    crowd = checks.node(crowd_file, "crowd", duration_s=DURATION_S, wrap=without_log,
                        extra=["--web", f"127.0.0.1:{CROWD_PORT}", "--size", "320x240"])
    nodes = {"seat": (seat, WEB_PORT), "control": (control, CONTROL_PORT),
             "crowd": (crowd, CROWD_PORT)}
    if not checks.check(all(n.wait_started() for n, _ in nodes.values()), "the three nodes start"):
        return
    with open(seat_file, "rb") as f:
        origin = tomllib.load(f)["exercise"]["origin"]
    plane = harness.TangentPlane(origin["latitude_deg"], origin["longitude_deg"],
                                 origin["altitude_m"])
    injector = Injector(plane)
    injector.first_round.wait(timeout=2 * REFRESH_S)
    deadline = time.monotonic() + 10
    present = 0
    while time.monotonic() < deadline:
        present = get_json(WEB_PORT, "/api/summary")["entities_present"]
        if present >= ENTITIES:
            break
        time.sleep(0.3)
    if not checks.check(present == ENTITIES, f"the seat holds the {ENTITIES} entities",
                        f"{present} present"):
        injector.stop = True
        return

    # two pages open for the window; each polls the summary once a second, as the page does
    pages = [Page(WEB_PORT), Page(WEB_PORT)]
    before = {name: get_json(port, "/api/summary") for name, (_, port) in nodes.items()}
    start = time.monotonic()
    sizes = []
    while time.monotonic() - start < WINDOW_S:
        for _ in pages:
            status, _, data = http_get(WEB_PORT, "/api/summary")
            if status == 200:
                sizes.append(len(data))
        time.sleep(max(0.0, 1.0 - (time.monotonic() - start) % 1.0))
    status, _, everything = http_get(WEB_PORT, "/api/entities", timeout_s=20)
    after = {name: get_json(port, "/api/summary") for name, (_, port) in nodes.items()}
    window_s = time.monotonic() - start
    for p in pages:
        p.close()

    # paging through the history
    total = after["seat"]["remote_page"]["total"]
    last = get_json(WEB_PORT, f"/api/summary?remote_offset={total - 10}&remote_limit=1000")
    bad_limit = http_get(WEB_PORT, "/api/summary?remote_limit=1001")[0]
    injector.stop = True
    injector.thread.join(timeout=10)
    for n, _ in nodes.values():
        n.signal(signal.SIGINT)
    checks.check(harness.wait_all([n for n, _ in nodes.values()], timeout_s=20) == [0, 0, 0],
                 "the nodes exit 0")

    # what the pages got
    for k, p in enumerate(pages):
        checks.check(p.error is None and p.updates >= MIN_UPDATES_PER_S * window_s
                     and p.frames > 0,
                     f"page {k + 1} got the updates (at least {MIN_UPDATES_PER_S} of the 10 a second) "
                     "and frames",
                     f"{p.updates} updates, {p.frames} frames in {window_s:.1f} s, error {p.error}")
        checks.check(0 < p.most_shown <= MAX_SHOWN and p.totals == {ENTITIES + 1},
                     f"page {k + 1}: each update carries at most {MAX_SHOWN} entities and says "
                     f"how many there are", f"up to {p.most_shown}, totals {sorted(p.totals)}")
    checks.check(status == 200 and len(json.loads(everything)) == ENTITIES + 1,
                 "/api/entities lists every entity", f"{len(everything)} bytes")
    checks.check(sizes and max(sizes) <= MAX_SUMMARY_BYTES,
                 f"/api/summary stays under {MAX_SUMMARY_BYTES} bytes with {ENTITIES} in the "
                 f"history", f"up to {max(sizes) if sizes else None} bytes")
    checks.check(total >= ENTITIES and len(last["remote"]) == 10
                 and last["remote_page"]["offset"] == total - 10 and bad_limit == 400,
                 "/api/summary pages through the whole history (remote_offset, remote_limit up "
                 "to 1000)", f"total {total}, last page {len(last['remote'])}, limit 1001: "
                 f"{bad_limit}")

    # the frame rate, judged against the crowd control's over the same window
    frames = {n: after[n]["frames"] - before[n]["frames"] for n in after}
    losses = {n: lost(after[n]) - lost(before[n]) for n in after}
    detail = (f"seat {losses['seat']} late or skipped of {frames['seat']} frames, crowd control "
              f"{losses['crowd']} of {frames['crowd']}, idle control {losses['control']} of "
              f"{frames['control']} (sent {injector.sent} PDUs)")
    checks.check(after["crowd"]["entities_present"] == ENTITIES,
                 f"the crowd control holds the {ENTITIES} entities",
                 f"{after['crowd']['entities_present']} present")
    if harness.SANITIZED:
        # the seat's work for 10,000 entities runs instrumented, the idle control's does not
        print(f"note: frame rate not judged under a sanitizer: {detail}", flush=True)
    elif losses["control"] > BUSY_FRACTION * frames["control"]:
        print(f"note: frame rate not judged, the machine is busy: {detail}", flush=True)
    else:
        checks.check(frames["seat"] >= (1 - MAX_LOST_FRACTION) * 60 * window_s,
                     "the seat runs its frames through the window", detail)
        pages_cost = losses["seat"] / frames["seat"] - losses["crowd"] / frames["crowd"]
        checks.check(pages_cost <= MAX_LOST_FRACTION,
                     f"with {ENTITIES} entities and two pages the seat keeps 60 Hz (the pages add "
                     f"under {MAX_LOST_FRACTION:.0%} late and skipped frames to the crowd "
                     f"control's)", detail)


if __name__ == "__main__":
    harness.run_test("web_load", __doc__, body)
