"""Two routed subnets: a workstation on each, a router between them running pimd (PIM-SM, the
Debian package) with itself as the rendezvous point, and the exercise's TTL 2 so that its PDUs
cross the router once. Each workstation must see the other's aircraft.

    subnet A 198.18.0.0/25                      subnet B 198.18.0.128/25
    P-a (eth0 198.18.0.2) --- ra 198.18.0.1 [P-rt: pimd] rb 198.18.0.129 --- P-b (eth0 198.18.0.130)

The kernel must route IPv4 multicast (CONFIG_IP_MROUTE). Where it cannot (MRT_INIT on a raw
IGMP socket fails: ENOPROTOOPT, and pimd exits with "Cannot enable multicast routing in kernel:
Protocol not available"), the test says so and is skipped (77); also when not root. Everything
it makes is removed when it ends, on failure too.
"""

import argparse
import errno
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import harness

MRT_INIT = 200  # linux/mroute.h
GROUP = "239.1.2.3"
PORT = 3000
PIMD_CONF = """\
# the two subnets, and this router the rendezvous point of every group
phyint ra enable
phyint rb enable
rp-address 198.18.0.1 224.0.0.0/4
"""


def sh(namespace, command, check=True):
    return subprocess.run(["ip", "netns", "exec", namespace, "sh", "-c", command], check=check,
                          capture_output=True, text=True)


def kernel_routes_multicast():
    """None if the kernel of this network namespace can route IPv4 multicast, else why not."""
    try:
        probe = socket.socket(socket.AF_INET, socket.SOCK_RAW, socket.IPPROTO_IGMP)
    except PermissionError:
        return "a raw IGMP socket needs root"
    try:
        probe.setsockopt(socket.IPPROTO_IP, MRT_INIT, 1)
    except OSError as e:
        if e.errno in (errno.ENOPROTOOPT, errno.EOPNOTSUPP):
            return ("this kernel has no IPv4 multicast routing (CONFIG_IP_MROUTE): MRT_INIT "
                    f"fails with {os.strerror(e.errno)}")
        if e.errno == errno.EADDRINUSE:
            return None  # another multicast router holds it: the kernel can
        raise
    finally:
        probe.close()
    return None


class RoutedLan:
    """The two subnets and the router; a context manager that removes them all."""

    def __init__(self, prefix):
        self.prefix = prefix
        self.a, self.b, self.router = f"{prefix}-a", f"{prefix}-b", f"{prefix}-rt"

    def __enter__(self):
        self.close()
        for ns in (self.a, self.b, self.router):
            subprocess.run(["ip", "netns", "add", ns], check=True)
            sh(ns, "ip link set lo up")
        for host, port, address, gateway in ((self.a, "ra", "198.18.0.2/25", "198.18.0.1"),
                                             (self.b, "rb", "198.18.0.130/25", "198.18.0.129")):
            subprocess.run(["ip", "link", "add", "eth0", "netns", host, "type", "veth", "peer",
                            "name", port, "netns", self.router], check=True)
            sh(host, f"ip addr add {address} dev eth0 && ip link set eth0 up && "
                     f"ip route add default via {gateway}")
        sh(self.router, "ip addr add 198.18.0.1/25 dev ra && ip link set ra up && "
                        "ip addr add 198.18.0.129/25 dev rb && ip link set rb up && "
                        "sysctl -qw net.ipv4.ip_forward=1")
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        for ns in (self.a, self.b, self.router):
            subprocess.run(["ip", "netns", "delete", ns], capture_output=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--disnode", required=True)
    parser.add_argument("--keep", action="store_true")
    args = parser.parse_args()
    if os.geteuid() != 0:
        harness.skip("network namespaces need root")
    why_not = kernel_routes_multicast()
    if why_not:
        harness.skip(why_not)
    if shutil.which("pimd") is None:
        harness.skip("no pimd (scripts/setup installs it)")
    checks = harness.Checks("routed", args.disnode)
    prefix = f"dn{os.getpid()}-rt"
    pimd = None
    try:
        with RoutedLan(prefix) as lan:
            conf = checks.work / "pimd.conf"
            conf.write_text(PIMD_CONF)
            pimd = subprocess.Popen(["ip", "netns", "exec", lan.router, "pimd", "-f", "-c",
                                     str(conf), "-s", "info"],
                                    stdout=open(checks.work / "pimd.txt", "wb"),
                                    stderr=subprocess.STDOUT)
            time.sleep(3)  # its interfaces up and the RP known
            checks.check(pimd.poll() is None, "pimd runs on the router",
                         (checks.work / "pimd.txt").read_text(errors="replace")[-300:])
            nodes = []
            for k, (host, address) in enumerate(((lan.a, "198.18.0.2"),
                                                 (lan.b, "198.18.0.130")), start=1):
                exercise = harness.write_exercise(
                    harness.EXERCISES / f"node_{'ab'[k - 1]}.toml", checks.work / f"{host}.toml",
                    {"group": GROUP, "port": PORT, "interface": address, "ttl": 2})
                nodes.append(checks.node(exercise, f"host{k}", duration_s=25, site=k,
                                         wrap=lambda argv, h=host: ["ip", "netns", "exec", h,
                                                                    *argv]))
            status = harness.wait_all(nodes, timeout_s=60)
            for n, rc in zip(nodes, status):
                checks.check(rc == 0, f"{n.folder.name}: exits 0", f"exit {rc}")
            heard = [{r["site"] for r in n.summary()["remote"] if r["pdus"] > 0} for n in nodes]
            checks.check(heard == [{2}, {1}],
                         "each subnet's workstation sees the other's aircraft across the router",
                         str(heard))
    except Exception:
        import traceback
        traceback.print_exc()
        checks.check(False, "the test ran to its end without an exception")
    finally:
        checks.stop_nodes()
        if pimd is not None:
            pimd.terminate()
            pimd.wait(timeout=10)
    left = [ns for ns in subprocess.run(["ip", "netns", "list"], capture_output=True,
                                        text=True).stdout.split() if ns.startswith(prefix)]
    checks.check(not left, "every namespace the test made is gone", str(left))
    sys.exit(checks.finish(args.keep))


if __name__ == "__main__":
    main()
