"""Bases, BCH and P. Hall coordinates from Python: exact coefficients, the CLI's tables byte
for byte, and a table assembled from its multidegree classes."""

import subprocess
from fractions import Fraction

import pytest

import strata


def test_bch_coefficients_are_exact_fractions():
    z = dict(strata.bch(2, 4))
    assert z["[g1,g2]"] == Fraction(1, 2)
    assert z["[g1,[g1,g2]]"] == Fraction(1, 12)
    assert z["[g1,[[g1,g2],g2]]"] == Fraction(1, 24)
    # as integers for big tables
    ints = {b: (n, d) for b, n, d in strata.bch_integers(2, 4)}
    assert ints["[g1,[[g1,g2],g2]]"] == (1, 24)


def test_one_class_is_its_part_of_the_series():
    # ad_{g1}^4 g2 has the coefficient B_4 / 4! = −1/720
    terms = {b: Fraction(int(n), int(d)) for b, n, d in strata.bch_class(2, [4, 1])}
    assert terms["[g1,[g1,[g1,[g1,g2]]]]"] == Fraction(-1, 720)


@pytest.mark.parametrize("fmt", ["text", "json"])
def test_classes_merge_into_the_table(fmt):
    terms = [t for c in strata.bch_classes(2, 10) for t in strata.bch_class(2, c)]
    assert strata.bch_merge(2, 10, terms, fmt) == strata.bch_table(2, 10, "lyndon", fmt)


def test_the_table_is_the_command_lines(strata_bin):
    cli = subprocess.run(
        [strata_bin, "bch", "-m", "2", "-k", "12", "--basis", "lyndon"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    assert strata.bch_table(2, 12) == cli


def test_hall_coordinates():
    rows = strata.hall_coordinates(2, 2)
    assert [b for b, _ in rows] == ["g1", "g2", "[g1,g2]"]
    assert all(isinstance(rhs, str) and rhs for _, rhs in rows)


def test_errors_carry_the_librarys_message():
    with pytest.raises(strata.StrataError, match="basis"):
        strata.bch(2, 3, basis="nope")
    with pytest.raises(strata.StrataError, match="not an element"):
        strata.bch_merge(2, 3, [("[g2,g1]", "1", "2")])
    assert issubclass(strata.StrataError, ValueError)
