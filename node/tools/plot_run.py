#!/usr/bin/python3
"""Time histories of a run (the CSV of `disnode fly`, or local.csv of `disnode run --log`), one
PNG per aircraft: alpha and beta; p, q, r; pitch and roll; heading (unwrapped); altitude and
airspeed; the surfaces and throttle. A scripted aircraft has no alpha, beta or controls: its
figure leaves them out and says so. Time runs from the run's first row. Beside each PNG, a JSON
file lists what the figure holds (title, and per panel its labels, legend, tick labels and where
the legend lies), for the tests and for anyone checking a figure without looking at it.
`disnode plot` and `disnode fly --plot` run this script (built into the program); it also runs
by itself:

    python3 node/plot_run.py RUN.csv --out DIR [--id N]... [--size WxH] [--linear N=LINEAR.csv]...
                             [--about JSON]

--about holds {"ID": {"marking": ..., "type": ..., "scripted": bool, "exercise": path}} (written
by disnode from --exercise). A linear CSV (t,alpha,beta,p,q,r,psi,theta,phi,altitude,vt; written
by disnode) is drawn dashed over the aircraft's curves. Exit status: 0; 2 bad input; 3
matplotlib is missing.
"""

import argparse
import csv
import json
import math
import os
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


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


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
                if name == "id":
                    continue
                try:
                    columns.setdefault(name, []).append(float(text))
                except (TypeError, ValueError):
                    fail(f"{path}:{reader.line_num}: {name}: expected a number, got {text!r:.60}")
    return by_id


def heading_curve(t, psi):
    """Heading in degrees against time: from 0..360 at the start, then continuous (unwrapped), so
    that an aircraft flying north draws no jumps between 359 and 0."""
    y = []
    for angle in psi:
        h = (angle * DEG) % 360.0
        if y:
            h += 360.0 * round((y[-1] - h) / 360.0)
        y.append(h)
    return list(t), y


def plot_aircraft(aircraft_id, run, linear, about, run_path, out_stem, width, height):
    """One figure for one aircraft, linear (or None) dashed over the run; writes OUT.png and
    OUT.json."""
    scripted = about.get("scripted", False)
    t0 = run["t"][0]
    t = [x - t0 for x in run["t"]]
    lt = [x - t0 for x in linear["t"]] if linear else None

    # the panels: name, (curves on the left axis), unit; then those with a second axis
    panels = []
    if not scripted:
        panels.append(("alpha", "beta"))
    panels += [("p", "q", "r"), ("theta", "phi"), ("psi",), ("altitude", "vt")]
    if not scripted:
        panels.append(("elevator", "aileron", "rudder", "throttle"))
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(width / DPI, height / DPI),
                             dpi=DPI, layout="constrained")

    # the title: who, what, from which file
    who = about.get("marking") or f"aircraft {aircraft_id}"
    kind = about.get("type")
    lines = [f"{who} (id {aircraft_id})" + (f", {kind}" if kind else "")
             + (", scripted: no angle of attack, sideslip or controls" if scripted else "")]
    files = os.path.basename(run_path)
    if about.get("exercise"):
        files += f" (flown from {about['exercise']})"
    lines.append(files)
    if linear:
        lines.append("nonlinear model (solid), linear model (dashed)")
    title = "\n".join(lines)
    fig.suptitle(title)

    labels = {"alpha": "alpha", "beta": "beta", "p": "p roll rate", "q": "q pitch rate",
              "r": "r yaw rate", "theta": "pitch", "phi": "roll", "psi": "heading",
              "altitude": "altitude", "vt": "airspeed", "elevator": "elevator",
              "aileron": "aileron", "rudder": "rudder", "throttle": "throttle"}

    def draw(ax, name, scale, color):
        x = t
        if name == "psi":
            x, y = heading_curve(t, run["psi"])
        elif name == "altitude":
            y = [-z for z in run["z_d"]]
        else:
            y = [v * scale for v in run[name]]
        (line,) = ax.plot(x, y, color=color, label=labels[name])
        if linear and name in linear:
            if name == "psi":
                lx, ly = heading_curve(lt, linear[name])
            else:
                lx, ly = lt, [v * scale for v in linear[name]]
            ax.plot(lx, ly, "--", color=color)
        return line

    def plain(ax):
        ax.ticklabel_format(axis="both", style="plain", useOffset=False)
        ax.grid(True, alpha=0.3)

    for ax, names in zip(axes, panels):
        handles = []
        if names == ("altitude", "vt"):
            handles.append(draw(ax, "altitude", 1, "C0"))
            ax.set_ylabel("altitude m", color="C0")
            second = ax.twinx()
            handles.append(draw(second, "vt", 1, "C1"))
            second.set_ylabel("airspeed m/s", color="C1")
            plain(second)
        elif "throttle" in names:
            for k, name in enumerate(names[:3]):
                handles.append(draw(ax, name, DEG, f"C{k}"))
            ax.set_ylabel("deflection deg")
            second = ax.twinx()
            handles.append(draw(second, "throttle", 1, "C3"))
            second.set_ylabel("throttle", color="C3")
            second.set_ylim(-0.05, 1.05)
            plain(second)
        else:
            for k, name in enumerate(names):
                handles.append(draw(ax, name, DEG, f"C{k}"))
            ax.set_ylabel("deg/s" if names[0] == "p" else "deg")
        plain(ax)
        # the legend above the panel, outside the traces
        ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=len(handles),
                  fontsize="small", frameon=False, borderaxespad=0.2)
    axes[-1].set_xlabel("time from the start of the run, s")
    axes[-1].set_xlim(0, t[-1] if t[-1] > 0 else 1)

    fig.align_ylabels(axes)
    fig.savefig(out_stem + ".png", dpi=DPI)
    describe(fig, title, axes, out_stem + ".json")
    plt.close(fig)


def describe(fig, title, axes, path):
    """What the figure holds, as drawn: the title, and each panel's labels, legend, tick labels,
    offset text and whether its legend overlaps the traces' area."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    panels = []
    for ax in axes:
        every = [ax] + [other for other in fig.axes if other is not ax
                        and other.bbox.bounds == ax.bbox.bounds]
        legend = ax.get_legend()
        box = legend.get_window_extent(renderer)
        data = ax.get_window_extent(renderer)
        panels.append({
            "legend": [text.get_text() for text in legend.get_texts()],
            "legend_overlaps_traces": bool(box.overlaps(data)),
            "ylabels": [a.get_ylabel() for a in every],
            "yticklabels": [[label.get_text() for label in a.get_yticklabels()] for a in every],
            "offset_texts": [a.yaxis.get_offset_text().get_text() for a in every]
            + [ax.xaxis.get_offset_text().get_text()],
            "x_range": list(ax.get_xlim()),
            "lines": {line.get_label(): [min(line.get_xdata()), max(line.get_xdata())]
                      for a in every for line in a.get_lines()
                      if not line.get_label().startswith("_")},
        })
    summary = {"title": title,
               "size": [int(fig.get_figwidth() * DPI), int(fig.get_figheight() * DPI)],
               "xlabel": axes[-1].get_xlabel(), "panels": panels}
    with open(path, "w") as f:
        json.dump(summary, f, indent=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("--out", required=True)
    parser.add_argument("--id", type=int, action="append")
    parser.add_argument("--size", default="1000x1400")
    parser.add_argument("--linear", action="append", default=[])
    parser.add_argument("--about", default="{}")
    args = parser.parse_args()
    width, height = (int(x) for x in args.size.split("x"))
    about = {int(key): value for key, value in json.loads(args.about).items()}

    run = read_columns(args.csv, set(args.id) if args.id else None)
    if not run:
        fail(f"{args.csv}: no rows" + (f" of aircraft {args.id}" if args.id else ""))
    linear = {}
    for item in args.linear:
        key, path = item.split("=", 1)
        linear[int(key)] = read_columns(path)[None]
    for aircraft_id, columns in sorted(run.items()):
        out_stem = f"{args.out}/aircraft_{aircraft_id}"
        plot_aircraft(aircraft_id, columns, linear.get(aircraft_id), about.get(aircraft_id, {}),
                      args.csv, out_stem, width, height)
        print(out_stem + ".png")


if __name__ == "__main__":
    main()
