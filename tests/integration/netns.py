"""Workstations on a LAN of their own: network namespaces joined by a bridge, for the tests and
for scripts/lan. Standard library plus `ip` and `tc` from iproute2; needs root.

A LAN with prefix P and n hosts is
  P-lan           a namespace holding the bridge br0 (the switch), with no address; with
                  snooping, an IGMP-snooping switch and its own querier, as an office switch is,
                  forwarding a group only to the ports whose hosts joined it;
  P-ws1 ... P-wsn one namespace per host: lo up, and eth0, one end of a veth pair whose other
                  end (wsK) is a port of br0, with the address 198.18.0.K/24.
198.18.0.0/15 is the benchmarking range (RFC 2544): nothing of it exists outside these
namespaces, and nothing in them has a route anywhere else. Everything is removed when the Lan
is closed, on failure and on SIGINT/SIGTERM/SIGHUP too; a LAN left behind by a killed run (same
prefix) is removed before a new one is made.
"""

import atexit
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

SUBNET = "198.18.0"
PREFIX_LENGTH = 24


class LanUnavailable(Exception):
    """Namespaces cannot be made here (not root, no iproute2, no permission)."""


def _ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def namespaces():
    """Names of the network namespaces that exist now."""
    out = _ip("netns", "list", check=False).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def remove_namespaces(prefix):
    """Removes every namespace P-lan and P-ws* (their veths and bridge go with them)."""
    for name in namespaces():
        if name == f"{prefix}-lan" or name.startswith(f"{prefix}-ws"):
            _ip("netns", "delete", name, check=False)


def _on_signal(number, _frame):
    # turn SIGTERM and SIGHUP into an exit, so that `finally` and atexit clean up
    raise SystemExit(128 + number)


class Lan:
    """A bridge and `hosts` workstations; use as a context manager."""

    def __init__(self, prefix, hosts, snooping=False):
        self.prefix = prefix
        self.hosts = hosts
        self.snooping = snooping
        self.made = False

    # --- names and addresses ----------------------------------------------------------------

    def host(self, k):
        """The namespace of host k (1-based)."""
        return f"{self.prefix}-ws{k}"

    @property
    def switch(self):
        return f"{self.prefix}-lan"

    @staticmethod
    def address(k):
        return f"{SUBNET}.{k}"

    def on(self, k, argv):
        """argv run on host k."""
        return ["ip", "netns", "exec", self.host(k), *argv]

    def on_switch(self, argv):
        return ["ip", "netns", "exec", self.switch, *argv]

    # --- making and removing ----------------------------------------------------------------

    def __enter__(self):
        if os.geteuid() != 0:
            raise LanUnavailable("network namespaces need root")
        if shutil.which("ip") is None:
            raise LanUnavailable("no `ip` (iproute2) on PATH")
        for number in (signal.SIGTERM, signal.SIGHUP):
            signal.signal(number, _on_signal)
        atexit.register(self.close)
        remove_namespaces(self.prefix)
        try:
            self._make()
        except subprocess.CalledProcessError as e:
            self.close()
            raise LanUnavailable(f"cannot make namespaces: {' '.join(e.cmd)}: "
                                 f"{e.stderr.strip()}") from e
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _make(self):
        self.made = True
        _ip("netns", "add", self.switch)
        self._sh(self.switch, "ip link set lo up")
        if not self.snooping:
            self._sh(self.switch, "ip link add br0 type bridge && ip link set br0 up")
        else:
            # snooping with intervals in centiseconds short enough for a test (a query every 2
            # s, answered within 1 s); the querier only once they are set: a querier started
            # with the defaults floods every group for about 10 s
            self._sh(self.switch, "ip link add br0 type bridge mcast_snooping 1 mcast_querier 0 "
                                  "mcast_query_interval 200 mcast_query_response_interval 100 "
                                  "mcast_startup_query_interval 50 && ip link set br0 up")
        for k in range(1, self.hosts + 1):
            self.add_host(k)
        if self.snooping:
            self._sh(self.switch, "ip link set br0 type bridge mcast_querier 1")

    def add_host(self, k):
        """Makes host k and plugs it into the bridge."""
        ns = self.host(k)
        _ip("netns", "add", ns)
        _ip("link", "add", "eth0", "netns", ns, "type", "veth", "peer", "name", f"ws{k}",
            "netns", self.switch)
        self._sh(self.switch, f"ip link set ws{k} master br0 && ip link set ws{k} up")
        if self.snooping:
            # a group no host on the port joined is not flooded there either
            self._sh(self.switch, f"bridge link set dev ws{k} mcast_flood off")
        self._sh(ns, f"ip link set lo up && ip addr add {self.address(k)}/{PREFIX_LENGTH} "
                     f"dev eth0 && ip link set eth0 up")

    def close(self):
        """Removes everything this LAN made (idempotent)."""
        if self.made:
            remove_namespaces(self.prefix)
            self.made = False

    # --- trouble on the wire ----------------------------------------------------------------

    def set_link(self, k, up):
        """Plugs host k's cable in or out (its port on the switch)."""
        self._sh(self.switch, f"ip link set ws{k} {'up' if up else 'down'}")

    def limit_egress(self, k, rate, burst="1600", latency="10s"):
        """A token bucket on host k's eth0: what it sends leaves at `rate` (tc units)."""
        self._sh(self.host(k), f"tc qdisc replace dev eth0 root tbf rate {rate} burst {burst} "
                               f"latency {latency}")

    def tc_stats(self, k):
        """`tc -s qdisc show dev eth0` on host k."""
        return subprocess.run(self.on(k, ["tc", "-s", "qdisc", "show", "dev", "eth0"]),
                              capture_output=True, text=True).stdout

    def _sh(self, ns, command):
        subprocess.run(["ip", "netns", "exec", ns, "sh", "-c", command], check=True,
                       capture_output=True, text=True)


def require_lan(prefix, hosts, skip, snooping=False):
    """A Lan made and entered, or skip(reason) when namespaces cannot be made here."""
    lan = Lan(prefix, hosts, snooping)
    try:
        return lan.__enter__()
    except LanUnavailable as e:
        skip(str(e))


if __name__ == "__main__":
    # `python3 netns.py clean PREFIX`: removes a LAN left behind
    if len(sys.argv) == 3 and sys.argv[1] == "clean":
        remove_namespaces(sys.argv[2])
    else:
        print(__doc__.strip(), file=sys.stderr)
        sys.exit(2)
