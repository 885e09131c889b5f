#!/usr/bin/env python3
"""The web seat in a real browser: headless Chromium driven over the DevTools protocol, or (with
--browser firefox) headless Firefox ESR driven over WebDriver BiDi, opens the page of `disnode
run --web` on 127.0.0.1 while a second node flies. The page loads and lists the second node's
aircraft, shows a rendered frame that is not blank and changes over time, and a held Down arrow
pitches the piloted aircraft up: q and theta rise in its local.csv and the peer sees the
pitch-up in its remote.csv. Before its first frame (held back for the page's first seconds by a
script the test adds) the page shows a placeholder, not a broken image. At 1280x800 and 1920x1080
the view and the map stand side by side and the counters are on the first screen; the map has a
scale bar of 1, 2 or 5 times a power of ten metres inside the canvas, a north arrow, and labels
with height (m) and heading that overlap neither the time stamp nor each other. Screenshots of
each size go into the test's folder (kept with --keep). The space bar, held, fires one gun burst
and M a missile at an opposing aircraft ahead: the page shows the rounds and missiles left, the
map the missile in flight and a detonation, and the kill log the shots and the target destroyed.
Skipped (77) when the browser is not installed. With --screenshot FILE, a JPEG screenshot of the page is kept there
(docs/images/web-seat.jpg)."""

import base64
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import harness
import web_client
from web_client import WebSocket

BROWSER = "chromium"
if "--browser" in sys.argv:  # not one of harness's options: taken off before it parses
    at = sys.argv.index("--browser")
    BROWSER = sys.argv[at + 1]
    del sys.argv[at:at + 2]
TEST_NAME = "web_browser" if BROWSER == "chromium" else f"web_{BROWSER}"
GROUP, PORT = harness.own_network()
WEB_PORT = PORT + 5
DURATION_S = 40.0
NETWORK = {"group": GROUP, "port": PORT, "interface": "127.0.0.1", "ttl": 0}
PILOTED = {"id": 1, "status": 0, "position_ned_m": [0.0, 0.0, -1000.0], "airspeed_mps": 150.0,
           "attitude_deg": [0.0, 0.0, 0.0], "trim": True, "marking": "SEAT 1"}
# an opposing A-4 1.5 km ahead, straight and level at the seat's speed: in its missile's seeker,
# beyond its gun's range
TARGET = {"id": 2, "type": 4, "status": 2, "position_ned_m": [1500.0, 0.0, -1000.0],
          "airspeed_mps": 150.0, "attitude_deg": [0.0, 0.0, 0.0], "force_id": 2,
          "marking": "BANDIT 2"}
# Chromium reaches nothing beyond this machine either: no name resolves but 127.0.0.1 (so no DNS
# query leaves), and other addresses go to a proxy on a closed loopback port
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run",
                  "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
                  "--proxy-server=127.0.0.1:9",
                  "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0",
                  "--window-size=1400,1100"]
# Firefox reaches nothing beyond this machine: every other address goes to a proxy on a closed
# loopback port, and the services that call home (updates, telemetry, remote settings and
# experiments, safe browsing, captive-portal and connectivity checks, DNS prefetch and DNS over
# HTTPS, push, WebRTC) are off
FIREFOX_PREFS = {
    "network.proxy.type": 1, "network.proxy.share_proxy_settings": True,
    "network.proxy.http": "127.0.0.1", "network.proxy.http_port": 9,
    "network.proxy.ssl": "127.0.0.1", "network.proxy.ssl_port": 9,
    "network.proxy.no_proxies_on": "", "network.proxy.allow_hijacking_localhost": False,
    "network.dns.forceResolve": "127.0.0.1", "network.dns.disablePrefetch": True, "network.predictor.enabled": False,
    "network.prefetch-next": False, "network.http.speculative-parallel-limit": 0,
    "network.trr.mode": 5, "network.captive-portal-service.enabled": False,
    "network.connectivity-service.enabled": False, "app.update.disabledForTesting": True,
    "app.update.auto": False, "services.settings.server": "http://127.0.0.1:9/",
    "toolkit.telemetry.enabled": False, "toolkit.telemetry.unified": False,
    "datareporting.policy.dataSubmissionEnabled": False,
    "datareporting.healthreport.uploadEnabled": False,
    "browser.safebrowsing.malware.enabled": False, "browser.safebrowsing.phishing.enabled": False,
    "browser.safebrowsing.downloads.enabled": False, "browser.safebrowsing.update.enabled": False,
    "extensions.update.enabled": False, "extensions.getAddons.cache.enabled": False,
    "browser.search.update": False, "media.peerconnection.enabled": False,
    "dom.push.connection.enabled": False, "browser.startup.page": 0,
    "browser.newtabpage.enabled": False, "browser.shell.checkDefaultBrowser": False,
    "messaging-system.rsexperimentloader.enabled": False, "app.normandy.enabled": False,
    "app.shield.optoutstudies.enabled": False,
}
SCREENSHOT = None
if "--screenshot" in sys.argv:  # not one of harness's options: taken off before it parses
    at = sys.argv.index("--screenshot")
    SCREENSHOT = Path(sys.argv[at + 1])
    del sys.argv[at:at + 2]

# the page's frame: how many distinct colours it has, and a hash of its pixels
FRAME_STATS = """(() => {
  const img = document.getElementById('frame');
  if (!img.complete || img.naturalWidth === 0) return null;
  const c = document.createElement('canvas');
  c.width = img.naturalWidth; c.height = img.naturalHeight;
  const g = c.getContext('2d');
  g.drawImage(img, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  const colours = new Set();
  let hash = 0;
  for (let i = 0; i < d.length; i += 4) {
    colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    hash = (hash * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
  }
  return {width: c.width, height: c.height, colours: colours.size, hash};
})()"""


# the page's layout: its panels' boxes, the counters, the placeholder and what the map drew
LAYOUT = """(() => {
  const box = (el) => { const b = el.getBoundingClientRect();
    return {x: b.left, y: b.top, right: b.right, bottom: b.bottom, w: b.width, h: b.height}; };
  const rows = [...document.querySelectorAll('#counters tr')];
  const img = document.getElementById('frame');
  return {vw: innerWidth, vh: innerHeight, view: box(document.getElementById('frame-box')),
          map: box(document.getElementById('map')), rows: rows.length,
          counters_bottom: rows.length ? box(rows[rows.length - 1]).bottom : null,
          waiting: !document.getElementById('waiting').hidden, frame_hidden: img.hidden,
          has_frame: img.src.startsWith('blob:'), map_layout: window.seat?.map?.layout ?? null};
})()"""
# before the page's scripts: the WebSocket's binary messages (frames) are held back for the
# page's first HOLD_FRAMES_S, so that the placeholder can be seen
HOLD_FRAMES_S = 3.0
HOLD_FRAMES = """(() => {
  const Native = window.WebSocket;
  const Held = function (url, protocols) {
    const ws = new Native(url, protocols);
    const add = ws.addEventListener.bind(ws);
    ws.addEventListener = (type, listener, options) => add(type, type !== 'message' ? listener :
      (event) => { if (!(event.data instanceof Blob) || performance.now() > %d) listener(event); },
      options);
    return ws;
  };
  Held.prototype = Native.prototype;
  Object.assign(Held, {CONNECTING: 0, OPEN: 1, CLOSING: 2, CLOSED: 3});
  window.WebSocket = Held;
})()""" % (HOLD_FRAMES_S * 1000)


class JsonCommands:
    """Numbered JSON commands over a browser's WebSocket, each waiting for its own reply (both
    the DevTools protocol and WebDriver BiDi work so)."""

    def __init__(self, port, path, protocol):
        self.ws = WebSocket(port, path, timeout_s=30)
        if not self.ws.open:
            raise RuntimeError(f"{protocol} WebSocket refused: {self.ws.status}")
        self.next_id = 0

    def error_of(self, reply):
        """The error a reply reports, or None."""
        raise NotImplementedError

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send_json({"id": self.next_id, "method": method, "params": params})
        while True:
            _, payload = self.ws.recv()
            reply = json.loads(payload)
            if reply.get("id") == self.next_id:
                error = self.error_of(reply)
                if error is not None:
                    raise RuntimeError(f"{method}: {error}")
                return reply["result"]


class DevTools(JsonCommands):
    """Commands to one page target over the DevTools protocol."""

    def __init__(self, url):
        path = "/" + url.split("/", 3)[3]
        port = int(url.split("/")[2].split(":")[1])
        super().__init__(port, path, "DevTools")

    def error_of(self, reply):
        return reply.get("error")

    def navigate(self, url):
        self.call("Page.enable")
        self.call("Runtime.enable")
        self.call("Page.addScriptToEvaluateOnNewDocument", source=HOLD_FRAMES)
        self.call("Page.navigate", url=url)

    def set_viewport(self, width, height):
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result["result"].get("value")

    # each key the test presses: its code and Windows virtual key code
    KEYS = {"ArrowDown": ("ArrowDown", 40), " ": ("Space", 32), "m": ("KeyM", 77)}

    def key(self, key, pressed, repeat=False):
        code, virtual = self.KEYS[key]
        self.call("Input.dispatchKeyEvent", type="keyDown" if pressed else "keyUp", key=key,
                  code=code, windowsVirtualKeyCode=virtual, autoRepeat=repeat)

    def screenshot(self, jpeg=False):
        """Base64 of a PNG (or JPEG) of the page."""
        options = {"format": "jpeg", "quality": 70} if jpeg else {"format": "png"}
        return self.call("Page.captureScreenshot", **options)["data"]

    def close(self):
        self.ws.close()


class Bidi(JsonCommands):
    """Commands to Firefox's first tab over WebDriver BiDi."""

    KEYS = {"ArrowDown": "\ue015", " ": " ", "m": "m"}  # WebDriver's values of the keys

    def __init__(self, port):
        super().__init__(port, "/session", "WebDriver BiDi")
        self.call("session.new", capabilities={})
        self.context = self.call("browsingContext.getTree")["contexts"][0]["context"]

    def error_of(self, reply):
        if reply.get("type") != "error":
            return None
        return f"{reply.get('error')}: {reply.get('message')}"

    def navigate(self, url):
        self.call("script.addPreloadScript", functionDeclaration=f"() => {HOLD_FRAMES}",
                  contexts=[self.context])
        self.call("browsingContext.navigate", context=self.context, url=url, wait="complete")

    def set_viewport(self, width, height):
        self.call("browsingContext.setViewport", context=self.context,
                  viewport={"width": width, "height": height})

    def evaluate(self, expression):
        # through JSON, so that the value comes back as plain data
        result = self.call("script.evaluate", expression=f"JSON.stringify({expression})",
                           target={"context": self.context}, awaitPromise=False)
        value = result["result"]
        if result.get("type") == "exception" or value.get("type") != "string":
            return None
        return json.loads(value["value"])

    def key(self, key, pressed, repeat=False):
        # a second keyDown of a key held is its repeat (WebDriver's "repeat" flag)
        action = {"type": "keyDown" if pressed else "keyUp", "value": self.KEYS[key]}
        self.call("input.performActions", context=self.context,
                  actions=[{"type": "key", "id": "keyboard", "actions": [action]}])

    def screenshot(self, jpeg=False):
        """Base64 of a PNG (or JPEG) of the page."""
        options = {"format": {"type": "image/jpeg", "quality": 0.7}} if jpeg else {}
        return self.call("browsingContext.captureScreenshot", context=self.context,
                         **options)["data"]

    def close(self):
        self.ws.close()


def start_firefox(checks, profile):
    """Firefox ESR on a fresh profile; (process, the page)."""
    firefox = shutil.which("firefox-esr") or shutil.which("firefox")
    lines = [f"user_pref({json.dumps(k)}, {json.dumps(v)});" for k, v in FIREFOX_PREFS.items()]
    (Path(profile) / "user.js").write_text("\n".join(lines) + "\n")
    log = open(checks.work / "firefox.txt", "wb")
    process = subprocess.Popen([firefox, "--headless", "--no-remote", "--profile", profile,
                                "--remote-debugging-port", "0", "--window-size", "1400,1100",
                                "about:blank"], stdout=log, stderr=subprocess.STDOUT)
    server = Path(profile) / "WebDriverBiDiServer.json"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        try:
            return process, Bidi(json.loads(server.read_text())["ws_port"])
        except (OSError, ValueError, KeyError):
            time.sleep(0.2)
    process.kill()
    raise RuntimeError("firefox did not open its WebDriver BiDi port")


def start_chromium(checks, profile):
    """Chromium on a fresh profile; (process, the page)."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    log = open(checks.work / "chromium.txt", "wb")
    process = subprocess.Popen([chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
                                "about:blank"], stdout=log, stderr=subprocess.STDOUT)
    active = Path(profile) / "DevToolsActivePort"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and process.poll() is None:
        if active.exists() and len(active.read_text().splitlines()) >= 2:
            return process, DevTools(page_target(int(active.read_text().splitlines()[0])))
        time.sleep(0.1)
    process.kill()
    raise RuntimeError("chromium did not open its DevTools port")


def page_target(port):
    import urllib.request
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
        targets = json.loads(r.read())
    return next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")


def check_placeholder(checks, page):
    """Before its first frame the page shows the placeholder, not a broken image."""
    deadline = time.monotonic() + HOLD_FRAMES_S - 1.0
    state = None
    while time.monotonic() < deadline:
        state = page.evaluate(LAYOUT)
        if state is not None and state["rows"] > 0:
            break
        time.sleep(0.1)
    checks.check(state is not None and state["waiting"] and state["frame_hidden"]
                 and not state["has_frame"],
                 "before the first frame the page says it waits for it (no broken image)",
                 str(state and {k: state[k] for k in ("waiting", "frame_hidden", "has_frame")}))
    if state is not None:
        (checks.work / "page-waiting.png").write_bytes(base64.b64decode(page.screenshot()))


def overlap(a, b):
    return a["x"] < b["x"] + b["w"] and b["x"] < a["x"] + a["w"] and \
        a["y"] < b["y"] + b["h"] and b["y"] < a["y"] + a["h"]


def check_layout(checks, page, width, height):
    """At width x height: view and map side by side, the counters on the first screen, and the
    map's scale bar, north arrow and labels; a screenshot into the test's folder."""
    page.set_viewport(width, height)
    time.sleep(0.8)  # a map update or more at the new size
    state = page.evaluate(LAYOUT)
    shot = checks.work / f"page-{width}x{height}.png"
    shot.write_bytes(base64.b64decode(page.screenshot()))
    print(f"screenshot: {shot}", flush=True)
    if not checks.check(state is not None, f"{width}x{height}: the page's layout is read"):
        return
    view, live_map = state["view"], state["map"]
    on_screen = all(b["x"] >= 0 and b["right"] <= state["vw"] + 0.5 and b["bottom"] <=
                    state["vh"] + 0.5 for b in (view, live_map))
    checks.check(abs(view["y"] - live_map["y"]) < 2 and live_map["x"] >= view["right"] - 0.5
                 and view["w"] >= 0.3 * width and on_screen,
                 f"{width}x{height}: view and map side by side, on the first screen",
                 f"view {view}, map {live_map}")
    checks.check(state["rows"] >= 8 and state["counters_bottom"] <= state["vh"],
                 f"{width}x{height}: the counters are visible without scrolling",
                 f"{state['rows']} rows down to {state['counters_bottom']} of {state['vh']} px")
    checks.check(state["has_frame"] and not state["waiting"],
                 f"{width}x{height}: the frame replaced the placeholder")
    drawn = state["map_layout"]
    if not checks.check(drawn is not None and drawn["scaleBar"] is not None,
                        f"{width}x{height}: the map drew its furniture"):
        return
    bar = drawn["scaleBar"]
    mantissa = bar["metres"] / 10 ** math.floor(math.log10(bar["metres"]) + 1e-9)
    checks.check(any(abs(mantissa - m) < 1e-9 for m in (1, 2, 5)) and bar["x0"] >= 0
                 and bar["x1"] <= drawn["width"] and 0 < bar["y"] <= drawn["height"],
                 f"{width}x{height}: a scale bar of 1, 2 or 5 times a power of ten metres, "
                 "inside the map", str(bar))
    time_box, north = drawn["furniture"][0], drawn["furniture"][1]
    checks.check(north["x"] >= 0 and north["x"] + north["w"] <= drawn["width"],
                 f"{width}x{height}: a north arrow inside the map", str(north))
    labels = drawn["labels"]
    worded = all(re.search(r" -?\d+ m \d{3}\u00b0$", label["text"]) for label in labels)
    clear = all(not overlap(label, time_box) for label in labels) and all(
        not overlap(a, b) for i, a in enumerate(labels) for b in labels[i + 1:])
    checks.check(len(labels) >= 3 and worded and clear,
                 f"{width}x{height}: each label with height (m) and heading, clear of the time "
                 "stamp and of each other", str([label["text"] for label in labels]))


# what the page shows of the battle: the weapons table, the kill log, what the map drew
BATTLE = """(() => ({
  weapons: Object.fromEntries([...document.querySelectorAll('#weapons tr')]
    .map(r => [r.children[0].textContent, r.children[1].textContent])),
  log: [...document.querySelectorAll('#kill-log li')].map(li => li.textContent),
  missiles: window.seat?.map?.layout?.missiles ?? 0,
  explosions: window.seat?.map?.layout?.explosions?.length ?? 0}))()"""


def check_battle(checks, page):
    """The space bar held fires one burst, M a missile at the target ahead: the page shows the
    weapons left, the map the missile and a detonation, the kill log the shots and the kill."""
    page.key(" ", True)
    page.key(" ", True, repeat=True)  # held: the key repeats, the gun does not
    page.key(" ", False)
    page.key("m", True)
    page.key("m", False)
    state, missile_drawn, explosion_drawn = None, False, False
    deadline = time.monotonic() + 12
    while time.monotonic() < deadline:
        state = page.evaluate(BATTLE) or state
        if state is not None:
            missile_drawn |= state["missiles"] > 0
            killed = any(line.endswith(" BANDIT 2 destroyed") for line in state["log"])
            explosion_drawn |= killed and state["explosions"] > 0  # the missile's, or the gun's
            if killed and missile_drawn and explosion_drawn:
                break
        time.sleep(0.1)
    if not checks.check(state is not None, "the page's weapons and kill log are read"):
        return
    weapons = state["weapons"]
    checks.check(weapons.get("gun rounds") == "180" and weapons.get("missiles") == "1"
                 and weapons.get("damage") == "none",
                 "the page shows the rounds (one burst of 20 of 200) and missiles (1 of 2) left "
                 "and no damage", str(weapons))
    checks.check(missile_drawn, "the map draws the missile in flight")
    checks.check(explosion_drawn, "the map draws a detonation when the target is destroyed")
    log = state["log"]
    stamped = all(re.match(r"\d\d:\d\d:\d\d ", line) for line in log)
    wanted = ["SEAT 1 fired 20 rounds", "SEAT 1 fired a missile", "BANDIT 2 destroyed"]
    checks.check(stamped and all(any(line.endswith(" " + w) for line in log) for w in wanted),
                 "the kill log has the burst, the missile and the kill, each with its time",
                 str(log))
    summary = web_client.get_json(WEB_PORT, "/api/summary")
    web, battle = summary["web"], summary["battle"]
    checks.check(web["inputs_fired"] == 2 and web["inputs_refused"] == 0
                 and battle["bursts_fired"] == 1 and battle["missiles_fired"] == 1,
                 "the node took both shots from the page, the stick first (none refused)",
                 f"web {web['inputs_fired']} fired, {web['inputs_refused']} refused; battle {battle}")


def body(checks):
    harness.require_loopback_multicast(GROUP, PORT)
    if BROWSER not in BROWSERS:
        raise ValueError(f"--browser {BROWSER}: chromium or firefox")
    names, start = BROWSERS[BROWSER]
    if not any(shutil.which(n) for n in names):
        harness.skip(f"{names[0]} is not installed (scripts/setup installs it)")
    ex = harness.EXERCISES
    seat_file = harness.write_exercise(ex / "node_a.toml", checks.work / "seat.toml",
                                       network={**NETWORK, "site": 1}, aircraft=[PILOTED, TARGET])
    peer_file = harness.write_exercise(ex / "node_b.toml", checks.work / "peer.toml",
                                       network={**NETWORK, "site": 2})
    # the seat first, so that it hears the peer's first PDUs (the next come a heartbeat later)
    node = checks.node(seat_file, "seat", duration_s=DURATION_S,
                       extra=["--web", f"127.0.0.1:{WEB_PORT}", "--view", "chase"])
    started = node.wait_started()
    peer = checks.node(peer_file, "peer", duration_s=DURATION_S)
    if not checks.check(started and peer.wait_started(), "both nodes start"):
        return
    peer_started = time.monotonic()

    profile = tempfile.mkdtemp(prefix=f"disnode-{BROWSER}-")
    browser, page = start(checks, profile)
    try:
        page.navigate(f"http://127.0.0.1:{WEB_PORT}/")
        check_placeholder(checks, page)

        # the page lists the second node's aircraft
        markings = []
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline:
            markings = page.evaluate("[...document.querySelectorAll('#entities tbody tr')]"
                                     ".map(r => r.children[1].textContent)") or []
            if "NAVION 2" in markings and "NAVION 5" in markings:
                break
            time.sleep(0.3)
        checks.check({"NAVION 2", "NAVION 5", "SEAT 1"} <= set(markings),
                     "the page lists the second node's aircraft (and its own)", str(markings))
        status = page.evaluate("document.getElementById('status').textContent")
        checks.check(status == "live", "the page's WebSocket is live", str(status))

        # a frame, not blank, that changes (a frame still loading has no stats yet: again)
        def frame_stats():
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                stats = page.evaluate(FRAME_STATS)
                if stats is not None:
                    return stats
                time.sleep(0.05)
            return None

        first = frame_stats()
        time.sleep(1.5)
        second = frame_stats()
        checks.check(first is not None and first["width"] == 640 and first["colours"] >= 20,
                     "the page shows a rendered frame, not blank", str(first))
        checks.check(second is not None and first is not None and second["hash"] != first["hash"],
                     "the frame changes over time", f"{first} then {second}")
        shots = [page.screenshot() for _ in range(2)]
        checks.check(all(len(s) > 20000 for s in shots),
                     "the page's screenshot is not blank", f"{[len(s) for s in shots]} base64 bytes")
        for width, height in ((1280, 800), (1920, 1080)):
            check_layout(checks, page, width, height)
        page.set_viewport(1280, 800)
        if SCREENSHOT is not None:  # small, for the docs
            SCREENSHOT.write_bytes(base64.b64decode(page.screenshot(jpeg=True)))

        check_battle(checks, page)

        # a held Down arrow: stick back, nose up
        web_client.wait_peer_heard(peer_started)
        start = time.time()
        page.key("ArrowDown", True)
        time.sleep(3.0)
        page.key("ArrowDown", False)
        released = time.time()
        flown_by = page.evaluate("[...document.querySelectorAll('#controls tr')]"
                                 ".map(r => r.textContent).join(' | ')")
        checks.check("this page" in (flown_by or ""), "the page flies the aircraft", str(flown_by))
        page.close()
    finally:
        browser.terminate()
        try:
            browser.wait(timeout=10)
        except subprocess.TimeoutExpired:
            browser.kill()
        shutil.rmtree(profile, ignore_errors=True)

    checks.check(harness.wait_all([node, peer], timeout_s=DURATION_S + 20) == [0, 0],
                 "the nodes exit 0")
    web_client.check_pitch_up(checks, node, peer, start, released, "the held key")

# each browser: the names of its program, and how to start it
BROWSERS = {"chromium": (("chromium", "chromium-browser"), start_chromium),
            "firefox": (("firefox-esr", "firefox"), start_firefox)}

if __name__ == "__main__":
    harness.run_test(TEST_NAME, __doc__, body)
