"""The closed-loop example (examples/replay/closed_loop.py) in MuJoCo: the egg with its weight,
pose feedback at 50 Hz and a re-plan at every subsegment end, within 1° at every subsegment end
— as planned, and with the object 50 % heavier than planned."""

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
