"""report.md and plots/ of a `disnode sweep` directory (run by disnode, embedded in it).

Reads sweep.json, results.csv, timeline.csv and live.csv (with --live) from the directory given
as the only argument. Plots with matplotlib (Debian python3-matplotlib), Agg backend: each figure
as PNG (1024 x 640 px) and SVG (text kept as text), and plots/plots.json listing what each one
drew (title, axis labels and scales, tick labels, legend labels, size), which the tests read.
"""

import csv
import json
import math
import sys
import textwrap
from collections import defaultdict
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import FixedLocator, NullFormatter
except ImportError:
    sys.exit(3)  # disnode says matplotlib is missing and how to install it

AXES = ["dr_algorithm", "position_threshold_m", "orientation_threshold_deg",
        "rate_change_threshold_dps", "heartbeat_s", "fixed_rate_hz", "loss", "latency_ms",
        "jitter_ms", "duplicate", "reorder", "aoi_cell_m", "aoi_radius_m"]
NUMERIC_AXES = AXES[1:]
# send rules, where 0 switches the rule off
RULE_AXES = ["position_threshold_m", "orientation_threshold_deg", "rate_change_threshold_dps",
             "heartbeat_s", "fixed_rate_hz"]
NETWORK_AXES = ["loss", "latency_ms", "jitter_ms", "duplicate", "reorder"]
LOADS = ["pdus_per_s", "bytes_per_s", "peak_pdus_per_s", "peak_bytes_per_s", "held_fraction"]
ERRORS = ["rms_position_error_m", "max_position_error_m", "rms_orientation_error_deg",
          "max_orientation_error_deg"]
LANS_BIT_S = [("10 Mbit/s", 10e6), ("100 Mbit/s", 100e6)]
MAX_TABLE_ROWS = 300
MAX_LINES = 12
CHOSEN_TIMELINES = 4
WIDTH_IN, HEIGHT_IN, DPI = 12.8, 8.0, 80  # 1024 x 640 px
MARKERS = "osD^vP*Xph<>"
LEGEND_RIGHT_CHARS = 30  # longer labels go below the axes

plt.rcParams.update({"svg.fonttype": "none", "svg.hashsalt": "disnode", "font.size": 12})


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    """A cell's number; None for an empty cell (nothing measured)."""
    return float(text) if text != "" else None


def fmt(value):
    return f"{value:g}"


def setting(axis, value):
    """How a label names one setting: `loss 0.2`, `position_threshold_m off`, `FPW`."""
    if axis == "dr_algorithm":
        return value
    if (axis in RULE_AXES or axis == "aoi_cell_m") and value == 0:
        return f"{axis} off"
    return f"{axis} {fmt(value)}"


def describe(r, axes):
    return ", ".join(setting(a, r[a]) for a in axes)


class Report:
    def __init__(self, out, manifest, totals):
        self.out = out
        self.plots = out / "plots"
        self.name = manifest["name"]
        self.drawn = []
        self.varying = [a for a in AXES if len({r[a] for r in totals}) > 1]
        self.fixed = [a for a in AXES if a not in self.varying]
        self.first = totals[0] if totals else {}

    def title(self, what, held=()):
        """The scenario, what the plot shows, and every setting it holds fixed."""
        fixed = [setting(a, self.first[a]) for a in self.fixed if a != "dr_algorithm"]
        fixed += [f"{setting(a, self.first[a])} (its first value)" for a in held]
        text = f"{self.name}: {what}"
        if fixed:
            text += ". Held fixed: " + ", ".join(fixed)
        return "\n".join(textwrap.wrap(text, 120))

    def save(self, fig, ax, name, title, **extra):
        ax.set_title(title, fontsize=11, loc="left")
        # the legend outside the data: at the right, or below when its labels are long
        handles, labels = ax.get_legend_handles_labels()
        if labels and max(len(label) for label in labels) <= LEGEND_RIGHT_CHARS:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, borderaxespad=0)
        elif labels:
            columns = 1 if max(len(label) for label in labels) > 60 else (len(labels) + 3) // 4
            labels = ["\n".join(textwrap.wrap(label, 130)) for label in labels]
            ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.0, -0.09), fontsize=9,
                      borderaxespad=0, ncol=min(columns, 4))
        fig.tight_layout()
        png, svg = self.plots / f"{name}.png", self.plots / f"{name}.svg"
        fig.savefig(png, dpi=DPI, metadata={"Software": None})
        fig.savefig(svg, metadata={"Date": None, "Creator": None})
        self.drawn.append({
            "png": f"plots/{name}.png", "svg": f"plots/{name}.svg",
            "width_px": round(fig.get_figwidth() * DPI),
            "height_px": round(fig.get_figheight() * DPI),
            "title": title, "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
            "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
            "xticklabels": [t.get_text() for t in ax.get_xticklabels()],
            "legend": labels,
            "ylim": list(ax.get_ylim()), "xlim": list(ax.get_xlim()), **extra,
        })
        plt.close(fig)
        return f"plots/{name}.png"


def figure():
    return plt.subplots(figsize=(WIDTH_IN, HEIGHT_IN))


def spans_decades(values):
    positive = [v for v in values if v > 0]
    return len(positive) == len(values) and max(positive) >= 10 * min(positive)


def decade_ticks(ax, which, low, high, off=None):
    """A log axis labelled at every decade from low to high, with minor ticks; and `off` (the
    place of a rule switched off) labelled apart."""
    first, last = math.floor(math.log10(low)), math.ceil(math.log10(high))
    decades = [10.0 ** k for k in range(first, last + 1)]
    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    ticks = ([off] if off is not None else []) + decades
    axis.set_major_locator(FixedLocator(ticks))
    axis.set_ticklabels((["off"] if off is not None else []) + [fmt(d) for d in decades])
    # minor ticks at 2..9 times each decade, none on the side of `off`
    axis.set_minor_locator(FixedLocator([m * d for d in decades[:-1] for m in range(2, 10)]))
    axis.set_minor_formatter(NullFormatter())
    # a margin beyond the outer decades, so that no marker on them is cut
    lo = off / 10.0 ** 0.3 if off is not None else decades[0] / 10.0 ** 0.04
    (ax.set_xlim if which == "x" else ax.set_ylim)(lo, decades[-1] * 10.0 ** 0.04)


def y_scale(ax, values):
    """Log (labelled at every decade) where the values span a decade or more, else linear."""
    if spans_decades(values):
        decade_ticks(ax, "y", min(values), max(values))
    else:
        ax.ticklabel_format(axis="y", style="plain", useOffset=False)


def place_x(axis, values):
    """Where each x value is drawn, and the place of 0 when it is a rule switched off (a decade
    below the lowest decade, apart from the line) or None."""
    positive = [v for v in values if v > 0]
    if axis in RULE_AXES and positive and len(positive) < len(values):
        return 10.0 ** (math.floor(math.log10(min(positive))) - 0.6)
    return None


def merged_lines(lines):
    """Lines of identical points become one, labelled with every configuration it stands for."""
    merged = {}
    for label, points in lines:
        key = tuple((x, None if y is None else round(y, 12)) for x, y in points)
        if key in merged:
            merged[key][0].append(label)
        else:
            merged[key] = ([label], points)
    return [(" = ".join(labels), points) for labels, points in merged.values()]


def groups_by(rows, axes):
    groups = defaultdict(list)
    for r in rows:
        groups[tuple(r[a] for a in axes)].append(r)
    return dict(sorted(groups.items(), key=lambda kv: [str(v) for v in kv[0]]))


def line_groups(rep, rows, axis):
    """One line per combination of the other axes that vary; more than MAX_LINES of them and the
    axes but the algorithm are held at their first value (said in the title)."""
    others = [a for a in rep.varying if a != axis]
    held = []
    if len(groups_by(rows, others)) > MAX_LINES:
        held = [a for a in others if a != "dr_algorithm"]
        rows = [r for r in rows if all(r[a] == rep.first[a] for a in held)]
        others = [a for a in others if a not in held]
    return groups_by(rows, others), others, held


def axis_plot(rep, rows, axis, y, ylabel, what, name):
    groups, others, held = line_groups(rep, rows, axis)
    lines = []
    for key, group in groups.items():
        group = sorted(group, key=lambda r: r[axis])
        label = describe(group[0], others) or "every configuration"
        lines.append((label, [(r[axis], r[y]) for r in group if r[y] is not None]))
    lines = [(label, points) for label, points in merged_lines(lines) if points]
    if not lines:
        return None
    xs = sorted({x for _, points in lines for x, _ in points})
    off = place_x(axis, xs)
    fig, ax = figure()
    for k, (label, points) in enumerate(lines):
        marker = MARKERS[k % len(MARKERS)]
        size = 11 - 5 * k / max(1, len(lines) - 1)  # coinciding points stay visible
        on = [(x, v) for x, v in points if not (off is not None and x == 0)]
        color = f"C{k}" if len(lines) <= 10 else plt.cm.tab20(k % 20)
        drawn = ax.plot([x for x, _ in on], [v for _, v in on], marker=marker, ms=size,
                        mfc="none", mew=1.5, label=label, color=color)
        if off is not None and len(on) < len(points):  # the rule off, apart from the line
            ax.plot([off], [v for x, v in points if x == 0], marker=marker, ms=size, mfc="none",
                    mew=1.5, ls="none", color=drawn[0].get_color())
    positive = [x for x in xs if x > 0]
    if off is not None:
        decade_ticks(ax, "x", min(positive), max(positive), off)
        ax.axvline(off * 10.0 ** 0.3, color="0.6", ls=":", lw=1)
    elif spans_decades(xs) or (axis in RULE_AXES and positive and len(positive) == len(xs)):
        decade_ticks(ax, "x", min(xs), max(xs))
    y_scale(ax, [v for _, points in lines for _, v in points])
    ax.set_xlabel(axis)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    return rep.save(fig, ax, name, rep.title(f"{what} against {axis}", held))


def ranges(numbers):
    """Configuration numbers as runs: [1, 2, 3, 7] is "1-3, 7"."""
    runs = []
    for n in sorted(numbers):
        if runs and n == runs[-1][1] + 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    return ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in runs)


def non_dominated(rows, x, y):
    """Configurations no other one beats on both x and y (lower is better)."""
    front = []
    for r in rows:
        if not any((o[x] <= r[x] and o[y] <= r[y]) and (o[x] < r[x] or o[y] < r[y]) for o in rows):
            front.append(r)
    return front


def receivers_section(md, rep, out, totals, shown):
    """What each receiving node hears (receivers.csv), with a plot of every node's rate, and the
    busiest cells of each configuration with an area of interest (cells.csv)."""
    heard = defaultdict(list)
    for r in read_csv(out / "receivers.csv"):
        heard[int(r["config"])].append(r)
    md.append("## What each receiving node hears")
    md.append("")
    md.append("Each of the scenario's own aircraft is one receiving node (a crowd's aircraft only "
              "send). With an area of interest a node hears the PDUs sent to the groups it holds; "
              "without, every PDU; never its own. `fraction`: of every other aircraft's PDUs. "
              "Files: `receivers.csv`, `cells.csv`.")
    md.append("")
    md.append("| config | " + " | ".join(shown) + " | nodes | PDUs/s heard (mean) | max "
              "| bytes/s heard (mean) | max | fraction (mean) | groups held (mean) | max |")
    md.append("|" + "---|" * (len(shown) + 9))
    fig, ax = figure()
    for r in totals[:MAX_TABLE_ROWS]:
        nodes = heard[r["config"]]
        if not nodes:
            continue
        pdus = [float(n["received_pdus_per_s"]) for n in nodes]
        frames = [float(n["received_bytes_per_s"]) for n in nodes]
        fractions = [float(n["received_fraction"]) for n in nodes if n["received_fraction"]]
        groups = [float(n["groups_held_mean"]) for n in nodes]
        md.append(f"| {r['config']} | "
                  + " | ".join(fmt(r[a]) if a != "dr_algorithm" else r[a] for a in shown)
                  + f" | {len(nodes)} | {sum(pdus) / len(pdus):.4g} | {max(pdus):.4g} "
                  f"| {sum(frames) / len(frames):.4g} | {max(frames):.4g} "
                  f"| {sum(fractions) / len(fractions) if fractions else 0:.4g} "
                  f"| {sum(groups) / len(groups):.3g} "
                  f"| {max(int(n['groups_held_max']) for n in nodes)} |")
        ax.scatter([r["config"]] * len(pdus), pdus, s=12, alpha=0.4, color="C0")
        ax.plot([r["config"] - 0.3, r["config"] + 0.3], [sum(pdus) / len(pdus)] * 2, color="k")
    md.append("")
    ax.set_xlabel("configuration (see the table)")
    ax.set_ylabel("PDUs/s a node hears")
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=0)
    path = rep.save(fig, ax, "received", rep.title("PDUs per second each receiving node hears "
                                                   "(a dot a node, the line their mean)"))
    md += ["![PDUs per second each node hears](" + path + ")", ""]

    cells = defaultdict(list)
    for c in read_csv(out / "cells.csv"):
        cells[int(c["config"])].append(c)
    for r in [t for t in totals if cells[t["config"]]][:CHOSEN_TIMELINES]:
        busiest = sorted(cells[r["config"]], key=lambda c: -float(c["pdus_per_s"]))
        md.append(f"### Busiest cells of configuration {r['config']} "
                  f"({describe(r, rep.varying) or 'the only one'}; {len(busiest)} cells carried "
                  "traffic)")
        md.append("")
        md.append("| cell (north, east) | group | PDUs/s | bytes/s |")
        md.append("|---|---|---|---|")
        for c in busiest[:10]:
            md.append(f"| {c['cell_north']}, {c['cell_east']} | {c['group']} "
                      f"| {float(c['pdus_per_s']):.4g} | {float(c['bytes_per_s']):.4g} |")
        md.append("")


def main():
    out = Path(sys.argv[1])
    manifest = json.loads((out / "sweep.json").read_text())
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    for old in list(plots.glob("*.png")) + list(plots.glob("*.svg")):  # a previous run's
        old.unlink()
    duration = manifest["duration_s"]
    aircraft = manifest["aircraft"]

    rows = read_csv(out / "results.csv")
    for r in rows:
        for key in NUMERIC_AXES + LOADS + ERRORS:
            r[key] = number(r[key])
        r["config"] = int(r["config"])
        r["pdus"] = int(r["pdus"])
    totals = [r for r in rows if r["entity"] == "all"]
    per_aircraft = [r for r in rows if r["entity"] != "all"]
    for r in totals:
        r["pdus_per_s_per_aircraft"] = r["pdus_per_s"] / aircraft
        r["bytes_per_s_per_aircraft"] = r["bytes_per_s"] / aircraft
    measured = [r for r in totals if r["rms_position_error_m"] is not None]
    rep = Report(out, manifest, totals)

    md = [f"# Sweep of `{manifest['name']}`", ""]
    md.append(f"Scenario `{manifest['scenario']}`: {aircraft} aircraft, {duration:g} s at "
              f"{manifest['rate_hz']:g} Hz, {manifest['configurations']} configurations"
              + (", heartbeats staggered" if manifest.get("heartbeat_stagger") else "") + ". "
              "Errors are the receiver's dead-reckoned picture against the owner's truth, every "
              "frame it held the aircraft (`held` is that fraction of the frames); a "
              "configuration whose receiver held nothing has no error and is left out of the "
              "plots. Files: `results.csv`, `timeline.csv`.")
    md.append("")
    if rep.fixed:
        md.append("Held fixed: " + ", ".join(setting(a, rep.first[a]) for a in rep.fixed)
                  + ". Varying: " + (", ".join(rep.varying) or "nothing") + ".")
        md.append("")

    # plots against the send rules and the network, one line per combination of the rest
    figures = []
    for axis in ["position_threshold_m", "orientation_threshold_deg", "rate_change_threshold_dps",
                 "fixed_rate_hz", "heartbeat_s"]:
        if axis not in rep.varying:
            continue
        figures.append((f"PDUs per second per aircraft against {axis}",
                        axis_plot(rep, totals, axis, "pdus_per_s_per_aircraft",
                                  "PDUs/s per aircraft", "PDUs per second per aircraft",
                                  f"pdus_vs_{axis}")))
        figures.append((f"RMS position error against {axis}",
                        axis_plot(rep, measured, axis, "rms_position_error_m",
                                  "RMS position error (m)", "RMS position error",
                                  f"error_vs_{axis}")))
    for axis in NETWORK_AXES:
        if axis in rep.varying:
            figures.append((f"RMS position error against {axis}",
                            axis_plot(rep, measured, axis, "rms_position_error_m",
                                      "RMS position error (m)", "RMS position error",
                                      f"error_vs_{axis}")))

    # the trade-off, with the non-dominated configurations marked and numbered
    fig, ax = figure()
    series = [a for a in rep.varying if a not in RULE_AXES]
    if len(groups_by(measured, series)) > MAX_LINES:
        series = [a for a in series if a == "dr_algorithm"]
    for k, (key, group) in enumerate(groups_by(measured, series).items()):
        ax.scatter([r["pdus_per_s_per_aircraft"] for r in group],
                   [r["rms_position_error_m"] for r in group], s=60 - 3 * k,
                   marker=MARKERS[k % len(MARKERS)], facecolors="none",
                   edgecolors=f"C{k % 10}", label=describe(group[0], series) or "configurations")
    front = sorted(non_dominated(measured, "pdus_per_s_per_aircraft", "rms_position_error_m"),
                   key=lambda r: r["pdus_per_s_per_aircraft"])
    if front:
        ax.plot([r["pdus_per_s_per_aircraft"] for r in front],
                [r["rms_position_error_m"] for r in front], "k--", lw=1, label="non-dominated")
        # one note per point, naming every configuration there
        at = defaultdict(list)
        for r in front:
            at[(r["pdus_per_s_per_aircraft"], r["rms_position_error_m"])].append(r["config"])
        for point, configs in at.items():
            ax.annotate(ranges(configs), point, textcoords="offset points", xytext=(6, 6),
                        fontsize=9)
        xs = [r["pdus_per_s_per_aircraft"] for r in measured]
        ys = [r["rms_position_error_m"] for r in measured]
        if spans_decades(xs):
            decade_ticks(ax, "x", min(xs), max(xs))
        y_scale(ax, ys)
    ax.set_xlabel("PDUs/s per aircraft")
    ax.set_ylabel("RMS position error (m)")
    ax.grid(True, which="both", alpha=0.3)
    figures.append(("Trade-off: error against PDU rate (non-dominated configurations marked "
                    "with their numbers, see the table)",
                    rep.save(fig, ax, "tradeoff", rep.title("RMS position error against PDUs "
                                                            "per second per aircraft"),
                             non_dominated=[r["config"] for r in front])))

    # rate over time and intervals for chosen configurations: the cheapest, the dearest, and
    # the non-dominated ones between them
    ranked = sorted(totals, key=lambda r: r["pdus_per_s"])
    chosen = [ranked[0], ranked[-1]] + [r for r in front if r not in (ranked[0], ranked[-1])]
    chosen = sorted({r["config"]: r for r in chosen[:CHOSEN_TIMELINES]}.values(),
                    key=lambda r: r["config"])
    chosen_ids = {r["config"] for r in chosen}
    sends = defaultdict(list)  # (config, entity) -> times
    with open(out / "timeline.csv", newline="") as f:
        for e in csv.DictReader(f):
            c = int(e["config"])
            if c in chosen_ids:
                sends[(c, e["entity"])].append(float(e["t"]))
    bins = max(1, int(math.ceil(duration)))
    rates, histograms = [], []
    for r in chosen:
        label = f"config {r['config']}" + (f": {describe(r, rep.varying)}" if rep.varying else "")
        counts = [0] * bins
        intervals = []
        for (c, _), times in sends.items():
            if c != r["config"]:
                continue
            for t in times:
                counts[min(int(t), bins - 1)] += 1
            intervals += [b - a for a, b in zip(times, times[1:])]
        rates.append((label, [(k, n / aircraft) for k, n in enumerate(counts)]))
        histograms.append((label, [(round(v, 9), None) for v in sorted(intervals)]))
    fig, ax = figure()
    rates = merged_lines(rates)
    for k, (label, points) in enumerate(rates):
        ax.plot([x for x, _ in points], [y for _, y in points], label=label,
                lw=2.2 - 1.4 * k / max(1, len(rates) - 1), ls=["-", "--", "-.", ":"][k % 4],
                drawstyle="steps-post")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("PDUs/s per aircraft")
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=0)
    figures.append(("PDU rate over time (1 s bins) for chosen configurations",
                    rep.save(fig, ax, "rate_over_time",
                             rep.title("PDUs per second per aircraft over time, 1 s bins"),
                             configurations=[r["config"] for r in chosen])))

    # intervals: one set of bins for all, every bar inside the axes
    fig, ax = figure()
    histograms = [(label, [x for x, _ in points]) for label, points in merged_lines(histograms)]
    everything = [v for _, values in histograms for v in values]
    if everything:
        edges = np.histogram_bin_edges(everything, bins=60)
        if edges[0] == edges[-1]:
            edges = np.array([edges[0] - 0.5, edges[0] + 0.5])
        peak = 1
        for k, (label, values) in enumerate(histograms):
            if not values:
                continue
            counts, _, _ = ax.hist(values, bins=edges, histtype="step", label=label,
                                   lw=2.2 - 1.4 * k / max(1, len(histograms) - 1),
                                   ls=["-", "--", "-.", ":"][k % 4])
            peak = max(peak, max(counts))
        pad = 0.02 * (edges[-1] - edges[0])
        ax.set_xlim(edges[0] - pad, edges[-1] + pad)
        decade_ticks(ax, "y", 1, peak * 1.5)
        ax.set_ylim(0.5, 10.0 ** math.ceil(math.log10(peak * 1.5)))
    ax.set_xlabel("interval between PDUs of one aircraft (s)")
    ax.set_ylabel("count")
    ax.grid(True, alpha=0.3)
    figures.append(("Intervals between PDUs for chosen configurations",
                    rep.save(fig, ax, "intervals",
                             rep.title("intervals between PDUs of one aircraft"))))

    md.append("## Plots")
    md.append("")
    md.append("Each plot is also in plots/ as SVG. A line stands for one combination of the other "
              "settings that vary (its label names them; `=` joins configurations whose points "
              "coincide); where there would be more than "
              f"{MAX_LINES} lines, the settings but the algorithm are held at their first value, "
              "as the title says. A rule switched off (0) is drawn apart, at `off`.")
    md.append("")
    for title, path in figures:
        if path:
            md += [f"### {title}", "", f"![{title}]({path})", ""]

    # every configuration: load, error, and how many such aircraft fit a LAN
    def cell(value, form):
        return "—" if value is None else format(value, form)

    md.append("## Configurations")
    md.append("")
    shown = rep.varying or ["dr_algorithm"]
    md.append("| config | " + " | ".join(shown) + " | PDUs/s per aircraft | bytes/s per aircraft "
              "| peak PDUs/s (all aircraft) | held | RMS position error (m) | max (m) "
              "| RMS orientation error (deg) | max (deg) | "
              + " | ".join(f"aircraft in {name}" for name, _ in LANS_BIT_S) + " |")
    md.append("|" + "---|" * (len(shown) + 11))
    for r in totals[:MAX_TABLE_ROWS]:
        fits = [f"{int(bits / 8 / r['bytes_per_s_per_aircraft']):,}"
                if r["bytes_per_s_per_aircraft"] > 0 else "any" for _, bits in LANS_BIT_S]
        md.append(f"| {r['config']} | "
                  + " | ".join(fmt(r[a]) if a != "dr_algorithm" else r[a] for a in shown)
                  + f" | {r['pdus_per_s_per_aircraft']:.4g} | {r['bytes_per_s_per_aircraft']:.4g} "
                  f"| {r['peak_pdus_per_s']:g} | {r['held_fraction']:.4g} "
                  f"| {cell(r['rms_position_error_m'], '.4g')} "
                  f"| {cell(r['max_position_error_m'], '.4g')} "
                  f"| {cell(r['rms_orientation_error_deg'], '.4g')} "
                  f"| {cell(r['max_orientation_error_deg'], '.4g')} | "
                  + " | ".join(fits) + " |")
    if len(totals) > MAX_TABLE_ROWS:
        md.append(f"\n({len(totals) - MAX_TABLE_ROWS} more configurations in results.csv)")
    md.append("")

    # each aircraft of the cheapest and the dearest configuration
    md.append("## Aircraft of the cheapest and the dearest configuration")
    md.append("")
    md.append("| config | " + " | ".join(shown) + " | entity | marking | algorithm | PDUs | PDUs/s "
              "| held | RMS position error (m) | RMS orientation error (deg) |")
    md.append("|" + "---|" * (len(shown) + 9))
    extremes = [r for r in per_aircraft if r["config"] in (ranked[0]["config"], ranked[-1]["config"])]
    for r in extremes[:MAX_TABLE_ROWS]:
        md.append(f"| {r['config']} | "
                  + " | ".join(fmt(r[a]) if a != "dr_algorithm" else r[a] for a in shown)
                  + f" | {r['entity']} | {r['marking']} | {r['dr_algorithm']} "
                  f"| {r['pdus']} | {r['pdus_per_s']:.4g} | {r['held_fraction']:.4g} "
                  f"| {cell(r['rms_position_error_m'], '.4g')} "
                  f"| {cell(r['rms_orientation_error_deg'], '.4g')} |")
    if len(extremes) > MAX_TABLE_ROWS:
        md.append(f"\n({len(extremes) - MAX_TABLE_ROWS} more aircraft in results.csv)")
    md.append("")
    receivers_section(md, rep, out, totals, shown)

    # live runs beside the simulation
    if manifest.get("live_s") is not None:
        live = read_csv(out / "live.csv")
        md.append(f"## Live runs ({manifest['live_s']:g} s each, `disnode run` on loopback)")
        md.append("")
        md.append("| config | entity | marking | live PDUs | live PDUs/s | simulated PDUs "
                  "| simulated PDUs/s | live / simulated |")
        md.append("|---|---|---|---|---|---|---|---|")
        for r in live:
            md.append(f"| {r['config']} | {r['entity']} | {r['marking']} | {r['live_pdus']} "
                      f"| {float(r['live_pdus_per_s']):.4g} | {r['simulated_pdus']} "
                      f"| {float(r['simulated_pdus_per_s']):.4g} | {float(r['ratio']):.4f} |")
        md.append("")

    # under temporary names, renamed when whole
    drawn = plots / "plots.json.partial"
    drawn.write_text(json.dumps(rep.drawn, indent=1) + "\n")
    drawn.replace(plots / "plots.json")
    report = out / "report.md.partial"
    report.write_text("\n".join(md) + "\n")
    report.replace(out / "report.md")


if __name__ == "__main__":
    main()
