"""scripts/bench --compare: each benchmark that has a baseline, run by turns with it.

A loaded or shared machine makes absolute times meaningless, but a ratio of two benchmarks run
one right after the other holds. For each pair (benchmark, baseline) this runs the benchmark,
then its baseline, then the benchmark again ... (ROUNDS turns each, every turn its own process
with --benchmark_filter, so that neither always runs on a warmer cache), and prints the time per
item of each and the median, lowest and highest of the ratios turn by turn, with the CPU and the
kernel clone each executable runs (the loader's pick in bench_dynamics; bench_dynamics_x86-64-v3
has the AVX2 clone forced, and runs where the CPU has AVX2).

Usage: scripts/bench --compare [--rounds N] [--min-time SECONDS]
"""

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

BIN = Path(__file__).resolve().parents[1] / "build" / "bin"

# (executable, benchmark, baseline): pairs where the baseline does the same work another way
PAIRS = [
    ("bench_dynamics", "BM_AircraftStep/1", "BM_PlainCStep/1"),
    ("bench_dynamics", "BM_AircraftStep/1000", "BM_PlainCStep/1000"),
    ("bench_dynamics_x86-64-v3", "BM_AircraftStep/1", "BM_PlainCStep/1"),
    ("bench_dynamics_x86-64-v3", "BM_AircraftStep/1000", "BM_PlainCStep/1000"),
]


def cpu_flags():
    """The CPU's model name and whether it has AVX2 and AVX-512F (Linux /proc/cpuinfo)."""
    model, flags = "unknown CPU", set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() in ("flags", "Features"):
                flags = set(value.split())
    except OSError:
        pass
    return model, flags


def run_one(executable, name, min_time):
    """ns per item of one benchmark (items_per_second), and the executable's kernel clone."""
    out = subprocess.run(
        [str(BIN / executable), f"--benchmark_filter=^{name}$", "--benchmark_format=json",
         f"--benchmark_min_time={min_time}"],
        check=True, capture_output=True, text=True).stdout
    report = json.loads(out)
    runs = [b for b in report["benchmarks"] if b.get("run_type") == "iteration"]
    if len(runs) != 1:
        sys.exit(f"{executable}: {name} matched {len(runs)} benchmarks")
    return 1e9 / runs[0]["items_per_second"], report["context"].get("kernel_isa", "?")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5, help="turns of each benchmark")
    parser.add_argument("--min-time", type=float, default=0.3, help="seconds per turn")
    args = parser.parse_args()

    model, flags = cpu_flags()
    print(f"CPU: {model}; avx2 {'yes' if 'avx2' in flags else 'no'}, "
          f"avx512f {'yes' if 'avx512f' in flags else 'no'}")
    print(f"{args.rounds} turns of {args.min_time} s each, by turns with the baseline")
    print(f"{'executable':26} {'kernel':20} {'benchmark':22} {'ns/item':>8} "
          f"{'baseline':20} {'ns/item':>8} {'ratio':>6} {'(lowest-highest)':>16}")
    for executable, name, baseline in PAIRS:
        if not (BIN / executable).exists():
            continue
        if executable.endswith("x86-64-v3") and "avx2" not in flags:
            continue
        times, base_times, isa = [], [], "?"
        for _ in range(args.rounds):
            t, isa = run_one(executable, name, args.min_time)
            b, _ = run_one(executable, baseline, args.min_time)
            times.append(t)
            base_times.append(b)
        ratios = [t / b for t, b in zip(times, base_times)]
        print(f"{executable:26} {isa:20} {name:22} {statistics.median(times):8.1f} "
              f"{baseline:20} {statistics.median(base_times):8.1f} "
              f"{statistics.median(ratios):6.3f} ({min(ratios):.3f}-{max(ratios):.3f})")


if __name__ == "__main__":
    main()
