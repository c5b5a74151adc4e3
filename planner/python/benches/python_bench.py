"""Benchmarks of the Python package (BENCHMARKS.md):

1. `Hand.plan` on the egg from Python against the same Rust call's own time (measured inside the
   binding around `HandPlanner::plan_with`): the binding's overhead.
2. A sweep of egg finger layouts: serial against `strata.sweep.map` on a local Ray with two
   workers — results identical, the ratio of the wall times.
3. The degree-22 Lyndon BCH table from Ray class tasks against `strata bch` (byte-identical).

    python planner/python/benches/python_bench.py --layouts 200 --strata target/release/strata
"""

import argparse
import hashlib
import math
import pathlib
import statistics
import subprocess
import sys
import time

import strata

ROOT = pathlib.Path(__file__).resolve().parents[3]


def layout(template, tilt):
    text = template
    for i, az in enumerate([1, 3, 5, 7]):
        a = az * math.pi / 4
        text = text.replace(f"#RAY{i}#", f"ray = [{math.cos(a):.6f}, {math.sin(a):.6f}, {-tilt:.6f}]")
    try:
        plan = strata.Hand.from_toml(text, "layout.toml").plan()
    except strata.StrataError as e:
        return ("refused", str(e)[:60])
    return (len(plan.segments["durations"]), round(plan.mu_max, 12))


def template():
    import re

    text = (ROOT / "examples" / "specs" / "egg_hand.toml").read_text()
    n = iter(range(4))
    return re.sub(r"^ray = \[.*\]$", lambda _: f"#RAY{next(n)}#", text, flags=re.M)


def bench_plan(runs):
    hand = strata.Hand.from_spec(ROOT / "examples" / "specs" / "egg_hand.toml")
    outer, inner = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        p = hand.plan()
        outer.append(time.perf_counter() - t0)
        inner.append(p.seconds)
    o, i = statistics.median(outer), statistics.median(inner)
    print(f"Hand.plan (egg): Python {o * 1e3:.2f} ms, the Rust call inside {i * 1e3:.2f} ms, ratio {o / i:.3f} (medians of {runs})")


def bench_sweep(n):
    import ray
    import strata.sweep

    t = template()
    tilts = [0.4 * j / n for j in range(n)]
    t0 = time.perf_counter()
    serial = [layout(t, x) for x in tilts]
    ts = time.perf_counter() - t0
    here = str(pathlib.Path(__file__).parent)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": {"PYTHONPATH": here}})
    strata.sweep.map(lambda x: x, [0, 1])  # workers up before timing
    t0 = time.perf_counter()
    swept = strata.sweep.map(lambda x: layout(t, x), tilts)
    tr = time.perf_counter() - t0
    planned = sum(isinstance(r[0], int) for r in serial)
    print(f"sweep of {n} egg layouts ({planned} planned): serial {ts:.2f} s, Ray (2 workers) {tr:.2f} s, speed-up {ts / tr:.2f}x, identical: {swept == serial}")
    return ray


def bench_bch(cli, k):
    import strata.sweep

    t0 = time.perf_counter()
    table = strata.sweep.bch_table(2, k)
    tr = time.perf_counter() - t0
    t0 = time.perf_counter()
    ref = subprocess.run([cli, "bch", "-m", "2", "-k", str(k), "--basis", "lyndon"], check=True, capture_output=True, text=True).stdout
    tc = time.perf_counter() - t0
    same = table == ref
    h = hashlib.md5(table.encode()).hexdigest()
    print(f"BCH degree {k} Lyndon from Ray class tasks: {tr:.2f} s, strata bch {tc:.2f} s, byte-identical: {same} (md5 {h}, {len(table)} bytes)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--layouts", type=int, default=200)
    ap.add_argument("--degree", type=int, default=22)
    ap.add_argument("--strata", default=str(ROOT / "target" / "release" / "strata"))
    a = ap.parse_args()
    bench_plan(a.runs)
    bench_sweep(a.layouts)
    bench_bch(a.strata, a.degree)


if __name__ == "__main__":
    sys.exit(main())
