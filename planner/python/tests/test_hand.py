"""Hands from Python: the egg planned as the command line plans it, its trajectory as numpy
arrays, the outputs written, and the control loop's two calls."""

import json
import subprocess
import threading

import numpy as np
import pytest

import strata


@pytest.fixture(scope="module")
def egg():
    import os
    import pathlib

    root = pathlib.Path(os.environ.get("STRATA_ROOT", pathlib.Path(__file__).parents[3]))
    hand = strata.Hand.from_spec(root / "examples" / "specs" / "egg_hand.toml")
    return hand, hand.plan()


def test_the_plan_is_the_command_lines(egg, egg_spec, strata_bin):
    hand, plan = egg
    doc = json.loads(
        subprocess.run(
            [strata_bin, "hand", str(egg_spec), "-f", "json"], check=True, capture_output=True, text=True
        ).stdout
    )
    seg = plan.segments
    assert len(seg["durations"]) == len(doc["segments"])
    assert np.allclose(seg["durations"], [s["duration"] for s in doc["segments"]], rtol=0, atol=1e-12)
    assert plan.mu_max == pytest.approx(doc["mu_max"], abs=1e-12)
    assert hand.fingers == ["f1", "f2", "f3", "f4"]


def test_trajectory_arrays(egg):
    hand, plan = egg
    traj = plan.trajectory(20.0)
    n, f = len(traj), len(hand.fingers)
    assert traj.rotation.shape == (n, 3, 3) and traj.tips.shape == (n, f, 3)
    assert traj.forces.shape == (n, f, 3) and traj.contact.shape == (n, f)
    assert len(traj.joints) == f and traj.joints[0].shape == (n, 3)
    assert traj.subsegment[0] == 0 and traj.subsegment[-1] == plan.subsegments
    assert np.all(np.diff(traj.time) >= 0)
    # at the planned pose the re-anchored targets are the plan's; moved with the object else
    k = n // 2
    assert np.allclose(traj.targets_at(k, traj.rotation[k], traj.position[k]), traj.targets[k], atol=1e-12)
    shift = np.array([0.01, -0.02, 0.03])
    moved = traj.targets_at(k, traj.rotation[k], traj.position[k] + shift)
    assert np.allclose(moved, traj.targets[k] + shift, atol=1e-12)
    with pytest.raises(strata.StrataError, match="past the trajectory"):
        traj.targets_at(n, np.eye(3), [0, 0, 0])
    with pytest.raises(strata.StrataError, match="not a rotation"):
        traj.targets_at(0, 2 * np.eye(3), [0, 0, 0])


def test_outputs_are_written(egg, tmp_path):
    _, plan = egg
    text = plan.write(tmp_path / "out", rate=10.0, mjcf=tmp_path / "mj")
    for name in ["plan.json", "joints.csv", "contacts.svg", "snapshots.svg", "mu.svg"]:
        assert (tmp_path / "out" / name).exists(), name
    assert (tmp_path / "mj" / "hand.xml").exists() and (tmp_path / "mj" / "targets.csv").exists()
    assert "segments:" in text and "segments:" in plan.summary()


def test_replan_from_a_measured_state(egg):
    hand, plan = egg
    traj = plan.trajectory(20.0)
    k = int(np.argmax(traj.subsegment == 3))  # the first sample of subsegment 3
    # resume there, the object turned 1° further than planned about x
    c, s = np.cos(np.radians(1.0)), np.sin(np.radians(1.0))
    off = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    rest = hand.replan(2, off @ traj.rotation[k - 1], traj.position[k - 1], traj.contacts(k - 1))
    assert rest.subsegments == plan.subsegments
    # it ends at the task's goal, as the whole plan does
    assert np.allclose(rest.frames["rotation"][-1], plan.frames["rotation"][-1], atol=1e-6)


def test_contacts_are_measured_from_the_fingertips(egg):
    _, plan = egg
    traj = plan.trajectory(20.0)
    k = len(traj) // 3
    c = traj.contacts(k)
    got = egg[0].contacts_at(traj.tips[k], traj.rotation[k], traj.position[k], c + 0.05)
    assert np.allclose(got, c, atol=1e-9)
    # moved rigidly with the object, the fingertips sit on the same contacts
    shift = np.array([0.1, 0.0, -0.2])
    got = egg[0].contacts_at(traj.tips[k] + shift, traj.rotation[k], traj.position[k] + shift, c)
    assert np.allclose(got, c, atol=1e-9)


def test_plans_run_in_parallel_threads(egg):
    hand, plan = egg
    out = [None, None]

    def run(i):
        out[i] = len(hand.plan().segments["durations"])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    assert out == [len(plan.segments["durations"])] * 2


def test_a_task_of_ones_own(egg):
    hand, _ = egg
    quarter = hand.plan(task=([0.0, 0.0, 2.0], 1.5707963267948966, 2))
    assert quarter.subsegments == 2
    c, s = 0.0, 1.0  # a quarter turn about z
    assert abs(quarter.frames["rotation"][-1] - [[c, -s, 0], [s, c, 0], [0, 0, 1]]).max() < 1e-6
    with pytest.raises(strata.StrataError, match="subsegments"):
        hand.plan(task=([0.0, 0.0, 1.0], 1.0, 0))


def test_a_bad_spec_is_named():
    with pytest.raises(strata.StrataError, match="bad.toml: .*missing field `mu`"):
        strata.Hand.from_toml("name = 'x'\n[contact]\nsqueeze = 1\n", "bad.toml")
    with pytest.raises(strata.StrataError, match="No such file|not found|cannot"):
        strata.Hand.from_spec("/nonexistent/spec.toml")


def urdf_egg(root):
    """The egg on its URDF finger chains (examples/specs/seed3_finger.urdf), on joint servos."""
    text = (root / "examples" / "specs" / "egg_hand.toml").read_text()
    a, b = text.index("[[kinematics]]"), text.index("[[finger]]")
    urdf = root / "examples" / "specs" / "seed3_finger.urdf"
    kin = f'[[kinematics]]\nname = "seed3"\nurdf = {{ file = "{urdf}", base = "base", tip = "tip" }}\n\n'
    text = text[:a] + kin + text[b:]
    text = text.replace("[task]", "[servo]\nkp = 150\nkd = 3\n\n[task]")
    text = text.replace("angle = 6.283185307179586\nsubsegments = 10", "angle = 0.6\nsubsegments = 1")
    return strata.Hand.from_toml(text, str(root / "examples" / "specs" / "egg_urdf.toml"))


def test_joint_servo_targets_are_the_mjcfs(root, tmp_path):
    hand = urdf_egg(root)
    assert hand.joint_servos
    plan = hand.plan()
    traj = plan.trajectory(20.0)
    plan.mjcf(tmp_path, 20.0)
    lines = (tmp_path / "targets.csv").read_text().splitlines()
    header = lines[0].split(",")
    cols = [header.index(f"{f}.{j}") for f, js in zip(hand.fingers, hand.joints) for j in js]
    for k in [0, len(traj) // 2, len(traj) - 1]:
        row = [float(v) for v in lines[k + 1].split(",")]
        got = traj.feedback_joint_targets(k, traj.rotation[k], traj.position[k], gain=0.0)
        assert np.allclose(got, [row[c] for c in cols], atol=1e-6), k
    # the fingertip hand has no joint servos
    egg = strata.Hand.from_spec(root / "examples" / "specs" / "egg_hand.toml")
    assert not egg.joint_servos
    with pytest.raises(strata.StrataError, match=r"\[servo\]"):
        egg.plan(task=([0, 0, 1], 0.2, 1)).trajectory(10.0).feedback_joint_targets(0, np.eye(3), [0, 0, 0])


def test_an_unplanned_load_moves_the_servo_targets(root):
    # `load`: a world force carried on top of the planned forces through the servos' J_cᵀ f
    hand = strata.Hand.from_spec(root / "examples" / "hands" / "allegro" / "sphere_servo.toml")
    traj = hand.plan(task=([0, 0, 1], 0.3, 1)).trajectory(20.0)
    k = len(traj) // 2
    pose = (traj.rotation[k], traj.position[k])
    plain = traj.feedback_joint_targets(k, *pose)
    assert np.array_equal(plain, traj.feedback_joint_targets(k, *pose, load=[0.0, 0.0, 0.0]))
    heavier = traj.feedback_joint_targets(k, *pose, load=[0.0, 0.0, -0.25])
    assert 1e-4 < np.max(np.abs(heavier - plain)) < 0.5
    tips = traj.feedback_targets(k, *pose, load=[0.0, 0.0, -0.25]) - traj.feedback_targets(k, *pose)
    assert np.max(np.abs(tips)) > 0
    with pytest.raises(ValueError, match="3 components"):
        traj.feedback_joint_targets(k, *pose, load=[0.0, -0.25])
    with pytest.raises(strata.StrataError, match="finite"):
        traj.feedback_joint_targets(k, *pose, load=[0.0, 0.0, float("nan")])
