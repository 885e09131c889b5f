// The live map: every entity at its NED position (north up), with call sign, force colour and
// a trail; a click selects the nearest entity.

export const FORCE_COLOURS = { 0: "#c0c0c0", 1: "#3b82f6", 2: "#ef4444", 3: "#22c55e" };
const TRAIL_POINTS = 120; // at 10 Hz: 12 s

export function entityKey(e) {
  return `${e.id.site}:${e.id.application}:${e.id.entity}`;
}

export class LiveMap {
  constructor(canvas, onSelect) {
    this.canvas = canvas;
    this.trails = new Map();
    this.entities = [];
    this.selected = null;
    this.scale = 0.05; // pixels per metre, fitted to what is there
    this.centre = [0, 0];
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
      this.selected = best ? entityKey(best) : null;
      onSelect(this.selected);
    });
  }

  toPixels(ned) {
    return [this.canvas.width / 2 + (ned[1] - this.centre[1]) * this.scale,
            this.canvas.height / 2 - (ned[0] - this.centre[0]) * this.scale];
  }

  update(entities) {
    this.entities = entities;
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

  // centre on the entities and zoom to hold them all (with a margin), at least 2 km across
  fit() {
    if (this.entities.length === 0) return;
    let n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
    for (const e of this.entities) {
      const [n, east] = e.position_ned_m;
      n0 = Math.min(n0, n); n1 = Math.max(n1, n); e0 = Math.min(e0, east); e1 = Math.max(e1, east);
    }
    this.centre = [(n0 + n1) / 2, (e0 + e1) / 2];
    const span = Math.max(2000, (n1 - n0) * 1.3, (e1 - e0) * 1.3);
    this.scale = Math.min(this.canvas.width, this.canvas.height) / span;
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
      g.fillStyle = colour;
      g.beginPath();
      g.moveTo(0, -8); g.lineTo(5, 6); g.lineTo(0, 3); g.lineTo(-5, 6);
      g.closePath();
      g.fill();
      g.restore();
      if (k === this.selected) {
        g.strokeStyle = "#ffd54a";
        g.lineWidth = 2;
        g.strokeRect(x - 11, y - 11, 22, 22);
      }
      g.fillStyle = "#e8e8e8";
      g.fillText(e.marking || k, x + 10, y - 8);
    }
  }
}
