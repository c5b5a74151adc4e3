"""The closed loop under perturbations: seeded trials of a hand's task in MuJoCo
(examples/replay/closed_loop.py), each perturbation against the nominal one, and a table of
success rates. Every trial also places the object off its planned position at the start (seeded:
0.3 % of its size, normal; in the keyframe too, for a hand of finger chains), so the seeds differ.

    python examples/replay/perturb.py SPEC --trials 50 --json out/perturb.json

prints the table in Markdown; `--json` keeps it with every trial (after every trial, so a run
stopped early keeps what it did).

Perturbations: `nominal`; `friction` (every contact's μ × 0.6) and `friction0.8` (× 0.8);
`mass+50%` and `mass-50%` (the object's mass and inertia scaled, the plan's load unchanged);
`push` (a force of 20 % of the squeeze on the object for 0.1 s at a random time in the first
5 s, in a random direction); `noise` (the measured pose seen with 0.2° and 0.2 % of the size of
normal noise every cycle); `friction&mass+50%` (both at once). Success: every subsegment
reached, the object not dropped, within `--tolerance` degrees (default 1) at each subsegment
end (a refused re-plan leaves the current plan running; each trial counts them). The loop
estimates the unplanned weight (`--load-gain`, closed_loop.py's `LoadEstimate`); the table
gives the median of the mass it ends with.
"""

import argparse
import json
import multiprocessing
import os
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import closed_loop  # noqa: E402

PERTURBATIONS = ["nominal", "friction", "friction0.8", "mass+50%", "mass-50%", "push", "noise",
                 "friction&mass+50%"]


# the pose noise of `noise`: degrees, and a fraction of the object's size (normal, every cycle)
NOISE_DEG, NOISE = 0.2, 0.002


def small_rotation(rng, sigma_deg):
    v = rng.normal(size=3) * np.radians(sigma_deg)
    a = np.linalg.norm(v)
    if a == 0:
        return np.eye(3)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]]) / a
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k


def trial(args):
    spec, kind, seed, squeeze, tolerance, load_gain = args
    rng = np.random.default_rng(seed)
    state = {}

    def edit(m):
        size = closed_loop.object_size(m)
        state["size"] = size
        body = m.body("object").id
        # the start placed off the plan: the object's free joint, seeded — in the keyframe too,
        # where finger chains start from one (it, not qpos0, is what the loop resets to)
        adr = m.jnt_qposadr[m.joint("object").id]
        off = rng.normal(size=3) * 0.003 * size
        m.qpos0[adr:adr + 3] += off
        if m.nkey:
            m.key_qpos[0, adr:adr + 3] += off
        if kind in ("friction", "friction&mass+50%"):
            m.geom_friction[:, 0] *= 0.6
        if kind == "friction0.8":
            m.geom_friction[:, 0] *= 0.8
        if kind in ("mass+50%", "mass-50%", "friction&mass+50%"):
            f = 0.5 if kind == "mass-50%" else 1.5
            m.body_mass[body] *= f
            m.body_inertia[body] *= f
        state["push_at"] = rng.uniform(1.0, 5.0)
        state["push"] = rng.normal(size=3)
        state["push"] *= 0.2 * squeeze / np.linalg.norm(state["push"])
        state["model"] = m

    def disturb(m, d):
        if kind == "push":
            body = m.body("object").id
            on = state["push_at"] <= d.time < state["push_at"] + 0.1
            d.xfrc_applied[body, :3] = state["push"] if on else 0.0

    def measure(r, p):
        if kind == "noise":
            size = state["size"]
            return small_rotation(rng, NOISE_DEG) @ r, p + rng.normal(size=3) * NOISE * size
        return r, p

    out = tempfile.mkdtemp(prefix=f"strata_perturb_{kind}_{seed}_")
    notes = []  # refused re-plans (the loop goes on with the current plan) and a drop
    masses = []  # the unplanned mass estimated at every subsegment end (kg)
    try:
        errors = closed_loop.closed_loop(spec, out, edit=edit, measure=measure, disturb=disturb,
                                         progress=lambda s, e: notes.append(e) if isinstance(e, str) else None,
                                         load_gain=load_gain, estimate=masses.append)
    except Exception as e:  # the plan itself refused
        return {"kind": kind, "seed": seed, "ok": False, "why": str(e)[:120]}
    finally:
        shutil.rmtree(out, ignore_errors=True)
    dropped = "dropped" in notes
    refused = sum(1 for n in notes if n != "dropped")
    ok = bool(errors) and not dropped and all(e <= tolerance for e in errors)
    return {"kind": kind, "seed": seed, "ok": ok, "max_error_deg": max(errors, default=float("nan")),
            "errors": errors, "dropped": dropped, "replans_refused": refused,
            "estimated_mass_g": 1000 * masses[-1] if masses else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec")
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--squeeze", type=float, help="the squeeze that sets the push (default: the spec's)")
    ap.add_argument("--tolerance", type=float, default=1.0)
    ap.add_argument("--processes", type=int, default=os.cpu_count())
    ap.add_argument("--only", nargs="*", default=PERTURBATIONS)
    ap.add_argument("--load-gain", type=float, default=8.0,
                    help="closed_loop.py's unplanned-weight estimate, 1/s (default 8; 0: none)")
    ap.add_argument("--json")
    a = ap.parse_args()
    if a.squeeze is None:
        a.squeeze = spec_squeeze(a.spec)
    # seed by seed, every perturbation at each: a run stopped early has as many trials of each
    jobs = [(a.spec, k, s, a.squeeze, a.tolerance, a.load_gain) for s in range(a.trials) for k in a.only]
    results = []
    with multiprocessing.Pool(a.processes) as pool:  # the trials in job order, counted as they end
        for r in pool.imap(trial, jobs, chunksize=1):
            results.append(r)
            print(f"\r{len(results)}/{len(jobs)} trials ({r['kind']} {r['seed']}: {'ok' if r['ok'] else 'failed'})",
                  end="", file=sys.stderr, flush=True)
            if a.json:  # the trials so far, kept as they end
                write_json(a.json, tabulate(a.only, results), results)
    print(file=sys.stderr)
    table = tabulate(a.only, results)
    print(markdown(table))
    if a.json:
        write_json(a.json, table, results)


def spec_squeeze(spec):
    """The spec's `[contact] squeeze` (the spec layer's default 1 where it gives none)."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        sys.exit("perturb.py: give --squeeze (reading it from the spec needs Python 3.11's tomllib)")
    with open(spec, "rb") as f:
        squeeze = tomllib.load(f).get("contact", {}).get("squeeze", 1.0)
    if not isinstance(squeeze, (int, float)) or not squeeze > 0:
        sys.exit(f"perturb.py: {spec}: [contact] squeeze is {squeeze!r}; give --squeeze")
    return float(squeeze)


def write_json(path, table, results):
    with open(path, "w") as f:
        json.dump({"table": table, "trials": results}, f)


def markdown(table):
    """The table as Markdown, a row per perturbation (BENCHMARKS.md's form)."""
    def deg(v):
        return "—" if v is None else f"{v:.2f}°"

    rows = ["| perturbation | trials | success | dropped | re-plans refused | median / worst largest error "
            "at a subsegment end | median estimated unplanned mass |", "|---|---|---|---|---|---|---|"]
    for k, t in table.items():
        est = "—" if t["median_estimated_mass_g"] is None else f"{t['median_estimated_mass_g']:.1f} g"
        rows.append(f"| {k} | {t['trials']} | {100 * t['success']:.0f} % | {t['dropped']} | {t['replans_refused']} | "
                    f"{deg(t['median_max_error_deg'])} / {deg(t['worst_max_error_deg'])} | {est} |")
    return "\n".join(rows)


def tabulate(kinds, results):
    """Per perturbation: trials, success rate, refusals, drops and the errors' median and worst."""
    table = {}
    for k in kinds:
        rs = [r for r in results if r["kind"] == k]
        if not rs:
            continue
        errs = [r["max_error_deg"] for r in rs if "max_error_deg" in r and r["errors"]]
        est = [r["estimated_mass_g"] for r in rs if r.get("estimated_mass_g") is not None]
        table[k] = {
            "trials": len(rs),
            "success": sum(r["ok"] for r in rs) / len(rs),
            "refused": sum("why" in r for r in rs),
            "dropped": sum(r.get("dropped", False) for r in rs),
            "replans_refused": sum(r.get("replans_refused", 0) for r in rs),
            "median_max_error_deg": float(np.median(errs)) if errs else None,
            "worst_max_error_deg": max(errs) if errs else None,
            "median_estimated_mass_g": float(np.median(est)) if est else None,
        }
    return table


if __name__ == "__main__":
    main()
