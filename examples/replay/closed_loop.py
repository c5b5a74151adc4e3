"""Closed-loop execution in MuJoCo from Python: plan a hand, then every control cycle (50 Hz)
send the fingertip targets — or, for a hand on joint servos, the joint targets — under
object-pose feedback (Trajectory.feedback_targets, feedback_joint_targets) and, at every
subsegment end, re-plan the rest of the task from where the object really is (Hand.replan;
where that is refused, the current plan goes on under feedback). Prints the orientation error
(degrees) at every subsegment end, as it goes on standard error and all at the end; a dropped
object (a quarter of its size off its planned position) ends the run, with fewer errors than
subsegments.

The weight the plan did not include (an object heavier or lighter than the spec's mass) is
estimated as the loop runs (`LoadEstimate`: integral action on the object's sag along gravity)
and carried on top of the planned forces (the `load` of feedback_joint_targets and
feedback_targets); `--load-gain 0` turns the estimate off.

    python examples/replay/closed_loop.py examples/specs/egg_hand.toml out/closed_loop [--rate 50] [--gain 1] [--load-gain 8]
"""
import mujoco, numpy as np, strata  # noqa: E401
from mujoco_replay import object_size  # the one object size (perturb.py takes it from here)


class LoadEstimate:
    """The unplanned weight `F` (N along gravity `g`, a unit vector) by integral action on the
    object's sag: every cycle of `dt` seconds, `F += k S (e · g) dt / size`, `e` the measured
    position less the planned one, `S` the sample's planned squeeze (the sum of its normal
    forces), `size` the object's; `k` (1/s) sets how fast a sag of the whole size would be
    answered by the whole squeeze. `F` stays within ±S/2 (the squeeze is what carries it). A
    steady sag is removed: the fingers then carry `m g + F g` with `F = Δm |g|`."""

    def __init__(self, k, gravity, size):
        norm = float(np.linalg.norm(gravity))
        self.k, self.g, self.size, self.force = k, np.asarray(gravity) / (norm or 1.0), size, 0.0
        self.g_norm = norm

    def update(self, measured, planned, squeeze, dt):
        sag = float(np.dot(np.asarray(measured) - planned, self.g))
        self.force = float(np.clip(self.force + self.k * squeeze * sag * dt / self.size, -squeeze / 2, squeeze / 2))
        return self.load()

    def load(self):
        """The extra load (world force) to carry, or None while there is none."""
        return self.force * self.g if self.k and self.g_norm else None

    def mass(self):
        """The estimated unplanned mass (kg)."""
        return self.force / self.g_norm if self.g_norm else 0.0


def squeeze_at(traj, k):
    """Sample `k`'s planned squeeze: the sum of its fingers' normal forces."""
    return float(np.sum(np.maximum(0.0, -np.einsum("ij,ij->i", traj.forces[k], traj.normals[k]))))


def closed_loop(spec, out, rate=50.0, gain=1.0, edit=None, measure=None, disturb=None, progress=None, load_gain=8.0, estimate=None):
    """Perturbations for tests: `edit(model)` before the run, `measure(r, p)` the pose seen,
    `disturb(model, data)` every cycle; `progress(subsegment, error)` at every subsegment end (the
    error in degrees, or the message of a refused re-plan); `load_gain` the `k` of
    `LoadEstimate` (0: none), `estimate(mass)` called with its estimate at every subsegment end."""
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
    send = lambda t, k, p, f=None: t.feedback_joint_targets(k, *p, gain, f) if hand.joint_servos else (t.feedback_targets(k, *p, gain, f) - rest).ravel()  # noqa: E731
    d.ctrl[:] = send(goal, 0, (goal.rotation[0], goal.position[0]))
    mujoco.mj_step(m, d, nstep=int(0.5 / m.opt.timestep))  # settle on the squeeze
    size = object_size(m)  # dropped: the object a quarter of its size off its planned position
    weight = LoadEstimate(load_gain, m.opt.gravity.copy(), size)
    while plan is not None:
        traj, plan, t0 = plan.trajectory(rate), None, d.time
        for k in range(len(traj)):
            pose = measure(d.xmat[obj].reshape(3, 3).copy(), d.xpos[obj].copy())
            disturb(m, d)
            load = weight.update(pose[1], traj.position[k], squeeze_at(traj, k), 1.0 / rate)
            d.ctrl[:] = send(traj, k, pose, load)
            mujoco.mj_step(m, d, nstep=max(0, round((t0 + traj.time[k] - d.time) / m.opt.timestep)))
            if np.linalg.norm(d.xpos[obj] - traj.position[k]) > 0.25 * size:
                (progress or (lambda *_: None))(len(errors) + 1, "dropped")
                return errors
            if traj.subsegment[k] >= 1 and (k + 1 == len(traj) or traj.subsegment[k + 1] != traj.subsegment[k]):
                cos = (np.trace(d.xmat[obj].reshape(3, 3) @ ends[len(errors)].T) - 1) / 2  # of the error
                errors.append(float(np.degrees(np.arccos(np.clip(cos, -1, 1)))))
                (progress or (lambda *_: None))(len(errors), errors[-1])
                (estimate or (lambda *_: None))(weight.mass())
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
    ap.add_argument("--load-gain", type=float, default=8.0, help="the unplanned weight's estimate, 1/s (default 8; 0: none)")
    a = ap.parse_args()
    import sys
    shown = lambda s, e: print(f"subsegment {s}: {e:.3f} deg" if isinstance(e, float) else f"subsegment {s}: {e}", file=sys.stderr, flush=True)  # noqa: E731
    print(" ".join(f"{e:.3f}" for e in closed_loop(a.spec, a.dir, rate=a.rate, gain=a.gain, progress=shown, load_gain=a.load_gain,
                                           estimate=lambda w: print(f"  unplanned mass {w * 1000:.1f} g", file=sys.stderr))))
