"""The closed-loop example (examples/replay/closed_loop.py) in MuJoCo: the egg with its weight,
pose feedback at 50 Hz and a re-plan at every subsegment end, within 1° at every subsegment end
— as planned, and with the object 50 % heavier than planned; and the egg with its fingers
spread for the load (egg_loaded_spread.toml) with the contacts' friction at 0.6 × the spec's;
the Allegro sphere on its URDF chains, and on its maker's joint servos under gravity."""

import sys

import pytest

mujoco = pytest.importorskip("mujoco")


@pytest.fixture
def closed_loop(root):
    sys.path.insert(0, str(root / "examples" / "replay"))
    import closed_loop

    return closed_loop.closed_loop


@pytest.mark.parametrize("mass", [1.0, 1.5])
def test_the_loaded_egg_follows_its_plan(closed_loop, root, tmp_path, mass):
    def heavier(m):
        body = m.body("object").id
        m.body_mass[body] *= mass
        m.body_inertia[body] *= mass

    errors = closed_loop(root / "examples" / "specs" / "egg_loaded.toml", tmp_path, edit=heavier)
    assert len(errors) == 3
    assert max(errors) < 1.0, errors


def test_the_loaded_egg_on_joint_servos_follows_its_plan(closed_loop, root, tmp_path):
    # the egg on its URDF finger chains, every joint on a position servo (kp 150, kd 3), its
    # weight at 10 % of the squeeze: the loop sends joint targets and re-plans from the
    # contacts measured at the fingertips
    text = (root / "examples" / "specs" / "egg_loaded.toml").read_text()
    a, b = text.index("[[kinematics]]"), text.index("[[finger]]")
    urdf = root / "examples" / "specs" / "seed3_finger.urdf"
    kin = f'[[kinematics]]\nname = "seed3"\nurdf = {{ file = "{urdf}", base = "base", tip = "tip" }}\n\n'
    text = text[:a] + kin + text[b:].replace("[task]", "[servo]\nkp = 150\nkd = 3\n\n[task]")
    spec = tmp_path / "egg_servo.toml"
    spec.write_text(text)
    errors = closed_loop(spec, tmp_path / "mj")
    assert len(errors) == 3
    assert max(errors) < 1.5, errors


def test_the_spread_egg_is_held_at_six_tenths_of_its_friction(closed_loop, root, tmp_path):
    # every three-finger grasp of this layout needs μ* ≤ 0.312, below 0.6 × 0.7 = 0.42 (with
    # the seed's diagonal layout, egg_loaded.toml, 0.428: dropped at this friction)
    def slippery(m):
        m.geom_friction[:, 0] *= 0.6

    spec = root / "examples" / "specs" / "egg_loaded_spread.toml"
    errors = closed_loop(spec, tmp_path, edit=slippery)
    assert len(errors) == 3
    assert max(errors) < 1.0, errors


def test_a_refused_replan_leaves_the_current_plan_running(closed_loop, root, tmp_path, monkeypatch):
    # a re-plan the planner refuses (here: every one) does not stop the loop: the current plan
    # goes on under pose feedback, and the refusal is reported
    import strata

    def refuse(self, subsegment, *args, **kwargs):
        raise strata.StrataError(f"refused at subsegment {subsegment}")

    monkeypatch.setattr(strata.Hand, "replan", refuse)
    seen = []
    errors = closed_loop(root / "examples" / "specs" / "egg_loaded.toml", tmp_path, progress=lambda s, e: seen.append((s, e)))
    assert len(errors) == 3
    assert max(errors) < 2.0, errors
    refusals = [e for _, e in seen if isinstance(e, str)]
    assert len(refusals) == 2 and "refused at subsegment 1" in refusals[0], seen


def test_a_dropped_object_ends_the_loop(closed_loop, root, tmp_path):
    # the egg with its fingers' friction gone falls out of its grasp under its weight: the
    # loop stops there instead of running the plan on in empty air
    def frictionless(m):
        m.geom_friction[:, 0] = 0.0
        m.opt.gravity[:] = (0.0, 0.0, -9.81 * 5)

    seen = []
    errors = closed_loop(root / "examples" / "specs" / "egg_loaded.toml", tmp_path, edit=frictionless, progress=lambda s, e: seen.append(e))
    assert len(errors) < 3 and seen[-1] == "dropped", seen


def test_the_allegro_sphere_closed_loop_is_within_two_degrees(closed_loop, root, tmp_path):
    # the Allegro example's full 2π turn on its URDF chains (fingertip servos, no gravity):
    # pose feedback at 50 Hz and a re-plan at every subsegment end keep every subsegment end
    # within 2° (open loop: up to 5.4°, BENCHMARKS.md)
    errors = closed_loop(root / "examples" / "hands" / "allegro" / "sphere.toml", tmp_path)
    assert len(errors) == 20
    assert max(errors) < 2.0, errors


def test_the_allegro_sphere_on_its_makers_servos_under_gravity_closed_loop(closed_loop, root, tmp_path):
    # sphere_servo.toml: every joint on the maker's position servos (kp 0.75 N·m/rad), the
    # ball's 50 g under gravity, palm up; the full 2π with pose feedback at 50 Hz and a re-plan
    # at every subsegment end: within 2° at every subsegment end, never dropped (0.06–0.10° with
    # the ball as MuJoCo's sphere, 0.07–0.22° as the mesh it was before; BENCHMARKS.md)
    seen = []
    spec = root / "examples" / "hands" / "allegro" / "sphere_servo.toml"
    errors = closed_loop(spec, tmp_path, progress=lambda s, e: seen.append(e))
    assert "dropped" not in seen, seen
    assert len(errors) == 20, seen
    assert max(errors) < 2.0, errors


def test_the_allegro_sphere_half_again_as_heavy_as_planned_is_held_by_the_load_estimate(closed_loop, root, tmp_path):
    # the ball at 75 g against the spec's 50 g: the loop estimates the unplanned 25 g from the
    # ball's sag (LoadEstimate) and carries it on top of the planned forces; without the
    # estimate the ball is dropped in subsegment 15 (BENCHMARKS.md)
    def heavier(m):
        body = m.body("object").id
        m.body_mass[body] *= 1.5
        m.body_inertia[body] *= 1.5

    seen, masses = [], []
    spec = root / "examples" / "hands" / "allegro" / "sphere_servo.toml"
    errors = closed_loop(spec, tmp_path, edit=heavier, progress=lambda s, e: seen.append(e), estimate=masses.append)
    assert "dropped" not in seen, seen
    assert len(errors) == 20, seen
    assert max(errors) < 2.0, errors
    assert abs(masses[-1] - 0.025) < 0.005, masses
