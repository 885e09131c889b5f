"""`disnode sweep` against a live crowd: what the sweep predicts a receiving node hears with an
area of interest is what a live node hears. A scenario of one listening A-4 in a level turn at
the origin and a [sweep.crowd] of 2,000 scripted aircraft over 200 km x 200 km is swept with and
without cells (10 km cells, 20 km of interest, the groups a /25 of this test's own, so that cells
share groups) for 12 s at 2 Hz. Then the same runs live on loopback: `disnode run` flies the
listener, `disnode crowd` the same crowd (its seed, count and area) at 2 Hz. The PDUs per second
the live listener received of the crowd's first 12 s (its events.csv) must be within 10 % of the
sweep's prediction, with and without cells, and the prediction with cells must be a small
fraction of that without.
"""

import subprocess
import time

import harness

CROWD_S = 12
COUNT, AREA_KM, SEED = 2000, 200, 3


def body(checks):
    group, _ = harness.own_network()
    harness.require_loopback_multicast(group, harness.NET.port(0))
    prefix = group.rsplit(".", 1)[0]

    def scenario(tag, port, cells):
        path = checks.work / f"scenario-{tag}.toml"
        area = (f"\n[network.area_of_interest]\ncell_m = 10000.0\nradius_m = 20000.0\n"
                f"margin_m = 2000.0\ngroups = \"{prefix}.128/25\"\n" if cells else "")
        path.write_text(
            f"[exercise]\naircraft_files = [\"{harness.REPO / 'config/aircraft/a4.dat'}\"]\n\n"
            f"[network]\ngroup = \"{group}\"\nport = {port}\ninterface = \"127.0.0.1\"\n"
            f"ttl = 0\nentity_limit = 5000\n{area}\n"
            "[[aircraft]]\nid = 1\ntype = 4\nstatus = 1\nposition_ned_m = [0.0, 0.0, -3000.0]\n"
            "airspeed_mps = 200.0\nbank_deg = 20.0\nmarking = \"LISTENER\"\n\n"
            f"[sweep]\nduration_s = {CROWD_S}\nrate_hz = 2\n\n"
            f"[sweep.crowd]\ncount = {COUNT}\narea_km = {AREA_KM}\nseed = {SEED}\n")
        return path

    # the two variants, each on a port of its own so that both run live at once
    variants = {"one group": scenario("one-group", harness.NET.port(0), False),
                "cells": scenario("cells", harness.NET.port(1), True)}
    predicted = {}
    for name, path in variants.items():
        out = checks.work / f"sweep-{path.stem}"
        done = subprocess.run([checks.disnode, "sweep", str(path), "--out", str(out), "--quiet"],
                              capture_output=True, text=True, timeout=120)
        checks.check(done.returncode == 0, f"{name}: the sweep exits 0", done.stderr[-300:])
        if done.returncode != 0:
            return
        rows = harness.read_csv(out / "receivers.csv", numeric=["received_pdus_per_s"])
        checks.check(len(rows) == 1 and rows[0]["marking"] == "LISTENER",
                     f"{name}: receivers.csv has the listener, and only it", str(rows))
        predicted[name] = rows[0]["received_pdus_per_s"]
    checks.check(predicted["cells"] < 0.2 * predicted["one group"],
                 "cells of interest: the listener hears under a fifth of everything",
                 f"{predicted['cells']:.1f} of {predicted['one group']:.1f} PDUs/s")

    # live: the listeners first, so that they hold their groups before the crowds' first PDUs;
    # each crowd a second longer than the sweep: its last PDUs (each aircraft's deactivation, on
    # the way out) come after the frames compared
    listeners = {name: checks.node(path, f"listener-{path.stem}", duration_s=CROWD_S + 4)
                 for name, path in variants.items()}
    time.sleep(1.5)
    crowds = {name: checks.node(path, f"crowd-{path.stem}", duration_s=CROWD_S + 1,
                                command="crowd",
                                extra=["--count", str(COUNT), "--area", str(AREA_KM), "--seed",
                                       str(SEED), "--rate", "2", "--application", "2"])
              for name, path in variants.items()}
    status = harness.wait_all(list(crowds.values()) + list(listeners.values()), timeout_s=60)
    checks.check(status == [0] * 4, "the crowds and the listeners exit 0", str(status))
    for name in variants:
        listener, crowd = listeners[name], crowds[name]
        crowd_summary = crowd.summary()
        if crowd_summary is None:
            checks.check(False, f"{name}: the crowd wrote summary.json")
            continue
        # what the listener received of the crowd's frames 0 to CROWD_S (the sweep's), its first
        # PDUs at t0; each row's time is the listener's last frame's, at most a frame early
        sent = [e["t"] for e in harness.read_csv(crowd.log / "events.csv", numeric=["t"])
                if e["kind"] == "sent"]
        t0 = min(sent) if sent else 0.0
        received = [e for e in harness.read_csv(listener.log / "events.csv", numeric=["t"])
                    if e["kind"] == "received" and t0 - 0.1 <= e["t"] < t0 + CROWD_S + 0.25]
        heard = len(received) / CROWD_S
        agree = (f"{name}: the live listener heard within 10 % of the sweep's "
                 f"{predicted[name]:.1f} PDUs/s")
        skipped = crowd_summary["frames_skipped"]
        if skipped:
            # a crowd held up skips frames and the sends judged in them
            print(f"note {agree}: not judged, the crowd skipped {skipped} frames on a busy "
                  f"machine ({heard:.1f} PDUs/s live)", flush=True)
        else:
            checks.check(abs(heard / predicted[name] - 1) <= 0.10, agree,
                         f"{heard:.1f} PDUs/s live")


if __name__ == "__main__":
    harness.run_test("sweep_crowd", __doc__, body)
