"""A smooth system planned from its spec."""

import numpy as np
import pytest

import strata


def test_the_unicycle_reaches_its_goal(root):
    sys = strata.System.from_spec(root / "examples" / "specs" / "unicycle.toml")
    plan = sys.plan([0.0, 0.0, 0.0], [0.3, 0.2, 0.1])
    assert plan["error"] < 1e-6
    assert np.allclose(plan["final_state"], [0.3, 0.2, 0.1], atol=1e-6)
    assert plan["inputs"].shape == (len(plan["durations"]), 2)


def test_a_wrong_state_size_is_named(root):
    sys = strata.System.from_spec(root / "examples" / "specs" / "unicycle.toml")
    with pytest.raises(strata.StrataError):
        sys.plan([0.0, 0.0], [1.0, 0.0])
