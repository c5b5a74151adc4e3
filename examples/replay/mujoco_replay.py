#!/usr/bin/env python3
"""Replay a strata hand plan in MuJoCo, open loop, and measure how well the object follows it.

    pip install mujoco            # (matplotlib too, for --plot)
    cargo run --release -p strata-examples --bin egg          # writes out/egg/mujoco
    python3 examples/replay/mujoco_replay.py out/egg/mujoco [--gravity G] [--plot FILE] [--json FILE]

DIR holds what `strata hand SPEC --mjcf DIR` (or the egg example) writes: `hand.xml` (object
mesh, or MuJoCo's sphere or ellipsoid where the object is one; fingertip spheres on position servos, the spec's friction, its load as gravity) and
`targets.csv` (per sample:
time, subsegment, every finger's fingertip servo targets and contact flag, the planned object
pose; finger chains are servoed at their fingertips through the chain, from a world site).
The servo targets are interpolated linearly in time; nothing is fed back from the simulated
object. After 0.5 s of settling on the initial squeeze, the plan runs at the time law of its
spec. Reported: the orientation error (angle of R_sim R_plan^T, degrees) at every subsegment end,
at the end and its largest value along the motion, the largest drift of the object's position,
and whether the object was dropped (a subsegment end with fewer than the planned contacts, or a
position drift over 0.25 of the object's size). Exit status 1 when the egg is dropped or an
error exceeds --tolerance degrees (default 5) at a subsegment end or at the end.
"""

import argparse
import json
import math
import os
import sys

import numpy as np
import mujoco


def angle_between(q1, q2):
    """Angle (degrees) of the rotation between two unit quaternions (w, x, y, z)."""
    d = abs(float(np.dot(q1, q2)))
    return math.degrees(2.0 * math.acos(min(1.0, d)))


def object_size(model):
    """The object's size in MuJoCo model `model`: its own mesh's farthest vertex (the hand's
    hulls are meshes too), or its sphere's or ellipsoid's bounding radius."""
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "object")
    if model.geom_type[geom] != mujoco.mjtGeom.mjGEOM_MESH:
        return float(model.geom_rbound[geom])
    mesh = model.geom_dataid[geom]
    start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
    return float(np.max(np.linalg.norm(model.mesh_vert[start:start + count], axis=1)))


def replay(directory, gravity=None, settle=0.5):
    model = mujoco.MjModel.from_xml_path(os.path.join(directory, "hand.xml"))
    if gravity is not None:
        # override the model's gravity (the spec's load), e.g. to replay a load it was not planned for
        model.opt.gravity[:] = (0.0, 0.0, -gravity)
    data = mujoco.MjData(model)
    if model.nkey > 0:
        # finger chains start where the trajectory does
        mujoco.mj_resetDataKeyframe(model, data, 0)
    with open(os.path.join(directory, "targets.csv")) as f:
        header = f.readline().strip().split(",")
    rows = np.loadtxt(os.path.join(directory, "targets.csv"), delimiter=",", skiprows=1, ndmin=2)
    col = {name: k for k, name in enumerate(header)}
    fingers = [h[:-8] for h in header if h.endswith("_contact")]
    # every actuator that has a column: Cartesian fingertips (f_x, f_y, f_z, spin f_rx …) or
    # the joints of finger chains (f.joint)
    act = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in range(model.nu)]
    act = [a for a in act if a in col]
    act_cols = [col[a] for a in act]
    act_ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in act]
    object_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")
    object_geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "object")
    finger_geoms = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f) for f in fingers]
    size = object_size(model)
    time = rows[:, col["time"]]
    plan_q = rows[:, [col[c] for c in ("qw", "qx", "qy", "qz")]]
    plan_p = rows[:, [col[c] for c in ("px", "py", "pz")]]
    sub = rows[:, col["subsegment"]].astype(int)
    contact_plan = rows[:, [col[f"{f}_contact"] for f in fingers]]
    dt = model.opt.timestep

    def set_targets(t):
        for c, a in zip(act_cols, act_ids):
            data.ctrl[a] = np.interp(t, time, rows[:, c])

    def touching():
        touch = [False] * len(fingers)
        for i in range(data.ncon):
            c = data.contact[i]
            for k, g in enumerate(finger_geoms):
                if {c.geom1, c.geom2} == {g, object_geom}:
                    touch[k] = True
        return touch

    set_targets(0.0)
    for _ in range(int(settle / dt)):
        mujoco.mj_step(model, data)
    q0 = data.xquat[object_body].copy()
    p0 = data.xpos[object_body].copy()
    ends = {}  # subsegment -> sample index of its last sample
    for k, s in enumerate(sub):
        ends[int(s)] = k
    checks = sorted((k, s) for s, k in ends.items() if s > 0)
    errors, trace, drift, dropped, lost = [], [], 0.0, False, []
    k_next = 0
    t = 0.0
    total = time[-1]
    while t <= total + 1e-12:
        set_targets(t)
        mujoco.mj_step(model, data)
        t += dt
        # samples passed in this step
        while k_next < len(time) and time[k_next] <= t:
            q = data.xquat[object_body]
            e = angle_between(q, plan_q[k_next])
            d = float(np.linalg.norm(data.xpos[object_body] - p0 - plan_p[k_next]))
            drift = max(drift, d)
            trace.append((time[k_next], e))
            if any(k_next == c[0] for c in checks):
                s = int(sub[k_next])
                touch = touching()
                want = [bool(v) for v in contact_plan[k_next]]
                missing = [f for f, w, h in zip(fingers, want, touch) if w and not h]
                if missing:
                    lost.append((s, missing))
                errors.append((s, e))
            k_next += 1
        if drift > 0.25 * size:
            dropped = True
            break
    dropped = dropped or any(len(m) > 0 and len(m) >= len(fingers) - 1 for _, m in lost)
    return {
        "subsegment_errors_deg": [round(e, 4) for _, e in errors],
        "final_error_deg": round(trace[-1][1], 4) if trace else None,
        "max_error_deg": round(max(e for _, e in trace), 4) if trace else None,
        "max_position_drift": round(drift, 6),
        "object_size": round(size, 4),
        "dropped": dropped,
        "contacts_missing_at_subsegment_ends": lost,
        "duration_s": round(float(total), 3),
        "settle_quaternion": [round(float(v), 6) for v in q0],
        "gravity": [round(float(v), 6) for v in model.opt.gravity],
    }, trace


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="directory with hand.xml and targets.csv")
    ap.add_argument("--gravity", type=float, default=None,
                    help="gravity along -z instead of the model's (the spec's [object] load)")
    ap.add_argument("--tolerance", type=float, default=5.0, help="degrees allowed at subsegment ends")
    ap.add_argument("--plot", help="write the orientation error over time to this image (matplotlib)")
    ap.add_argument("--json", help="write the report and the error trace to this JSON file")
    args = ap.parse_args()
    report, trace = replay(args.dir, gravity=args.gravity)
    print(json.dumps(report, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"report": report, "trace": trace}, f)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        ts, es = zip(*trace)
        fig, ax = plt.subplots(figsize=(8, 3))
        ax.plot(ts, es, lw=0.8, label="orientation error, open loop")
        ax.axhline(args.tolerance, color="r", ls="--", lw=0.8, label=f"{args.tolerance}° bound")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("|R_sim R_plan^T| (degrees)")
        with open(os.path.join(args.dir, "hand.xml")) as f:
            text = f.read()
        name = text.split('<mujoco model="', 1)[1].split('"', 1)[0] if '<mujoco model="' in text else args.dir
        ax.set_title(f"MuJoCo replay of {name}, open loop")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot)
    bad = report["dropped"] or any(e > args.tolerance for e in report["subsegment_errors_deg"])
    bad = bad or (report["final_error_deg"] or 0.0) > args.tolerance
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
