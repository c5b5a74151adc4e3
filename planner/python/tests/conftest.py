"""Paths the tests use: the repository root (``STRATA_ROOT``, else two folders up) and the
``strata`` command-line program (``STRATA_BIN``, where the Rust test harness built it)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(os.environ.get("STRATA_ROOT", pathlib.Path(__file__).parents[3])).resolve()


@pytest.fixture
def root():
    return ROOT


@pytest.fixture
def egg_spec():
    return ROOT / "examples" / "specs" / "egg_hand.toml"


@pytest.fixture
def strata_bin():
    p = os.environ.get("STRATA_BIN")
    if not p or not os.path.exists(p):
        pytest.skip("STRATA_BIN (the strata program) is not built")
    return p
