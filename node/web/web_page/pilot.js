// The pilot's hands: keyboard (arrows or W/A/S/D stick, Q/E rudder, +/- throttle, space the
// gun, M a missile) and any gamepad through the Gamepad API, as stick positions -1..1 in the
// controls file's conventions (positive elevator: stick forward, nose down; positive aileron:
// right wing down; positive rudder: nose right) around the aircraft's trim, a throttle 0..1, and
// the weapons fired: one shot per press, however long it is held.

const STICK_RATE = 2.0;   // per second, while a key is held
const CENTRE_RATE = 4.0;  // per second, back to the centre when released
const KEY_TRAVEL = 0.6;   // furthest a key moves the stick from its centre
const THROTTLE_RATE = 0.4;
const DEAD_ZONE = 0.08;

const KEYS = {
  ArrowUp: ["elevator", 1], w: ["elevator", 1], ArrowDown: ["elevator", -1], s: ["elevator", -1],
  ArrowRight: ["aileron", 1], d: ["aileron", 1], ArrowLeft: ["aileron", -1], a: ["aileron", -1],
  e: ["rudder", 1], q: ["rudder", -1],
};

// the weapon each key and each gamepad button fires
const FIRE_KEYS = { " ": "gun", m: "missile" };
const FIRE_BUTTONS = { 0: "gun", 1: "missile" };

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

export class Pilot {
  constructor(target) {
    this.held = new Set();
    this.offset = { elevator: 0, aileron: 0, rudder: 0 };
    this.throttle = null; // taken from the aircraft until the pilot moves it
    this.throttleDirection = 0;
    this.active = false;  // true from the first touch of a control
    this.shots = [];      // weapons fired since the last takeShots()
    this.buttonsDown = new Set(); // gamepad fire buttons held at the last step
    target.addEventListener("keydown", (event) => {
      const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
      if (key in FIRE_KEYS) {
        if (!event.repeat) this.shots.push(FIRE_KEYS[key]); // held: the key repeats, not the shot
        this.active = true;
        event.preventDefault(); // the space bar would scroll the page
      } else if (key in KEYS) {
        this.held.add(key);
        this.active = true;
        event.preventDefault();
      } else if (key === "+" || key === "=") {
        this.throttleDirection = 1;
        this.active = true;
      } else if (key === "-" || key === "_") {
        this.throttleDirection = -1;
        this.active = true;
      }
    });
    target.addEventListener("keyup", (event) => {
      const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
      this.held.delete(key);
      if ("+=-_".includes(key)) this.throttleDirection = 0;
    });
    target.addEventListener("blur", () => this.held.clear());
  }

  // moves the stick on by dt seconds; returns the message for the aircraft, or null before the
  // pilot touched anything
  step(dt, aircraft) {
    const pad = [...(navigator.getGamepads?.() ?? [])].find((p) => p);
    const axis = (i) => {
      const v = pad?.axes?.[i] ?? 0;
      return Math.abs(v) < DEAD_ZONE ? 0 : v;
    };
    const padStick = pad ? { elevator: -axis(1), aileron: axis(0), rudder: axis(2) } : null;
    if (padStick && Object.values(padStick).some((v) => v !== 0)) this.active = true;
    // a fire button fires when it goes down
    for (const [button, weapon] of Object.entries(FIRE_BUTTONS)) {
      const down = pad?.buttons?.[button]?.pressed ?? false;
      if (down && !this.buttonsDown.has(button)) {
        this.shots.push(weapon);
        this.active = true;
      }
      if (down) this.buttonsDown.add(button); else this.buttonsDown.delete(button);
    }

    for (const name of ["elevator", "aileron", "rudder"]) {
      let push = 0;
      for (const key of this.held) if (KEYS[key][0] === name) push += KEYS[key][1];
      const o = this.offset[name];
      if (push !== 0) {
        this.offset[name] = clamp(o + push * STICK_RATE * dt, -KEY_TRAVEL, KEY_TRAVEL);
      } else {
        const back = Math.min(Math.abs(o), CENTRE_RATE * dt);
        this.offset[name] = o - Math.sign(o) * back;
      }
    }
    if (!aircraft || !this.active) return null;
    const trim = aircraft.trim;
    if (this.throttle === null) this.throttle = aircraft.controls.throttle;
    const buttons = pad?.buttons ?? [];
    const padThrottle = (buttons[7]?.value ?? 0) - (buttons[6]?.value ?? 0);
    this.throttle = clamp(this.throttle + (this.throttleDirection + padThrottle) * THROTTLE_RATE * dt, 0, 1);
    const stick = {};
    for (const name of ["elevator", "aileron", "rudder"]) {
      const moved = padStick && padStick[name] !== 0 ? padStick[name] : this.offset[name];
      stick[name] = clamp(trim[name] + moved, -1, 1);
    }
    return { stick, throttle: this.throttle, aircraft: aircraft.id.entity };
  }

  // the messages of the shots fired since the last call, for the aircraft (none without one)
  takeShots(aircraft) {
    const shots = this.shots;
    this.shots = [];
    return aircraft ? shots.map((weapon) => ({ fire: weapon, aircraft: aircraft.id.entity })) : [];
  }
}
