"""Ray on a local two-worker cluster: a sweep of egg finger layouts identical to the serial
run, and the BCH table assembled from class tasks identical to the single process's."""

import math
import pathlib

import pytest

ray = pytest.importorskip("ray")

import strata
import strata.sweep


@pytest.fixture(scope="module")
def local_ray():
    # the workers import this test module (the sweep's function lives here)
    here = str(pathlib.Path(__file__).parent)
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": here}},
    )
    yield
    ray.shutdown()


def layout(spec_text, tilt):
    """The egg with its fingers' rays tilted by `tilt` below the equator: `(segments, μ*max)`."""
    text = spec_text
    for i, az in enumerate([1, 3, 5, 7]):
        a = az * math.pi / 4
        ray_ = f"ray = [{math.cos(a):.6f}, {math.sin(a):.6f}, {-tilt:.6f}]"
        text = text.replace(f"#RAY{i}#", ray_)
    try:
        plan = strata.Hand.from_toml(text, "layout.toml").plan()
    except strata.StrataError as e:
        return ("refused", str(e)[:60])
    return (len(plan.segments["durations"]), round(plan.mu_max, 12))


def egg_template(root):
    import re

    text = (root / "examples" / "specs" / "egg_hand.toml").read_text()
    n = iter(range(4))
    return re.sub(r"^ray = \[.*\]$", lambda _: f"#RAY{next(n)}#", text, flags=re.M)


def test_a_sweep_is_the_serial_run(local_ray, root):
    template = egg_template(root)
    assert template.count("#RAY") == 4
    tilts = [0.02 * i for i in range(12)]
    serial = [layout(template, t) for t in tilts]
    swept = strata.sweep.map(lambda t: layout(template, t), tilts)
    assert swept == serial
    assert any(isinstance(r[0], int) for r in serial)


def test_bch_from_class_tasks_is_the_table(local_ray):
    assert strata.sweep.bch_table(2, 14) == strata.bch_table(2, 14)
    assert strata.sweep.bch_table(3, 7, format="json") == strata.bch_table(3, 7, format="json")
