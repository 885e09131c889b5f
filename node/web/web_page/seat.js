// The seat: one WebSocket to the node brings the entities and explosions (JSON, 10 Hz) and the
// rendered frames (JPEG); the page sends the pilot's stick and shots back and the view it wants,
// and is told who flies the aircraft (one page at a time). The counters come from GET
// /api/summary once a second, every entity's place for the map from GET /api/map once a second,
// and while a search is typed the table's rows from GET /api/entities?search=...&near=...; the
// kill log from what changes between updates.

import { LiveMap, entityKey, readPlaces, utcClock } from "./map.js";
import { Pilot } from "./pilot.js";

const INPUT_PERIOD_MS = 50; // 20 messages a second while piloting
const DAMAGE = ["none", "slight", "moderate", "destroyed"]; // DIS appearance damage 0..3
const KILL_LOG_LENGTH = 12; // events kept, newest first
const SEARCH_ROWS = 200; // the nearest entities a search lists
const POLL_MS = 1000; // the map's places and a search's rows, again each second
const $ = (id) => document.getElementById(id);

let entities = [];
let entitiesTotal = 0;
let selected = null;
let found = null; // the rows of the search typed (nearest first), or null: the update's
let socket = null;
const flownBy = new Map(); // aircraft entity number: "you", "another page" or null
const lastSeen = new Map(); // entity key: its damage and weapons left in the last update with it
const killLog = []; // {time, text}, newest first
const pilot = new Pilot(window);
const map = new LiveMap($("map"), (key) => select(key));
window.seat = { map }; // for the browser test

// the selected entity: highlighted in the map and the table, followed by the tower view
function select(key, id = [...entities, ...(found ?? [])].find((x) => entityKey(x) === key)?.id) {
  selected = key;
  map.selected = key;
  if (socket?.readyState === WebSocket.OPEN) socket.send(JSON.stringify({ select: id ?? null }));
  renderTable();
}

const token = new URLSearchParams(location.search).get("token");
const withToken = (path) => (token
  ? `${path}${path.includes("?") ? "&" : "?"}token=${encodeURIComponent(token)}` : path);

function cell(text) {
  const td = document.createElement("td");
  td.textContent = text;
  return td;
}

const fixed = (v, digits) => (typeof v === "number" ? v.toFixed(digits) : "");

// the update's entities, or the search's
function renderTable() {
  const rows = found ?? entities;
  const more = found ? found.length > SEARCH_ROWS : entitiesTotal > entities.length;
  $("shown").textContent = found
    ? `(${more ? `the ${SEARCH_ROWS} nearest of more` : found.length} found)`
    : more ? `(the ${entities.length} nearest of ${entitiesTotal})` : "";
  const body = $("entities").querySelector("tbody");
  body.replaceChildren(...rows.slice(0, SEARCH_ROWS).map((e) => {
    const tr = document.createElement("tr");
    const k = entityKey(e);
    tr.dataset.key = k;
    tr.className = (e.local ? "local" : "remote") + (k === selected ? " selected" : "");
    for (const v of [k, e.marking, e.entity_type, e.force, e.local ? "local" : "remote",
                     fixed(e.position_ned_m[0], 0), fixed(e.position_ned_m[1], 0),
                     fixed(e.latitude_deg, 5), fixed(e.longitude_deg, 5), fixed(e.height_m, 0),
                     fixed(e.heading_deg, 1), fixed(e.pitch_deg, 1), fixed(e.roll_deg, 1),
                     fixed(e.speed_mps, 1), e.dr_algorithm, e.pdus,
                     fixed(e.seconds_since_heard, 1), DAMAGE[e.damage] ?? ""]) {
      tr.append(cell(v));
    }
    tr.addEventListener("click", () => select(k));
    return tr;
  }));
}

// rows of a name and a value (the value's cell of class `className`, if given)
function renderPairs(table, pairs) {
  table.replaceChildren(...pairs.map(([name, value, className]) => {
    const tr = document.createElement("tr");
    const th = document.createElement("th");
    th.textContent = name;
    const td = cell(value);
    if (className) td.className = className;
    tr.append(th, td);
    return tr;
  }));
}

// how many fewer a count of weapons is than before (0 when either is not a count)
const spent = (was, now) => (typeof was === "number" && typeof now === "number" ? was - now : 0);

// the battle's events as the updates show them: an entity's damage going up, the flown
// aircraft's rounds and missiles going down; an entity seen for the first time has no past
function logEvents(update) {
  const time = utcClock(update.unix_s);
  const note = (text) => killLog.unshift({ time, text });
  for (const e of update.entities) {
    const k = entityKey(e);
    const name = e.marking || k;
    const before = lastSeen.get(k);
    if (before && e.damage > before.damage) {
      note(e.damage === 3 ? `${name} destroyed` : `${name} damaged: ${DAMAGE[e.damage]}`);
    }
    const rounds = spent(before?.rounds_left, e.rounds_left);
    if (rounds > 0) note(`${name} fired ${rounds} rounds`);
    const missiles = spent(before?.missiles_left, e.missiles_left);
    if (missiles > 0) note(`${name} fired ${missiles === 1 ? "a missile" : `${missiles} missiles`}`);
    lastSeen.set(k, { damage: e.damage, rounds_left: e.rounds_left, missiles_left: e.missiles_left });
  }
  killLog.splice(KILL_LOG_LENGTH);
  $("kill-log").replaceChildren(...killLog.map(({ time: t, text }) => {
    const li = document.createElement("li");
    const stamp = document.createElement("time");
    stamp.textContent = t;
    li.append(stamp, ` ${text}`);
    return li;
  }));
}

// the flown aircraft's damage and the weapons it has left (none carried: "none")
function renderWeapons() {
  const aircraft = piloted();
  if (!aircraft) return;
  const left = (n) => (typeof n === "number" ? String(n) : "none");
  renderPairs($("weapons"), [
    ["damage", DAMAGE[aircraft.damage] ?? "", `damage-${aircraft.damage}`],
    ["gun rounds", left(aircraft.rounds_left)],
    ["missiles", left(aircraft.missiles_left)],
  ]);
}

// PDUs a second from two summaries a second apart
let lastSummary = null;
async function pollSummary() {
  try {
    const response = await fetch(withToken("/api/summary"));
    const s = await response.json();
    const rate = (key) => lastSummary
      ? ((s[key] - lastSummary[key]) / Math.max(1e-3, s.end_unix_s - lastSummary.end_unix_s)).toFixed(0)
      : "";
    renderPairs($("counters"), [
      ["PDUs/s sent", rate("pdus_sent")], ["PDUs/s received", rate("pdus_received")],
      ["remote entities", s.entities_present], ["malformed", s.malformed],
      ["identity conflicts", s.identity_conflicts],
      ["exercise", s.management.frozen ? `FROZEN (${s.management.freezes} freezes)`
        : s.management.ended_by ? `stopped: ${s.management.ended_by}` : "running"],
      ["dropped", s.dropped], ["late frames", `${s.late_frames} of ${s.frames}`],
      ["skipped frames", s.frames_skipped],
      ["frames to this seat", s.web.frames_sent], ["frames dropped", s.web.frames_dropped],
      // the area of interest, when the exercise has one: the cell groups held and their traffic
      ...(s.area_of_interest ? [["cell groups held", `${s.area_of_interest.groups_joined} (at most ` +
        `${s.area_of_interest.groups_joined_max}; ${s.area_of_interest.joins} joined, ` +
        `${s.area_of_interest.leaves} left)`]] : []),
    ]);
    lastSummary = s;
  } catch (error) {
    $("status").textContent = `summary: ${error}`;
  }
}

// every entity's place, for the map
async function pollMap() {
  try {
    const response = await fetch(withToken("/api/map"));
    if (response.ok) map.setPlaces(readPlaces(await response.arrayBuffer()));
  } catch (error) {
    $("status").textContent = `map: ${error}`;
  }
  setTimeout(pollMap, POLL_MS);
}

// the entities whose marking or ID holds the search's text, the nearest first (one more than
// shown: then there are more)
async function pollSearch() {
  const text = $("search").value.trim();
  if (!text) {
    found = null;
  } else {
    try {
      const response = await fetch(withToken(
        `/api/entities?search=${encodeURIComponent(text)}&near=${SEARCH_ROWS + 1}`));
      if (text === $("search").value.trim()) found = response.ok ? await response.json() : [];
    } catch (error) {
      $("status").textContent = `search: ${error}`;
    }
  }
  renderTable();
}

function piloted() {
  return entities.find((e) => e.local && e.piloted);
}

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  socket = new WebSocket(`${scheme}://${location.host}${withToken("/ws")}`);
  socket.binaryType = "blob";
  socket.addEventListener("open", () => {
    $("status").textContent = "live";
    $("status").className = "live";
  });
  socket.addEventListener("close", () => {
    $("status").textContent = "connection lost: reconnecting";
    $("status").className = "lost";
    setTimeout(connect, 1000);
  });
  socket.addEventListener("message", (event) => {
    if (event.data instanceof Blob) {
      const url = URL.createObjectURL(event.data);
      const img = $("frame");
      const old = img.src;
      img.src = url;
      if (old.startsWith("blob:")) URL.revokeObjectURL(old);
      // the first frame replaces the placeholder
      img.hidden = false;
      $("waiting").hidden = true;
      return;
    }
    const update = JSON.parse(event.data);
    // the view of this page's frames: the command line's at first, then the one it chose
    if (update.type === "view") {
      if (document.activeElement !== $("view")) $("view").value = update.view;
      return;
    }
    // who flies an aircraft: this page, another (this page's stick waits), or nobody
    if (update.type === "pilot") {
      flownBy.set(update.aircraft, update.flown_by);
      return;
    }
    if (update.type !== "entities") return;
    entities = update.entities;
    entitiesTotal = update.entities_total ?? entities.length;
    map.update(entities, update.unix_s, update.explosions);
    renderTable();
    renderWeapons();
    logEvents(update);
  });
}

$("view").addEventListener("change", () => {
  if (socket?.readyState === WebSocket.OPEN) socket.send(JSON.stringify({ view: $("view").value }));
  $("view").blur(); // the keys are for the stick
});

let lastStep = performance.now();
setInterval(() => {
  const now = performance.now();
  const message = pilot.step((now - lastStep) / 1000, piloted());
  lastStep = now;
  const aircraft = piloted();
  if (aircraft) {
    const c = message ? { ...message.stick, throttle: message.throttle } : aircraft.controls;
    const by = flownBy.get(aircraft.id.entity);
    renderPairs($("controls"), [
      ["aircraft", `${entityKey(aircraft)} ${aircraft.marking}`],
      ["flown by", by === "you" ? "this page" : by === "another page"
        ? "another page: this stick waits until it lets go" : aircraft.live ? "a page" : "its schedule"],
      ...["elevator", "aileron", "rudder", "throttle"].map((n) => [n, c[n].toFixed(2)]),
    ]);
  }
  // the stick first: it takes the aircraft, and only the page that flies it may fire
  const shots = pilot.takeShots(message ? aircraft : null);
  if (message && socket?.readyState === WebSocket.OPEN) {
    for (const m of [message, ...shots]) socket.send(JSON.stringify(m));
  }
}, INPUT_PERIOD_MS);

// a search as it is typed (the keys then are not the stick's), and again each second
let searchTimer = null;
$("search").addEventListener("input", () => {
  clearTimeout(searchTimer);
  searchTimer = setTimeout(pollSearch, 250);
});
$("search").addEventListener("keydown", (event) => event.stopPropagation());
setInterval(() => { if (found) pollSearch(); }, POLL_MS);

connect();
pollSummary();
setInterval(pollSummary, 1000);
pollMap();
