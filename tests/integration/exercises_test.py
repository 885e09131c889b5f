"""Two exercises on one group and port do not see each other: node_a.toml runs as exercise 2
(site 1), node_b.toml and node_c.toml as exercise 1 (sites 2 and 3), all on this test's group and
port, for 7 s. Exercise 1's two nodes must see each other (the control, its counter checked the
same way), nobody may see across the exercises, and each node's `foreign` counter must count the
other exercise's PDUs that reached it while it ran: at least those the others sent (their
events.csv) between its first frame and 0.1 s before its end, at most those sent from a second
before its start to 0.1 s after its end (the socket is read until it closes, a little after the
end time is taken).
"""

import harness
from harness import EXERCISES, entity_key

DURATION_S = 7.0  # past 5 s, when node_a's pitch doublet makes it send often
START_SLACK_S = 1.0  # the socket opens before the first frame, by at most this
END_MARGIN_S = 0.1  # PDUs sent this close to a node's end may be counted or not
EXERCISE = {"a": 2, "b": 1, "c": 1}  # exercise_id of node_a, node_b, node_c


def sent_between(nodes, start_s, end_s):
    """PDUs the nodes' events.csv say they sent in [start_s, end_s]."""
    return sum(1 for n in nodes for r in n.events()
               if r["kind"] == "sent" and start_s <= r["t"] <= end_s)


def check_counted(checks, name, counter, node, senders):
    """node's summary counter against what the senders sent while node listened."""
    s = node.summary()
    low = sent_between(senders, s["start_unix_s"], s["end_unix_s"] - END_MARGIN_S)
    high = sent_between(senders, s["start_unix_s"] - START_SLACK_S,
                        s["end_unix_s"] + END_MARGIN_S)
    checks.check(s["dropped"] == 0 and 0 < low <= s[counter] <= high,
                 f"{name}: '{counter}' counts the PDUs of the others it heard",
                 f"{s[counter]} in [{low}, {high}], dropped {s['dropped']}")


def body(checks):
    group, port = harness.own_network()
    harness.require_loopback_multicast(group, port)
    files = {n: harness.write_exercise(EXERCISES / f"node_{n}.toml", checks.work / f"{n}.toml",
                                       {"group": group, "port": port, "exercise_id": EXERCISE[n]})
             for n in "abc"}
    nodes = {n: checks.node(files[n], n, duration_s=DURATION_S) for n in "abc"}
    status = harness.wait_all(nodes.values(), timeout_s=DURATION_S + 20)
    checks.check(status == [0, 0, 0], "the three nodes exit 0", f"{status}")
    summaries = {n: node.summary() for n, node in nodes.items()}
    checks.check({n: s["exercise_id"] for n, s in summaries.items()} == EXERCISE,
                 "the nodes run the exercises given", f"{EXERCISE}")
    sites = {n: s["site"] for n, s in summaries.items()}

    for n, node in nodes.items():
        same = [m for m in nodes if m != n and EXERCISE[m] == EXERCISE[n]]
        other = [m for m in nodes if EXERCISE[m] != EXERCISE[n]]
        joined = {entity_key(r)[0] for r in node.events() if r["kind"] == "joined"}
        listed = {r["site"] for r in summaries[n]["remote"]}
        drawn = {entity_key(r)[0] for r in node.remote()}

        # the control: nodes of one exercise see each other
        if same:
            checks.check(joined == listed == drawn == {sites[m] for m in same},
                         f"{n} sees {same} of its exercise",
                         f"sites joined {sorted(joined)}, listed {sorted(listed)}, "
                         f"drawn {sorted(drawn)}")
            check_counted(checks, n, "pdus_received", node, [nodes[m] for m in same])
        else:
            checks.check(not joined and not listed and not drawn and
                         summaries[n]["pdus_received"] == 0,
                         f"{n}, alone in its exercise, receives and sees nothing",
                         f"sites joined {sorted(joined)}, listed {sorted(listed)}, "
                         f"drawn {sorted(drawn)}; pdus_received "
                         f"{summaries[n]['pdus_received']}")

        # nobody sees across, and 'foreign' counts the other exercise's PDUs
        crossed = (joined | listed | drawn) & {sites[m] for m in other}
        checks.check(not crossed, f"{n} sees nothing of the other exercise",
                     f"sites {sorted(crossed)} joined, listed or drawn" if crossed else "")
        check_counted(checks, n, "foreign", node, [nodes[m] for m in other])


if __name__ == "__main__":
    harness.run_test("exercises", __doc__, body)
