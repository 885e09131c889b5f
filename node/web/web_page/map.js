// The live map: the entities of the last update at their NED position (north up), with call
// sign, height and heading, force colour and a trail, missiles as small darts and detonations as
// circles; every other entity of the world (GET /api/map, read by readPlaces) a dot of its force's
// colour beneath them; a scale bar, a north arrow and the time of the update. A click selects the
// nearest entity.

export const FORCE_COLOURS = { 0: "#c0c0c0", 1: "#3b82f6", 2: "#ef4444", 3: "#22c55e" };
const TRAIL_POINTS = 120; // at 10 Hz: 12 s
const MARGIN = 10; // pixels kept free at the canvas's edges
const SCALE_BAR_MAX = 0.3; // of the canvas's width, at most
const EXPLOSION_S = 2; // an explosion's life (the renderer's kExplosionLifetime_s), fading out
const EXPLOSION_MIN_PX = 6; // at the map's scale a fireball is a pixel or two: drawn larger

// the UTC time of day of a unix time, "hh:mm:ss"
export function utcClock(unixS) {
  return new Date(unixS * 1000).toISOString().slice(11, 19);
}

export function entityKey(e) {
  return `${e.id.site}:${e.id.application}:${e.id.entity}`;
}

// the longest of 1, 2, 5, 10, 20, 50, ... metres that is at most `metres`
export function scaleStep(metres) {
  const decade = 10 ** Math.floor(Math.log10(metres));
  return [5, 2, 1].map((m) => m * decade).find((step) => step <= metres) ?? decade;
}

const DOT_PX = 2; // an entity of /api/map that the update does not show: a square this wide
const MAX_PLACE_M = 2e7; // half the Earth's circumference: a place further out is a report gone wild

// the numbers of an entity's ID as one number: site, application, entity (each 16 bits)
export const idNumber = (site, application, entity) => (site * 65536 + application) * 65536 + entity;

// every entity's place from the bytes of /api/map (docs/web.md): little-endian, a 16-byte header
// ("DMAP", the count, the UNIX time), then columns; the typed arrays view the bytes in place
export function readPlaces(buffer) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 4));
  if (buffer.byteLength < 16 || magic !== "DMAP") throw new Error("/api/map: not a map");
  const n = view.getUint32(4, true);
  if (buffer.byteLength !== 16 + 20 * n) throw new Error("/api/map: the wrong length");
  return {
    n,
    unixS: view.getFloat64(8, true),
    north: new Float32Array(buffer, 16, n),
    east: new Float32Array(buffer, 16 + 4 * n, n),
    site: new Uint16Array(buffer, 16 + 12 * n, n),
    application: new Uint16Array(buffer, 16 + 14 * n, n),
    entity: new Uint16Array(buffer, 16 + 16 * n, n),
    force: new Uint8Array(buffer, 16 + 18 * n, n),
  };
}

const overlaps = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

export class LiveMap {
  constructor(canvas, onSelect) {
    this.canvas = canvas;
    this.trails = new Map();
    this.entities = [];
    this.explosions = [];
    this.selected = null;
    this.unixS = null;
    this.scale = 0.05; // pixels per metre, fitted to what is there
    this.centre = [0, 0];
    this.layout = null; // what the last draw placed where (boxes in canvas pixels)
    this.places = null; // readPlaces' of the entities the updates do not show, and their extent
    this.dots = document.createElement("canvas"); // those drawn, for the draws until they change
    this.dotsDrawn = "";
    canvas.addEventListener("click", (event) => {
      const r = canvas.getBoundingClientRect();
      const x = (event.clientX - r.left) * (canvas.width / r.width);
      const y = (event.clientY - r.top) * (canvas.height / r.height);
      let best = null, bestD = 20 * 20;
      for (const e of this.entities) {
        const [px, py] = this.toPixels(e.position_ned_m);
        const d = (px - x) ** 2 + (py - y) ** 2;
        if (d < bestD) { best = e; bestD = d; }
      }
      // else the nearest dot
      let id = best?.id ?? null;
      const p = this.places;
      for (let k = 0; !best && p && k < p.n; ++k) {
        if (p.hidden.has(k)) continue;
        const [px, py] = this.toPixels([p.north[k], p.east[k]]);
        const d = (px - x) ** 2 + (py - y) ** 2;
        if (d < bestD) {
          bestD = d;
          id = { site: p.site[k], application: p.application[k], entity: p.entity[k] };
        }
      }
      this.selected = id ? entityKey({ id }) : null;
      onSelect(this.selected, id);
    });
  }

  // every entity's place (readPlaces'): those the last update did not show are drawn as dots, but
  // for any beyond MAX_PLACE_M (or float32's range), which are left out
  setPlaces(places) {
    const shown = new Set(this.entities.map((e) => idNumber(e.id.site, e.id.application, e.id.entity)));
    const hidden = new Set();
    let n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
    for (let k = 0; k < places.n; ++k) {
      if (shown.has(idNumber(places.site[k], places.application[k], places.entity[k])) ||
          !(Math.abs(places.north[k]) <= MAX_PLACE_M && Math.abs(places.east[k]) <= MAX_PLACE_M)) {
        hidden.add(k);
        continue;
      }
      const n = places.north[k], east = places.east[k];
      n0 = Math.min(n0, n); n1 = Math.max(n1, n); e0 = Math.min(e0, east); e1 = Math.max(e1, east);
    }
    this.places = { ...places, hidden, extent: [n0, n1, e0, e1], version: (this.places?.version ?? 0) + 1 };
    this.fit();
    this.draw();
  }

  toPixels(ned) {
    return [this.canvas.width / 2 + (ned[1] - this.centre[1]) * this.scale,
            this.canvas.height / 2 - (ned[0] - this.centre[0]) * this.scale];
  }

  update(entities, unixS, explosions) {
    this.entities = entities;
    this.explosions = explosions;
    this.unixS = unixS;
    const seen = new Set();
    for (const e of entities) {
      const k = entityKey(e);
      seen.add(k);
      const trail = this.trails.get(k) ?? [];
      trail.push(e.position_ned_m);
      if (trail.length > TRAIL_POINTS) trail.shift();
      this.trails.set(k, trail);
    }
    for (const k of [...this.trails.keys()]) if (!seen.has(k)) this.trails.delete(k);
    this.fit();
    this.draw();
  }

  // centre on the entities and the dots and zoom to hold them all (with a margin), at least 2 km
  // across
  fit() {
    let [n0, n1, e0, e1] = this.places?.extent ?? [Infinity, -Infinity, Infinity, -Infinity];
    if (this.entities.length === 0 && !(n0 <= n1)) return;
    for (const e of this.entities) {
      const [n, east] = e.position_ned_m;
      n0 = Math.min(n0, n); n1 = Math.max(n1, n); e0 = Math.min(e0, east); e1 = Math.max(e1, east);
    }
    this.centre = [(n0 + n1) / 2, (e0 + e1) / 2];
    const span = Math.max(2000, (n1 - n0) * 1.3, (e1 - e0) * 1.3);
    this.scale = Math.min(this.canvas.width, this.canvas.height) / span;
  }

  // the time of the update, top left
  drawTime(g) {
    const text = this.unixS === null ? "" : utcClock(this.unixS) + " UTC";
    const w = g.measureText(text).width + 8;
    g.fillStyle = "rgba(16, 32, 48, 0.8)";
    g.fillRect(MARGIN - 4, MARGIN - 2, w, 18);
    g.fillStyle = "#e8e8e8";
    g.fillText(text, MARGIN, MARGIN + 11);
    return { x: MARGIN - 4, y: MARGIN - 2, w, h: 18 };
  }

  // an arrow pointing north with an N, top right
  drawNorth(g) {
    const x = this.canvas.width - MARGIN - 10, top = MARGIN;
    g.fillStyle = "#e8e8e8";
    g.beginPath();
    g.moveTo(x, top + 14); g.lineTo(x + 6, top + 34); g.lineTo(x, top + 29); g.lineTo(x - 6, top + 34);
    g.closePath();
    g.fill();
    g.fillText("N", x - g.measureText("N").width / 2, top + 11);
    return { x: x - 10, y: top, w: 20, h: 36 };
  }

  // a bar of 1, 2 or 5 times a power of ten metres, bottom left, inside the canvas
  drawScaleBar(g) {
    const metres = scaleStep((SCALE_BAR_MAX * this.canvas.width - 2 * MARGIN) / this.scale);
    const pixels = metres * this.scale;
    const text = metres >= 1000 ? `${metres / 1000} km` : `${metres} m`;
    const x0 = MARGIN, y = this.canvas.height - MARGIN;
    g.strokeStyle = "#e8e8e8";
    g.fillStyle = "#e8e8e8";
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(x0, y - 6); g.lineTo(x0, y); g.lineTo(x0 + pixels, y); g.lineTo(x0 + pixels, y - 6);
    g.stroke();
    const textWidth = g.measureText(text).width;
    g.fillText(text, x0 + (pixels - textWidth) / 2, y - 5);
    this.scaleBar = { metres, pixels, x0, x1: x0 + pixels, y, text };
    return { x: x0 - 2, y: y - 18, w: Math.max(pixels, textWidth) + 4, h: 20 };
  }

  // the entities the update does not show: one path of squares per force, on whole pixels (at
  // 100,000 four times faster than anywhere), drawn again only when the places or the map's scale
  // and centre change
  drawDots(g) {
    const p = this.places;
    if (!p) return;
    const { width, height } = this.canvas;
    const drawn = `${p.version} ${this.scale} ${this.centre} ${width}x${height}`;
    if (drawn !== this.dotsDrawn) {
      this.dots.width = width;
      this.dots.height = height;
      const d = this.dots.getContext("2d");
      const forces = Object.keys(FORCE_COLOURS).length; // 0 other .. 3 neutral
      const paths = Array.from({ length: forces }, () => new Path2D());
      const x0 = width / 2 - this.centre[1] * this.scale - DOT_PX / 2;
      const y0 = height / 2 + this.centre[0] * this.scale - DOT_PX / 2;
      for (let k = 0; k < p.n; ++k) {
        if (p.hidden.has(k)) continue;
        const x = Math.round(x0 + p.east[k] * this.scale), y = Math.round(y0 - p.north[k] * this.scale);
        paths[p.force[k] < forces ? p.force[k] : 0].rect(x, y, DOT_PX, DOT_PX);
      }
      paths.forEach((path, force) => {
        d.fillStyle = FORCE_COLOURS[force];
        d.fill(path);
      });
      this.dotsDrawn = drawn;
    }
    g.drawImage(this.dots, 0, 0);
  }

  draw() {
    const g = this.canvas.getContext("2d");
    g.fillStyle = "#102030";
    g.fillRect(0, 0, this.canvas.width, this.canvas.height);
    // the runway at the origin, 2 km north-south
    g.strokeStyle = "#667";
    g.lineWidth = 3;
    g.beginPath();
    g.moveTo(...this.toPixels([-1000, 0]));
    g.lineTo(...this.toPixels([1000, 0]));
    g.stroke();
    g.font = "11px sans-serif";
    this.drawDots(g);

    // trails and markers
    for (const e of this.entities) {
      const k = entityKey(e);
      const colour = FORCE_COLOURS[e.force] ?? FORCE_COLOURS[0];
      const trail = this.trails.get(k) ?? [];
      g.strokeStyle = colour;
      g.globalAlpha = 0.5;
      g.lineWidth = 1;
      g.beginPath();
      trail.forEach((p, i) => (i ? g.lineTo(...this.toPixels(p)) : g.moveTo(...this.toPixels(p))));
      g.stroke();
      g.globalAlpha = 1;
      const [x, y] = this.toPixels(e.position_ned_m);
      const h = (e.heading_deg * Math.PI) / 180;
      g.save();
      g.translate(x, y);
      g.rotate(h);
      if (e.missile) {
        // a dart: a short shaft in its force's colour, a white head
        g.strokeStyle = colour;
        g.lineWidth = 2;
        g.beginPath();
        g.moveTo(0, -5); g.lineTo(0, 7);
        g.stroke();
        g.fillStyle = "#ffffff";
        g.beginPath();
        g.moveTo(0, -10); g.lineTo(3.5, -4); g.lineTo(-3.5, -4);
        g.closePath();
        g.fill();
      } else {
        g.fillStyle = colour;
        g.beginPath();
        g.moveTo(0, -8); g.lineTo(5, 6); g.lineTo(0, 3); g.lineTo(-5, 6);
        g.closePath();
        g.fill();
      }
      g.restore();
      if (k === this.selected) {
        g.strokeStyle = "#ffd54a";
        g.lineWidth = 2;
        g.strokeRect(x - 11, y - 11, 22, 22);
      }
    }

    // detonations: a circle that grows as it fades
    const explosions = [];
    for (const x of this.explosions) {
      const [px, py] = this.toPixels(x.position_ned_m);
      const life = Math.min(1, Math.max(0, x.age_s / EXPLOSION_S));
      const r = Math.max(EXPLOSION_MIN_PX, x.radius_m * this.scale) * (0.5 + life);
      g.globalAlpha = 1 - 0.8 * life;
      g.fillStyle = "rgba(255, 150, 40, 0.45)";
      g.strokeStyle = "#ffb040";
      g.lineWidth = 2;
      g.beginPath();
      g.arc(px, py, r, 0, 2 * Math.PI);
      g.fill();
      g.stroke();
      g.globalAlpha = 1;
      explosions.push({ x: px, y: py, r });
    }

    // the furniture, then each label where it covers neither it nor another label (or none)
    const taken = [this.drawTime(g), this.drawNorth(g), this.drawScaleBar(g)];
    const furniture = taken.slice();
    const labels = [];
    const inside = (b) => b.x >= 0 && b.y >= 0 && b.x + b.w <= this.canvas.width &&
      b.y + b.h <= this.canvas.height;
    for (const e of this.entities) {
      if (e.missile) continue; // its dart says enough
      const [x, y] = this.toPixels(e.position_ned_m);
      const text = `${e.marking || entityKey(e)} ${Math.round(e.height_m)} m ` +
        `${String(Math.round(e.heading_deg) % 360).padStart(3, "0")}\u00b0`;
      const w = g.measureText(text).width, h = 13;
      const places = [[x + 10, y - 18], [x + 10, y + 6], [x - 10 - w, y - 18], [x - 10 - w, y + 6]];
      const box = places.map(([bx, by]) => ({ x: bx, y: by, w, h }))
        .find((b) => inside(b) && !taken.some((t) => overlaps(b, t)));
      if (!box) continue;
      taken.push(box);
      labels.push({ key: entityKey(e), text, ...box });
      g.fillStyle = "#e8e8e8";
      g.fillText(text, box.x, box.y + 10);
    }
    this.layout = { furniture, labels, scaleBar: this.scaleBar, width: this.canvas.width,
                    height: this.canvas.height, explosions,
                    missiles: this.entities.filter((e) => e.missile).length,
                    dots: this.places ? this.places.n - this.places.hidden.size : 0 };
  }
}
