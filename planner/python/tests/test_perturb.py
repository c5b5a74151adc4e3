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


def test_the_table_counts_each_perturbation_and_a_refused_plan_fails(perturb):
    ok = {"ok": True, "max_error_deg": 0.2, "errors": [0.1, 0.2], "dropped": False,
          "replans_refused": 1, "estimated_mass_g": 25.0}
    results = [dict(ok, kind="nominal", seed=0), dict(ok, kind="nominal", seed=1, max_error_deg=0.4),
               dict(ok, kind="push", seed=0, ok=False, dropped=True, max_error_deg=40.0),
               {"kind": "push", "seed": 1, "ok": False, "why": "refused"}]
    table = perturb.tabulate(["nominal", "push", "noise"], results)
    assert set(table) == {"nominal", "push"}  # a perturbation without trials has no row
    assert table["nominal"]["success"] == 1.0 and table["nominal"]["worst_max_error_deg"] == 0.4
    assert table["nominal"]["replans_refused"] == 2
    assert table["push"]["success"] == 0.0 and table["push"]["dropped"] == 1 and table["push"]["refused"] == 1
    rows = perturb.markdown(table).splitlines()
    assert len(rows) == 4 and rows[3].startswith("| push | 2 | 0 % | 1 |"), rows


def test_the_push_is_sized_by_the_specs_own_squeeze(perturb, root):
    assert perturb.spec_squeeze(str(root / "examples" / "hands" / "allegro" / "sphere_servo.toml")) == 4.0
    assert perturb.spec_squeeze(str(root / "examples" / "specs" / "egg_loaded_spread.toml")) == 30.0
