"""The perturbation trials (examples/replay/perturb.py) judge a trial by every subsegment end:
a nominal trial of the spread egg succeeds; friction × 0.6 with the mass + 50 % at once drops
it, and a dropped trial is a failure however small its errors were before the drop."""

import sys

import pytest

mujoco = pytest.importorskip("mujoco")


@pytest.fixture
def perturb(root):
    sys.path.insert(0, str(root / "examples" / "replay"))
    import perturb

    return perturb


def test_a_dropped_trial_fails(perturb, root):
    spec = str(root / "examples" / "specs" / "egg_loaded_spread.toml")
    nominal = perturb.trial((spec, "nominal", 0, 30.0, 1.0, 8.0))
    assert nominal["ok"] and not nominal["dropped"] and len(nominal["errors"]) == 3, nominal
    both = perturb.trial((spec, "friction&mass+50%", 0, 30.0, 1.0, 8.0))
    assert not both["ok"], both
    assert both["dropped"] or max(both["errors"]) > 1.0, both
