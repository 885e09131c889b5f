#!/usr/bin/python3
"""Time histories of a `disnode fly` run, one PNG per aircraft: alpha and beta; p, q, r; psi,
theta, phi; altitude and airspeed; the controls. `disnode plot` and `disnode fly --plot` run this
script (built into the program); it also runs by itself:

    python3 node/plot_run.py RUN.csv --out DIR [--id N]... [--size WxH] [--linear N=LINEAR.csv]...

A linear CSV (t,alpha,beta,p,q,r,psi,theta,phi,altitude,vt; written by disnode) is drawn dashed
over the aircraft's curves. Exit status: 0; 2 bad input; 3 matplotlib is missing.
"""

import argparse
import csv
import math
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    if sys.argv[0] != "-":  # run by disnode (script on stdin), which says it itself
        print("error: plotting needs matplotlib for /usr/bin/python3: "
              "apt-get install python3-matplotlib (scripts/setup installs it)", file=sys.stderr)
    sys.exit(3)

DEG = 180 / math.pi
DPI = 100


def read_columns(path, id_filter=None):
    """The columns of a CSV as lists of floats, by aircraft id when it has an id column."""
    by_id = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        for row in reader:
            key = int(row["id"]) if "id" in row else None
            if id_filter and key not in id_filter:
                continue
            columns = by_id.setdefault(key, {})
            for name, text in row.items():
                if name != "id":
                    columns.setdefault(name, []).append(float(text))
    return by_id


def plot_aircraft(aircraft_id, run, linear, out_path, width, height):
    """One figure of five panels for one aircraft; linear (or None) dashed over the run."""
    fig, axes = plt.subplots(5, 1, sharex=True, figsize=(width / DPI, height / DPI), dpi=DPI,
                             layout="constrained")
    t = run["t"]
    title = f"aircraft {aircraft_id}"
    if linear:
        title += ": nonlinear model (solid), linear model (dashed)"
    fig.suptitle(title)

    def curves(ax, names, scale, unit):
        for name in names:
            (line,) = ax.plot(t, [x * scale for x in run[name]], label=name)
            if linear and name in linear:
                ax.plot(linear["t"], [x * scale for x in linear[name]], "--",
                        color=line.get_color())
        ax.set_ylabel(unit)
        ax.legend(loc="upper right", fontsize="small")
        ax.grid(True, alpha=0.3)

    curves(axes[0], ["alpha", "beta"], DEG, "deg")
    curves(axes[1], ["p", "q", "r"], DEG, "deg/s")
    curves(axes[2], ["psi", "theta", "phi"], DEG, "deg")

    # altitude (left) and airspeed (right)
    ax = axes[3]
    altitude = [-z for z in run["z_d"]]
    ax.plot(t, altitude, color="C0", label="altitude")
    if linear:
        ax.plot(linear["t"], linear["altitude"], "--", color="C0")
    ax.set_ylabel("altitude m", color="C0")
    ax.grid(True, alpha=0.3)
    speed_ax = ax.twinx()
    speed_ax.plot(t, run["vt"], color="C1", label="airspeed")
    if linear:
        speed_ax.plot(linear["t"], linear["vt"], "--", color="C1")
    speed_ax.set_ylabel("airspeed m/s", color="C1")

    # surfaces (left) and throttle (right)
    ax = axes[4]
    for name in ["elevator", "aileron", "rudder"]:
        ax.plot(t, [x * DEG for x in run[name]], label=name)
    ax.set_ylabel("deflection deg")
    ax.legend(loc="upper left", fontsize="small")
    ax.grid(True, alpha=0.3)
    throttle_ax = ax.twinx()
    throttle_ax.plot(t, run["throttle"], color="C3", label="throttle")
    throttle_ax.set_ylabel("throttle", color="C3")
    ax.set_xlabel("t s")

    fig.align_ylabels(axes)
    fig.savefig(out_path, dpi=DPI)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("--out", required=True)
    parser.add_argument("--id", type=int, action="append")
    parser.add_argument("--size", default="1000x1400")
    parser.add_argument("--linear", action="append", default=[])
    args = parser.parse_args()
    width, height = (int(x) for x in args.size.split("x"))

    run = read_columns(args.csv, set(args.id) if args.id else None)
    if not run:
        print(f"error: {args.csv}: no rows" + (f" of aircraft {args.id}" if args.id else ""),
              file=sys.stderr)
        sys.exit(2)
    linear = {}
    for item in args.linear:
        key, path = item.split("=", 1)
        linear[int(key)] = read_columns(path)[None]
    for aircraft_id, columns in sorted(run.items()):
        out_path = f"{args.out}/aircraft_{aircraft_id}.png"
        plot_aircraft(aircraft_id, columns, linear.get(aircraft_id), out_path, width, height)
        print(out_path)


if __name__ == "__main__":
    main()
