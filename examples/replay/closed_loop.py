"""Closed-loop execution in MuJoCo from Python: plan a hand, then every control cycle (50 Hz)
send the fingertip targets — or, for a hand on joint servos, the joint targets — under
object-pose feedback (Trajectory.feedback_targets, feedback_joint_targets) and, at every
subsegment end, re-plan the rest of the task from where the object really is (Hand.replan;
where that is refused, the current plan goes on under feedback). Prints the orientation error
(degrees) at every subsegment end, as it goes on standard error and all at the end; a dropped
object (a quarter of its size off its planned position) ends the run, with fewer errors than
subsegments.

    python examples/replay/closed_loop.py examples/specs/egg_hand.toml out/closed_loop [--rate 50] [--gain 1]
"""
import mujoco, numpy as np, strata  # noqa: E401


def object_size(m):
    """The object's size in MuJoCo model `m`: its own mesh's farthest vertex (the hand's hulls
    are meshes too)."""
    mesh = m.geom_dataid[m.geom("object").id]
    start, count = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
    return float(np.max(np.linalg.norm(m.mesh_vert[start:start + count], axis=1)))


def closed_loop(spec, out, rate=50.0, gain=1.0, edit=None, measure=None, disturb=None, progress=None):
    """Perturbations for tests: `edit(model)` before the run, `measure(r, p)` the pose seen,
    `disturb(model, data)` every cycle; `progress(subsegment, error)` at every subsegment end (the
    error in degrees, or the message of a refused re-plan)."""
    edit, disturb, measure = edit or id, disturb or (lambda *_: None), measure or (lambda *p: p)
    (plan := (hand := strata.Hand.from_spec(spec)).plan()).mjcf(out, rate)
    edit(m := mujoco.MjModel.from_xml_path(f"{out}/hand.xml"))
    d, obj, goal = mujoco.MjData(m), m.body("object").id, plan.trajectory(rate)
    ends = [goal.rotation[goal.subsegment == s][-1] for s in range(1, plan.subsegments + 1)]
    mujoco.mj_resetDataKeyframe(m, d, 0) if m.nkey else None  # finger chains start at their keyframe
    rest, errors = 0.0 if m.nkey else goal.tips[0], []  # fingertip bodies start at the tips, chains' are world targets
    # the fingertip spheres' centres: a tip fitted to its link's mesh touches with the mesh, its sphere is `f_planned`
    spheres = [f + "_planned" if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f + "_planned") >= 0 else f for f in hand.fingers]
    # the command: to joint servos, or to fingertip servos
    send = lambda t, k, p: t.feedback_joint_targets(k, *p, gain) if hand.joint_servos else (t.feedback_targets(k, *p, gain) - rest).ravel()  # noqa: E731
    d.ctrl[:] = send(goal, 0, (goal.rotation[0], goal.position[0]))
    mujoco.mj_step(m, d, nstep=int(0.5 / m.opt.timestep))  # settle on the squeeze
    size = object_size(m)  # dropped: the object a quarter of its size off its planned position
    while plan is not None:
        traj, plan, t0 = plan.trajectory(rate), None, d.time
        for k in range(len(traj)):
            pose = measure(d.xmat[obj].reshape(3, 3).copy(), d.xpos[obj].copy())
            disturb(m, d)
            d.ctrl[:] = send(traj, k, pose)
            mujoco.mj_step(m, d, nstep=max(0, round((t0 + traj.time[k] - d.time) / m.opt.timestep)))
            if np.linalg.norm(d.xpos[obj] - traj.position[k]) > 0.25 * size:
                (progress or (lambda *_: None))(len(errors) + 1, "dropped")
                return errors
            if traj.subsegment[k] >= 1 and (k + 1 == len(traj) or traj.subsegment[k + 1] != traj.subsegment[k]):
                cos = (np.trace(d.xmat[obj].reshape(3, 3) @ ends[len(errors)].T) - 1) / 2  # of the error
                errors.append(float(np.degrees(np.arccos(np.clip(cos, -1, 1)))))
                (progress or (lambda *_: None))(len(errors), errors[-1])
                if len(errors) < len(ends):  # from the measured pose and contacts (the fingertips' centres)
                    r, p, tips = d.xmat[obj].reshape(3, 3), d.xpos[obj], [d.geom(g).xpos for g in spheres]
                    try:
                        plan = hand.replan(len(errors), r, p, hand.contacts_at(tips, r, p, traj.contacts(k)), [j[k] for j in traj.joints])
                        break
                    except strata.StrataError as e:  # no plan from here: keep to the current one, with feedback
                        (progress or (lambda *_: None))(len(errors), f"re-plan refused ({e}); the current plan goes on")
    return errors


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", help="the hand's spec (TOML)")
    ap.add_argument("dir", help="where the MuJoCo model is written")
    ap.add_argument("--rate", type=float, default=50.0, help="control cycles per second (default 50)")
    ap.add_argument("--gain", type=float, default=1.0, help="pose feedback gain (default 1; 0: re-plan only)")
    a = ap.parse_args()
    import sys
    shown = lambda s, e: print(f"subsegment {s}: {e:.3f} deg" if isinstance(e, float) else f"subsegment {s}: {e}", file=sys.stderr, flush=True)  # noqa: E731
    print(" ".join(f"{e:.3f}" for e in closed_loop(a.spec, a.dir, rate=a.rate, gain=a.gain, progress=shown)))
