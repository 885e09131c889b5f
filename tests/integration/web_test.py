#!/usr/bin/env python3
"""`disnode run --web` from a plain client: the page and its modules, GET /api/entities (every
field, latitude/longitude/height checked against the NED position by the test's own geodesy;
near, at and search, and a 400 for each bad value), GET /api/map (its bytes read by the test's
own struct formats against /api/entities) and /api/summary (the keys of summary.json, live); the WebSocket's updates and JPEG frames,
each client's in the view it asked for (two clients, two views, told apart by djpeg's pixels); bad
input (garbage, out-of-range values, an oversized and a half-open message), counted and
survived; a thousand connections opened and dropped; a client that never reads; a flood of
input, throttled; the stick flying the piloted aircraft (q and theta rise in local.csv, the
peer sees it in remote.csv) and the schedule back when the page goes; one pilot at a time (a
second page's stick and shot are refused and it is told; its leaving changes nothing; the flying
page's shot fires the gun, its rounds left shown); the node keeping
60 Hz (judged when an idle node shows the machine is not busy). Host and Origin: a Host naming
another server gets 421 (DNS rebinding), a page of another origin or `null` 403 (cross-site
requests and WebSockets), the names and origins given with --web-host and --web-origin pass.
The token: an address other than 127.0.0.1 without one refuses to start (exit 2), and with one
every request needs it (401); it comes from --web-token-file (not in the process's command line)
or DISNODE_WEB_TOKEN too, and the Bearer scheme in any case. Slow connections (slowloris) never
lock out an authorised GET, never-reading WebSockets are closed, and a node out of descriptors
waits instead of spinning."""

import json
import math
import os
import resource
import socket
import struct
import subprocess
import threading
import time
import tomllib
import urllib.parse

import harness
import web_client
from web_client import WebSocket, get_json, http_get

GROUP, PORT = harness.own_network()
WEB_PORT = PORT + 5
TOKEN_PORT = PORT + 6
ENV_PORT = PORT + 7
FD_PORT = PORT + 8
WEB_HOST, WEB_ORIGIN = "seat.example", "http://console.example:3000"
SLOW_CONNECTIONS = 300  # each sends a byte a second, for SLOW_S
SLOW_S = 10.0
NEVER_READING = 8  # WebSockets that never read
FD_LIMIT = 64  # RLIMIT_NOFILE of the node run out of descriptors
MAX_SPIN_CPU_FRACTION = 0.3  # of a core, while its accept has no descriptor
IDLE_GROUP = harness.NET.group(2)
DURATION_S = 32.0
MAX_LATE_FRACTION = 0.02
BUSY_FRACTION = 0.01
GREEN_OVER_BLUE = 10  # of 255: grass is greener than blue, the sky bluer than green
ENTITY_FIELDS = ("id", "marking", "entity_type", "force", "local", "position_ned_m",
                 "latitude_deg", "longitude_deg", "height_m", "heading_deg", "pitch_deg",
                 "roll_deg", "speed_mps", "dr_algorithm", "pdus", "seconds_since_heard",
                 "damage", "missile")
NETWORK = {"group": GROUP, "port": PORT, "interface": "127.0.0.1", "ttl": 0}
PILOTED = {"id": 1, "status": 0, "position_ned_m": [0.0, 0.0, -1000.0], "airspeed_mps": 150.0,
           "attitude_deg": [0.0, 0.0, 0.0], "trim": True, "marking": "SEAT 1"}


def wait_http(port, node, timeout_s=10):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and node.process.poll() is None:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                return True
        except OSError:
            time.sleep(0.05)
    return False


def web_counters(port):
    return get_json(port, "/api/summary")["web"]


def check_views(checks, ws):
    """Each client its own view: one asks for the map, another for the chase view, and each gets
    frames of its own, told apart by their pixels (ground at the top of the map, sky at the top
    of the chase view)."""
    other = WebSocket(WEB_PORT)
    checks.check(other.next_view() == "cockpit", "a new client's frames start in --view",
                 "cockpit (the default)")
    ws.send_json({"view": "map"})
    checks.check(ws.next_view() == "map", "a client chooses its view")
    other.send_json({"view": "chase"})
    checks.check(other.next_view() == "chase", "and another client another")

    def tops(client):
        for _ in range(4):  # frames drawn before the change may still be on their way
            client.next_frame()
        return [web_client.jpeg_top_colour(client.next_frame()) for _ in range(3)]

    mine, theirs = tops(ws), tops(other)
    ground = all(g > b + GREEN_OVER_BLUE for _, g, b in mine)
    sky = all(b > g + GREEN_OVER_BLUE for _, g, b in theirs)
    shown = lambda colours: ", ".join("rgb(%.0f %.0f %.0f)" % c for c in colours)
    checks.check(ground and sky, "two clients in two views get different frames: each its own",
                 f"map tops {shown(mine)}; chase tops {shown(theirs)}")
    other.close()


def check_refusals(checks, exercise):
    """Beyond 127.0.0.1 only with a token: refused before anything is bound."""
    r = subprocess.run([checks.disnode, "run", str(exercise), "--duration", "1", "--web",
                        f"0.0.0.0:{TOKEN_PORT}"], capture_output=True, text=True, timeout=20)
    lines = r.stderr.strip().splitlines()
    checks.check(r.returncode == 2 and len(lines) == 1 and "--web-token" in lines[0]
                 and lines[0].startswith("error: "),
                 "--web 0.0.0.0:PORT without a token: exit 2, one line naming --web-token",
                 f"exit {r.returncode}: {r.stderr.strip()!r}")
    for bad in ("notaport", "127.0.0.1:0", "999.1.1.1:80", "127.0.0.1:70000"):
        r = subprocess.run([checks.disnode, "run", str(exercise), "--duration", "1", "--web",
                            bad], capture_output=True, text=True, timeout=20)
        checks.check(r.returncode == 2 and "--web" in r.stderr, f"--web {bad}: exit 2",
                     r.stderr.strip())


def check_slow_clients(checks):
    """Slowloris on the token seat: SLOW_CONNECTIONS connections without the token, each sending
    a byte a second, and NEVER_READING WebSockets that never read; an authorised GET every
    half second succeeds every time, and the WebSockets are closed."""
    never = [WebSocket(TOKEN_PORT, "/ws?token=s3cret", receive_buffer=4096)
             for _ in range(NEVER_READING)]
    slow, request = [], b"GET /api/entities HTTP/1.1\r\nHost: 127.0.0.1\r\n" + b"X" * 100
    start = time.monotonic()
    answered, asked, sent = 0, 0, 0
    while time.monotonic() - start < SLOW_S:
        while len(slow) < SLOW_CONNECTIONS:
            try:
                slow.append([socket.create_connection(("127.0.0.1", TOKEN_PORT), timeout=1), 0])
            except OSError:
                break
        for entry in list(slow):  # one byte each; a closed one is opened again next round
            try:
                entry[0].send(request[entry[1]:entry[1] + 1])
                entry[1] = (entry[1] + 1) % len(request)
                sent += 1
            except OSError:
                entry[0].close()
                slow.remove(entry)
        for _ in range(2):
            asked += 1
            status, _, _ = http_get(TOKEN_PORT, "/api/entities",
                                    {"Authorization": "Bearer s3cret"}, timeout_s=2)
            answered += status == 200
            time.sleep(0.5)
    for s, _ in slow:
        s.close()
    counters = get_json(TOKEN_PORT, "/api/summary?token=s3cret")["web"]
    checks.check(answered == asked,
                 f"with {SLOW_CONNECTIONS} slow connections an authorised GET succeeds every time",
                 f"{answered} of {asked}; {sent} bytes trickled; "
                 f"{counters['connections_evicted']} evicted")
    checks.check(counters["connections_evicted"] > 0, "the slow connections are closed for room",
                 f"{counters['connections_evicted']}")
    checks.check(counters["websockets_dropped"] >= NEVER_READING,
                 "never-reading WebSockets are closed", f"{counters['websockets_dropped']} of "
                 f"{NEVER_READING}")
    for ws in never:
        ws.close()


def check_env_token(checks, exercise):
    """The token from DISNODE_WEB_TOKEN."""
    os.environ["DISNODE_WEB_TOKEN"] = "fromenv"
    try:
        node = checks.node(exercise, "env_token", duration_s=5,
                           extra=["--web", f"127.0.0.1:{ENV_PORT}"])
    finally:
        del os.environ["DISNODE_WEB_TOKEN"]
    if checks.check(wait_http(ENV_PORT, node), "the node with DISNODE_WEB_TOKEN serves"):
        checks.check([http_get(ENV_PORT, p)[0] for p in ("/api/entities",
                                                          "/api/entities?token=fromenv")]
                     == [401, 200], "DISNODE_WEB_TOKEN is the token")
    node.wait()


def check_out_of_descriptors(checks, exercise):
    """A node with RLIMIT_NOFILE 64 and more connections than descriptors: its accept loop waits
    instead of spinning (CPU), counts it, and serves again when they go. Not under the
    sanitizers: their runtime needs descriptors of its own (UBSan's vptr check opens a pipe to
    test that memory is readable, and without one reports every object it checks as invalid)."""
    if harness.SANITIZED:
        print("skip out of descriptors: not under the sanitizers, whose runtime needs "
              "descriptors of its own", flush=True)
        return
    limit = lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (FD_LIMIT, FD_LIMIT))
    node = checks.node(exercise, "descriptors", duration_s=14, preexec=limit,
                       extra=["--web", f"127.0.0.1:{FD_PORT}", "--size", "160x120", "--fps",
                              "0.1"])
    if not checks.check(wait_http(FD_PORT, node), "the node with few descriptors serves"):
        return
    time.sleep(1.0)
    # WebSockets (they stay) until the node has no descriptor left, then a few more connections
    # that wait in its backlog
    held, refused = [], 0
    while len(held) < FD_LIMIT + 20 and refused < 5:
        try:
            ws = WebSocket(FD_PORT, timeout_s=1)
            held.append(ws.sock)
            refused += not ws.open
        except OSError:
            refused += 1
    time.sleep(0.5)
    cpu_start, wall_start = node.cpu_s(), time.monotonic()
    time.sleep(3.0)
    cpu = (node.cpu_s() - cpu_start) / (time.monotonic() - wall_start)
    for s in held:
        s.close()
    time.sleep(1.5)  # the longest wait between tries is 1 s
    status, _, body = http_get(FD_PORT, "/api/summary")
    errors = json.loads(body)["web"]["accept_errors"] if status == 200 else None
    checks.check(cpu <= MAX_SPIN_CPU_FRACTION and status == 200 and errors,
                 f"out of descriptors, accepting waits (under {MAX_SPIN_CPU_FRACTION:.0%} of a "
                 "core), is counted, and serves again", f"{cpu:.0%} of a core with "
                 f"{len(held)} connections held; then {status}, {errors} accept errors")
    node.wait()


def check_token(checks, exercise):
    token_file = checks.work / "token.txt"
    token_file.write_text("s3cret\n")
    node = checks.node(exercise, "token", duration_s=8 + SLOW_S,
                       extra=["--web", f"127.0.0.1:{TOKEN_PORT}", "--web-token-file",
                              str(token_file)])
    if not checks.check(wait_http(TOKEN_PORT, node), "the node with a token serves"):
        return
    command_line = open(f"/proc/{node.pid}/cmdline", "rb").read()
    checks.check(b"s3cret" not in command_line,
                 "--web-token-file: the token is not in the process's command line")
    for path, headers, expected in (
            ("/api/entities", {}, 401), ("/", {}, 401), ("/api/summary?token=wrong", {}, 401),
            ("/api/entities", {"Authorization": "Bearer wrong"}, 401),
            ("/api/entities", {"Authorization": "Bearer S3CRET"}, 401),
            ("/api/entities?token=s3cret", {}, 200),
            ("/api/entities", {"Authorization": "Bearer s3cret"}, 200),
            ("/api/entities", {"Authorization": "bearer s3cret"}, 200),
            ("/api/entities", {"Authorization": "BEARER s3cret"}, 200),
            ("/api/entities", {"Cookie": "disnode_token=s3cret"}, 200),
            ("/api/map", {}, 401), ("/api/map?token=wrong", {}, 401),
            ("/api/map?token=s3cret", {}, 200), ("/api/map", {"Authorization": "bearer s3cret"}, 200),
            ("/api/entities?search=seat&near=1", {}, 401)):
        status, _, _ = http_get(TOKEN_PORT, path, headers)
        checks.check(status == expected, f"with a token: GET {path} {headers or ''} -> {expected}",
                     f"{status}")
    status, response_headers, _ = http_get(TOKEN_PORT, "/?token=s3cret")
    checks.check(status == 200 and "disnode_token=s3cret" in response_headers.get("Set-Cookie", ""),
                 "the page opened with ?token= keeps it in a cookie for its modules",
                 response_headers.get("Set-Cookie", ""))
    ws = WebSocket(TOKEN_PORT)
    checks.check(not ws.open and ws.status == 401, "with a token: /ws without it -> 401",
                 f"{ws.status}")
    ws.close()
    ws = WebSocket(TOKEN_PORT, "/ws?token=s3cret")
    checks.check(ws.open and ws.next_update()["type"] == "entities",
                 "with a token: /ws?token=... opens and streams")
    ws.close()
    check_slow_clients(checks)
    node.wait()


def check_host_and_origin(checks):
    """Host names and origins of this seat only (and those given), for HTTP and WebSocket."""
    before = web_counters(WEB_PORT)
    own = f"127.0.0.1:{WEB_PORT}"
    for headers, expected in (
            ({"Host": f"attacker.example:{WEB_PORT}"}, 421), ({"Host": "attacker.example"}, 421),
            ({"Host": f"localhost:{WEB_PORT}"}, 200), ({"Host": f"{WEB_HOST}:{WEB_PORT}"}, 200),
            ({"Origin": "http://evil.example"}, 403), ({"Origin": "null"}, 403),
            ({"Origin": f"http://{own}"}, 200), ({"Origin": WEB_ORIGIN}, 200)):
        for path in ("/api/entities", "/api/map"):
            status = http_get(WEB_PORT, path, headers)[0]
            checks.check(status == expected, f"GET {path} with {headers} -> {expected}",
                         f"{status}")
    for headers, host, expected in (({"Origin": "http://evil.example"}, None, 403),
                                    ({"Origin": "null"}, None, 403),
                                    ({}, f"attacker.example:{WEB_PORT}", 421),
                                    ({"Origin": f"http://{own}"}, None, 101)):
        ws = WebSocket(WEB_PORT, headers=headers, host=host)
        checks.check(ws.status == expected and ws.open == (expected == 101),
                     f"/ws with {headers or ''} {('Host ' + host) if host else ''} -> {expected}",
                     f"{ws.status}")
        if ws.open:  # a hijacked socket cannot fly: only this one could
            ws.next_update()
        ws.close()
    after = web_counters(WEB_PORT)
    checks.check(after["wrong_host"] - before["wrong_host"] == 5
                 and after["wrong_origin"] - before["wrong_origin"] == 6,
                 "refused names and origins are counted",
                 f"wrong_host +{after['wrong_host'] - before['wrong_host']}, wrong_origin "
                 f"+{after['wrong_origin'] - before['wrong_origin']}")


def read_map(data):
    """Every entity of GET /api/map's bytes: {"id", "position_ned_m", "force", "local",
    "missile"}, and the snapshot's UNIX time (docs/web.md)."""
    magic, n, unix_s = struct.unpack_from("<4sId", data)
    if magic != b"DMAP" or len(data) != 16 + 20 * n:
        raise AssertionError(f"/api/map: {magic}, {n} entities in {len(data)} bytes")
    north, east, down = (struct.unpack_from(f"<{n}f", data, 16 + 4 * n * c) for c in range(3))
    site, application, entity = (struct.unpack_from(f"<{n}H", data, 16 + 12 * n + 2 * n * c)
                                 for c in range(3))
    force, flags = (data[16 + 18 * n + n * c:16 + 18 * n + n * (c + 1)] for c in range(2))
    return [{"id": {"site": site[k], "application": application[k], "entity": entity[k]},
             "position_ned_m": [north[k], east[k], down[k]], "force": force[k],
             "local": bool(flags[k] & 1), "missile": bool(flags[k] & 2)} for k in range(n)], unix_s


def check_map_and_queries(checks):
    """/api/map against /api/entities (taken a moment apart: the aircraft moved a little), and
    /api/entities' near, at and search, and their 400s."""
    status, headers, data = http_get(WEB_PORT, "/api/map")
    everyone = get_json(WEB_PORT, "/api/entities")
    places, unix_s = read_map(data)
    key = lambda e: (e["id"]["site"], e["id"]["application"], e["id"]["entity"])
    full = {key(e): e for e in everyone}
    far = [max(abs(a - b) for a, b in zip(p["position_ned_m"], full[key(p)]["position_ned_m"]))
           for p in places if key(p) in full]
    same = all(key(p) in full and all(p[f] == full[key(p)][f] for f in ("force", "local", "missile"))
               for p in places)
    checks.check(status == 200 and headers.get("Content-Type") == "application/octet-stream"
                 and len(places) == len(everyone) and same and max(far) < 200
                 and abs(unix_s - time.time()) < 5,
                 "GET /api/map: every entity's ID, force, flags and place (within 200 m of "
                 "/api/entities')", f"{len(places)} of {len(everyone)}, {max(far):.1f} m at most")

    # the nearest, from the first local aircraft or a point; the markings found in any case
    distance = lambda e, p: math.dist(e["position_ned_m"], p)
    near = get_json(WEB_PORT, f"/api/entities?near={len(everyone)}")
    local = next(e for e in near if e["local"])["position_ned_m"]
    order = [distance(e, local) for e in near]
    remote = next(e for e in everyone if not e["local"])
    point = ",".join(f"{v:.1f}" for v in remote["position_ned_m"])
    at = get_json(WEB_PORT, f"/api/entities?near=1&at={urllib.parse.quote(point)}")
    checks.check(sorted(map(key, near)) == sorted(map(key, everyone)) and order == sorted(order)
                 and near[0]["local"] and [key(e) for e in at] == [key(remote)],
                 "/api/entities?near=N lists the nearest first, &at=N,E,D from that point",
                 f"{[round(d) for d in order]}, at {point}: {[e['marking'] for e in at]}")
    text = remote["marking"][1:].lower()
    found = get_json(WEB_PORT, f"/api/entities?search={urllib.parse.quote(text)}")
    ids = get_json(WEB_PORT, "/api/entities?search=2%3A&near=1")
    checks.check([e["marking"] for e in found] == [e["marking"] for e in everyone
                                                   if text in e["marking"].lower()]
                 and len(found) >= 1 and len(ids) == 1 and ids[0]["id"]["site"] == 2,
                 f"/api/entities?search= finds markings in any case ({text!r}) and IDs",
                 f"{[e['marking'] for e in found]}, {[e['marking'] for e in ids]}")
    bad = ("near=x", "near=-1", "at=1,2,3", "near=1&at=1,2", "near=1&at=1,2,x", "near=1&at=1,2,3,4",
           "search=", "search=%zz", "search=" + "x" * 65)
    before = web_counters(WEB_PORT)["bad_requests"]
    answers = [http_get(WEB_PORT, f"/api/entities?{q}") for q in bad]
    checks.check(all(a[0] == 400 and a[2].split(b":")[0] in (b"near", b"at", b"search")
                     for a in answers)
                 and web_counters(WEB_PORT)["bad_requests"] - before == len(bad),
                 "a bad near, at or search is 400 naming it, counted",
                 str([(a[0], a[2][:30]) for a in answers]))


def check_entities(checks, plane, entities, b_markings):
    for e in entities:
        missing = [f for f in ENTITY_FIELDS if f not in e]
        if missing:
            checks.check(False, "every entity has every field", f"{e.get('id')}: no {missing}")
            return
    checks.check(True, "every entity has every field", f"{len(entities)} entities")
    remote = [e for e in entities if not e["local"]]
    checks.check(sorted(e["marking"] for e in remote if e["id"]["site"] == 2) == b_markings,
                 "the second node's aircraft are listed, by marking",
                 str([e["marking"] for e in remote]))
    local = [e for e in entities if e["local"]]
    checks.check([e["marking"] for e in local] == ["SEAT 1"] and local[0]["piloted"]
                 and {"controls", "trim", "live"} <= set(local[0]),
                 "the local piloted aircraft is listed with its controls and trim")
    checks.check(local[0].get("rounds_left") == 200 and local[0].get("missiles_left") == 2
                 and all(e["damage"] == 0 and e["missile"] is False for e in entities)
                 and not any("rounds_left" in e for e in remote),
                 "the piloted A-4 has its 200 rounds and 2 missiles left; nobody is damaged",
                 str({k: local[0].get(k) for k in ("rounds_left", "missiles_left")}))
    worst = 0.0
    for e in entities:
        ned = plane.ned(harness.ecef_from_geodetic(e["latitude_deg"], e["longitude_deg"],
                                                   e["height_m"]))
        worst = max(worst, math.dist(ned, e["position_ned_m"]))
    checks.check(worst < 0.05, "latitude, longitude and height are the NED position",
                 f"worst {worst:.4f} m")
    checks.check(all(0 <= e["heading_deg"] < 360 for e in entities),
                 "headings 0 to 360 degrees, as the HUD shows them",
                 str([round(e["heading_deg"], 1) for e in entities]))
    checks.check(all(100 < e["speed_mps"] < 200 for e in local)
                 and all(e["seconds_since_heard"] >= 0 for e in remote)
                 and all(e["pdus"] >= 1 for e in entities)
                 and all(e["dr_algorithm"] for e in entities),
                 "speeds, PDU counts, DR algorithms and ages are plausible")


def check_bad_input(checks, ws):
    before = web_counters(WEB_PORT)["inputs_bad"]
    bad = ["not json", "{", "[1,2]", '{"stick": 3}', '{"stick": {"elevator": 2, "aileron": 0, '
           '"rudder": 0}}', '{"stick": {"elevator": 0, "aileron": "x", "rudder": 0}}',
           '{"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "throttle": 1.5}',
           '{"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "aircraft": 99}',
           '{"view": "sideways"}', '{"stick": {"elevator": NaN, "aileron": 0, "rudder": 0}}']
    for text in bad:
        ws.send(text)
    ws.send(b"\x00\xff binary garbage", web_client.BINARY)
    time.sleep(0.3)
    after = web_counters(WEB_PORT)["inputs_bad"]
    checks.check(after - before == len(bad) + 1, "every bad message is counted",
                 f"{after - before} of {len(bad) + 1}")
    checks.check(ws.next_update()["type"] == "entities", "the client is still served after them")

    big = WebSocket(WEB_PORT)
    big.send("x" * 20000)
    closed = False
    try:
        for _ in range(200):
            if big.recv()[0] == web_client.CLOSE:
                closed = True
                break
    except (ConnectionError, OSError):
        closed = True
    checks.check(closed, "an oversized message closes that client's WebSocket")
    big.close()


def check_parallel_connections(checks):
    """Connections opened at once (as a browser opens a page's files), under the limits of
    waiting ones, are all answered: none is closed to make room."""
    before = web_counters(WEB_PORT)["connections_evicted"]
    socks = [socket.create_connection(("127.0.0.1", WEB_PORT), timeout=5) for _ in range(12)]
    answers = []
    for s in socks:
        s.sendall(f"GET /style.css HTTP/1.1\r\nHost: 127.0.0.1:{WEB_PORT}\r\n"
                  "Connection: close\r\n\r\n".encode())
    for s in socks:
        try:
            answers.append(s.recv(12))
        except OSError as e:
            answers.append(repr(e).encode())
        s.close()
    evicted = web_counters(WEB_PORT)["connections_evicted"] - before
    checks.check(all(a.startswith(b"HTTP/1.1 200") for a in answers) and evicted == 0,
                 "12 connections opened at once, then asking, are all answered",
                 f"{sum(a.startswith(b'HTTP/1.1 200') for a in answers)} answered, "
                 f"{evicted} evicted")


def check_connections(checks):
    """A thousand connections opened and dropped, in batches, some mid-request."""
    opened = 0
    for batch in range(10):
        socks = []
        for k in range(100):
            try:
                s = socket.create_connection(("127.0.0.1", WEB_PORT), timeout=2)
            except OSError:
                continue
            if k % 3 == 0:
                s.sendall(b"GET /api/entit")  # half a request
            elif k % 3 == 1:
                s.sendall(b"GET /ws HTTP/1.1\r\nUpgrade: websocket\r\n")
            socks.append(s)
        opened += len(socks)
        for s in socks:
            s.close()
    time.sleep(0.5)
    status, _, _ = http_get(WEB_PORT, "/api/entities")
    checks.check(opened == 1000 and status == 200,
                 "a thousand connections opened and dropped; the server still answers",
                 f"{opened} opened, then status {status}")


def fly(checks, node, peer):
    """The stick, from the WebSocket: nose up for 3 s, then the page goes."""
    ws = WebSocket(WEB_PORT)
    second = WebSocket(WEB_PORT)  # a second page, whose stick must wait
    seat = [e for e in ws.next_update()["entities"] if e["local"]][0]
    trim = seat["trim"]
    refused_before = web_counters(WEB_PORT)["inputs_refused"]
    start = time.time()
    stick = {"elevator": max(-1.0, trim["elevator"] - 0.3), "aileron": trim["aileron"],
             "rudder": trim["rudder"]}
    other = {"elevator": 0.5, "aileron": -0.5, "rudder": 0.0}
    while time.time() - start < 3.0:
        ws.send_json({"stick": stick, "throttle": trim["throttle"]})
        if time.time() - start > 0.5:
            second.send_json({"stick": other, "throttle": trim["throttle"]})
        time.sleep(0.05)
    live = [e for e in get_json(WEB_PORT, "/api/entities") if e["local"]][0]
    checks.check(live["live"] and abs(live["controls"]["elevator"] - stick["elevator"]) < 1e-9,
                 "the stick's elevator is the aircraft's while the page flies it, the second "
                 "page's stick waits", f"{live['controls']['elevator']} (sent {stick['elevator']})")
    told = second.next_text("pilot", limit=400)
    checks.check(told["flown_by"] == "another page" and told["aircraft"] == 1
                 and web_counters(WEB_PORT)["inputs_refused"] > refused_before,
                 "the second page is told another page flies it; its sticks are counted",
                 str(told))

    # a shot: refused from the second page, fired from the one that flies the aircraft
    before = web_counters(WEB_PORT)
    second.send_json({"fire": "gun"})
    ws.send_json({"fire": "gun"})
    time.sleep(0.5)
    after = get_json(WEB_PORT, "/api/summary")
    shooter = [e for e in get_json(WEB_PORT, "/api/entities") if e["local"]][0]
    checks.check(after["web"]["inputs_refused"] == before["inputs_refused"] + 1
                 and after["web"]["inputs_fired"] == before["inputs_fired"] + 1
                 and after["battle"]["bursts_fired"] == 1 and shooter["rounds_left"] == 180,
                 "the second page's shot is refused, the flying page's fires one burst",
                 f"refused +{after['web']['inputs_refused'] - before['inputs_refused']}, fired "
                 f"+{after['web']['inputs_fired'] - before['inputs_fired']}, "
                 f"{after['battle']['bursts_fired']} bursts, {shooter['rounds_left']} rounds left")
    second.close()
    time.sleep(0.5)
    held = [e for e in get_json(WEB_PORT, "/api/entities") if e["local"]][0]
    checks.check(held["live"] and held["controls"]["elevator"] == live["controls"]["elevator"],
                 "the second page leaving does not release the aircraft", str(held["controls"]))
    ws.close()
    released = time.time()
    time.sleep(1.0)
    back = [e for e in get_json(WEB_PORT, "/api/entities") if e["local"]][0]
    checks.check(not back["live"] and back["controls"] == trim,
                 "the page gone, the aircraft holds its trim again", str(back["controls"]))
    return start, released


def check_flight(checks, node, peer, start, released):
    web_client.check_pitch_up(checks, node, peer, start, released, "the held stick")
    rows = [r for r in node.local() if r["id"] == 1]
    after = [r for r in rows if released + 0.5 < r["t"]]
    checks.check(bool(after) and all(r["elevator"] == rows[0]["elevator"] for r in after),
                 "after the page, local.csv shows the trim elevator again",
                 f"{rows[0]['elevator'] if rows else None}")
    lines = [line for line in node.output().splitlines() if "web seat: aircraft" in line]
    checks.check(len(lines) == 2 and all("aircraft 1 " in line for line in lines),
                 "the log names the aircraft by its entity number", str(lines))


def body(checks):
    harness.require_loopback_multicast(GROUP, PORT)
    ex = harness.EXERCISES
    seat_file = harness.write_exercise(ex / "node_a.toml", checks.work / "seat.toml",
                                       network={**NETWORK, "site": 1}, aircraft=[PILOTED])
    peer_file = harness.write_exercise(ex / "node_b.toml", checks.work / "peer.toml",
                                       network={**NETWORK, "site": 2})
    idle_file = harness.write_exercise(harness.REPO / "tests/integration/listener.toml",
                                       checks.work / "idle.toml",
                                       network={**NETWORK, "group": IDLE_GROUP, "port": PORT + 1})
    check_refusals(checks, seat_file)
    token = threading.Thread(target=check_token, args=(checks, seat_file))
    token.start()  # beside the rest: its slow clients take SLOW_S
    check_env_token(checks, seat_file)
    check_out_of_descriptors(checks, seat_file)
    token.join()

    # the seat first, so that it hears the peer's first PDUs (the next come a heartbeat later)
    idle = checks.node(idle_file, "idle", duration_s=DURATION_S)
    node = checks.node(seat_file, "seat", duration_s=DURATION_S,
                       extra=["--web", f"127.0.0.1:{WEB_PORT}", "--size", "320x240",
                              "--web-host", WEB_HOST, "--web-origin", WEB_ORIGIN])
    if not checks.check(wait_http(WEB_PORT, node), "the seat serves on 127.0.0.1"):
        return
    peer = checks.node(peer_file, "peer", duration_s=DURATION_S)
    if not checks.check(peer.wait_started(), "the peer starts"):
        return
    peer_started = time.monotonic()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and sum(
            not e["local"] for e in get_json(WEB_PORT, "/api/entities")) < 2:
        time.sleep(0.2)

    status, headers, page = http_get(WEB_PORT, "/")
    checks.check(status == 200 and b'src="seat.js"' in page
                 and headers.get("Content-Type", "").startswith("text/html"),
                 "GET / serves the page")
    for path in ("/seat.js", "/map.js", "/pilot.js", "/style.css"):
        status, headers, text = http_get(WEB_PORT, path)
        checks.check(status == 200 and len(text) > 200, f"GET {path} serves the page's file",
                     headers.get("Content-Type", ""))
    checks.check(http_get(WEB_PORT, "/nothing")[0] == 404, "an unknown path is 404")
    check_host_and_origin(checks)
    check_parallel_connections(checks)

    with open(peer_file, "rb") as f:
        peer_markings = sorted(a["marking"] for a in tomllib.load(f)["aircraft"])
    with open(seat_file, "rb") as f:
        origin = tomllib.load(f)["exercise"]["origin"]
    plane = harness.TangentPlane(origin["latitude_deg"], origin["longitude_deg"],
                                 origin["altitude_m"])
    everyone = get_json(WEB_PORT, "/api/entities")
    check_entities(checks, plane, everyone, peer_markings)
    # a page of it: from the offset-th, at most limit; past the end, none; a bad count, 400
    names = [e["marking"] for e in everyone]
    pages = [[e["marking"] for e in get_json(WEB_PORT, f"/api/entities?offset={o}&limit={n}")]
             for o, n in ((1, 1), (0, 2), (len(names), 5))]
    checks.check(pages == [names[1:2], names[0:2], []]
                 and http_get(WEB_PORT, "/api/entities?limit=x")[0] == 400,
                 "/api/entities?offset=&limit= gives that page of the list; a bad count is 400",
                 f"{pages} of {names}")
    check_map_and_queries(checks)
    live = get_json(WEB_PORT, "/api/summary")

    ws = WebSocket(WEB_PORT)
    checks.check(ws.open, "the WebSocket /ws opens")
    update = ws.next_update()
    checks.check(update["type"] == "entities" and len(update["entities"]) == 3
                 and update["explosions"] == [],
                 "the WebSocket pushes the entities (and no explosions)",
                 f"{len(update['entities'])} entities")
    frames = [ws.next_frame() for _ in range(2)]
    sizes = [web_client.jpeg_size(f) for f in frames]
    checks.check(sizes == [(320, 240)] * 2, "and JPEG frames of --size", str(sizes))
    started = time.monotonic()
    count = 0
    while time.monotonic() - started < 2.0:
        if ws.recv()[0] == web_client.BINARY:
            count += 1
    checks.check(20 <= count <= 34, "frames come at --fps (15 a second)", f"{count} in 2 s")
    check_views(checks, ws)

    check_bad_input(checks, ws)
    half = WebSocket(WEB_PORT)
    half.sock.sendall(WebSocket.frame(web_client.TEXT, b"0123456789", declared_length=1000))
    slow = WebSocket(WEB_PORT, receive_buffer=4096)  # opened, then never read
    check_connections(checks)

    # a flood of input from one client: throttled, the frame kept
    flood = WebSocket(WEB_PORT)
    throttled_before = web_counters(WEB_PORT)["inputs_throttled"]
    message = WebSocket.frame(web_client.TEXT, b'{"view": "map"}')
    flood.sock.settimeout(0.5)
    sent = 0
    try:
        for _ in range(3000):
            flood.sock.sendall(message)
            sent += 1
    except OSError:
        pass
    time.sleep(1.0)
    throttled = web_counters(WEB_PORT)["inputs_throttled"] - throttled_before
    checks.check(throttled > 0, "a client sending too fast is throttled",
                 f"{throttled} waits for {sent} messages")
    flood.close()

    web_client.wait_peer_heard(peer_started)
    start, released = fly(checks, node, peer)

    # the client that never read: its frames dropped, the others still served
    w = web_counters(WEB_PORT)
    checks.check(w["frames_dropped"] > 0, "the client that never reads has frames dropped",
                 f"{w['frames_dropped']} dropped, {w['frames_sent']} sent")
    checks.check(ws.next_frame() is not None, "the reading client still gets frames")
    slow.close()
    half.close()
    ws.close()

    checks.check(harness.wait_all([node, peer, idle], timeout_s=DURATION_S + 20) == [0, 0, 0],
                 "the nodes exit 0")
    s, i = node.summary(), idle.summary()
    missing = [k for k in s if k not in live]
    checks.check(not missing and "web" in live,
                 "GET /api/summary holds every key of summary.json, and the server's counters",
                 f"missing {missing}")
    check_flight(checks, node, peer, start, released)
    late = f"{s['late_frames']} of {s['frames']} frames late, the idle node {i['late_frames']}"
    if i["late_frames"] > BUSY_FRACTION * i["frames"]:
        print(f"note: frame rate not judged, the machine is busy: {late}", flush=True)
    else:
        checks.check(s["late_frames"] <= MAX_LATE_FRACTION * s["frames"],
                     f"the seat keeps 60 Hz through it all (late frames under "
                     f"{MAX_LATE_FRACTION:.0%})", late)


if __name__ == "__main__":
    harness.run_test("web", __doc__, body)
