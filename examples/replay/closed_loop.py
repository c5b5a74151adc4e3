"""Closed-loop execution in MuJoCo from Python: plan a hand, then every control cycle (50 Hz)
send the fingertip targets under object-pose feedback (Trajectory.feedback_targets) and, at every
subsegment end, re-plan the rest of the task from where the object really is (Hand.replan).
Prints the orientation error (degrees) at every subsegment end.

    python examples/replay/closed_loop.py examples/specs/egg_hand.toml out/closed_loop
"""
import sys

import mujoco, numpy as np, strata  # noqa: E401


def closed_loop(spec, out, rate=50.0, gain=1.0, edit=None, measure=None, disturb=None):
    """Perturbations for tests: `edit(model)` before the run, `measure(r, p)` the pose seen,
    `disturb(model, data)` every cycle."""
    edit, disturb, measure = edit or id, disturb or (lambda *_: None), measure or (lambda *p: p)
    hand = strata.Hand.from_spec(spec)
    (plan := hand.plan()).mjcf(out, rate)
    edit(m := mujoco.MjModel.from_xml_path(f"{out}/hand.xml"))
    d, obj = mujoco.MjData(m), m.body("object").id
    goal = plan.trajectory(rate)
    ends = [goal.rotation[goal.subsegment == s][-1] for s in range(1, plan.subsegments + 1)]
    rest, errors = goal.tips[0], []  # the fingertip bodies start at the first sample's tips
    d.ctrl[:] = (goal.targets[0] - rest).ravel()
    mujoco.mj_step(m, d, nstep=int(0.5 / m.opt.timestep))  # settle on the squeeze
    while plan is not None:
        traj, plan, t0 = plan.trajectory(rate), None, d.time
        for k in range(len(traj)):
            pose = measure(d.xmat[obj].reshape(3, 3).copy(), d.xpos[obj].copy())
            disturb(m, d)
            d.ctrl[:] = (traj.feedback_targets(k, *pose, gain) - rest).ravel()
            mujoco.mj_step(m, d, nstep=max(0, round((t0 + traj.time[k] - d.time) / m.opt.timestep)))
            if traj.subsegment[k] >= 1 and (k + 1 == len(traj) or traj.subsegment[k + 1] != traj.subsegment[k]):
                r = d.xmat[obj].reshape(3, 3) @ ends[len(errors)].T
                errors.append(float(np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))))
                if len(errors) < len(ends):
                    plan = hand.replan(len(errors), d.xmat[obj].reshape(3, 3), d.xpos[obj], traj.contacts(k))
                    break
    return errors


if __name__ == "__main__":
    print(" ".join(f"{e:.3f}" for e in closed_loop(sys.argv[1], sys.argv[2])))
