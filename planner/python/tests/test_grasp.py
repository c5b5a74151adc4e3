"""Grasps on numpy arrays: μ* against its closed form, the squeeze's certificate, and the
loaded grasp's statics."""

import math

import numpy as np
import pytest

import strata


def ring(beta, k=3):
    a = 2 * math.pi * np.arange(k) / k
    p = np.stack([math.sin(beta) * np.cos(a), math.sin(beta) * np.sin(a), np.full(k, math.cos(beta))], 1)
    return p, -p


def test_mu_star_is_cot_beta():
    p, n = ring(1.1)
    assert strata.mu_star(p, n) == pytest.approx(1 / math.tan(1.1), abs=1e-9)
    # soft fingers never need more
    assert strata.mu_star(p, n, torsion=0.1) <= strata.mu_star(p, n) + 1e-12


def test_squeeze_is_internal_and_inside_the_cones():
    p, n = ring(1.1, 4)
    f, tau, margin = strata.squeeze(p, n, 0.8)
    assert f.shape == (4, 3) and tau.shape == (4,)
    assert np.allclose(f.sum(0), 0, atol=1e-9)
    assert np.allclose(np.cross(p, f).sum(0), 0, atol=1e-9)
    assert (margin > 0).all()
    assert np.einsum("ij,ij->i", f, n).sum() == pytest.approx(1.0)


def test_the_loaded_grasp_balances_its_load():
    a = 2 * math.pi * np.arange(3) / 3
    p = np.stack([2 * np.cos(a), 2 * np.sin(a), np.full(3, 0.5)], 1)
    n = np.stack([-np.cos(a), -np.sin(a), np.zeros(3)], 1)
    force = np.array([0.0, 0.0, -0.9])
    moment = np.cross([0, 0, 0.5], force)
    f, _, margin = strata.loaded_squeeze(p, n, 0.4, force, 6.0, moment=moment)
    assert np.allclose(f.sum(0), -force, atol=1e-9)
    assert np.allclose(f[:, 2], 0.3, atol=1e-7)
    assert margin.min() == pytest.approx(0.5, abs=1e-7)


def test_bad_arrays_are_named():
    with pytest.raises(strata.StrataError, match="N × 3"):
        strata.mu_star(np.zeros((3, 2)), np.zeros((3, 2)))
    p, n = ring(1.1)
    with pytest.raises(strata.StrataError, match="rows"):
        strata.mu_star(p, n[:2])
