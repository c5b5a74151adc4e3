"""strata: Lie-bracket motion planning of stratified systems, from Python.

Exact algebra (Philip Hall and Lyndon bases, BCH series with ``fractions.Fraction``
coefficients, P. Hall coordinate ODEs), grasps (``mu_star``, ``squeeze``, ``loaded_squeeze``
on numpy arrays), smooth driftless systems (``System.from_spec(path).plan(start, goal)``) and
hands that gait their fingers (``Hand.from_spec(path).plan()`` → a :class:`Plan` with numpy
arrays, its joint trajectory, the usual outputs, the MuJoCo model, and ``targets_at`` /
``Hand.replan`` for a control loop). Every computation is the Rust library's own; the GIL is
released while it runs, so threads (and Ray workers, see :mod:`strata.sweep`) plan in parallel.
Errors are :class:`StrataError` (a ``ValueError``) with the library's message.

    >>> import strata
    >>> terms = dict(strata.bch(2, 3))
    >>> terms["[g1,g2]"]
    Fraction(1, 2)
"""

from fractions import Fraction

import numpy as np

from . import _strata
from ._strata import StrataError

__all__ = [
    "StrataError",
    "bch",
    "bch_table",
    "bch_classes",
    "bch_class",
    "bch_merge",
    "bch_integers",
    "hall_coordinates",
    "mu_star",
    "squeeze",
    "loaded_squeeze",
    "System",
    "Hand",
    "Plan",
    "Trajectory",
]


def _fractions(terms):
    return [(b, Fraction(int(n), int(d))) for b, n, d in terms]


def bch(m, k, basis="lyndon"):
    """The nonzero terms of ``log(e^{g1} ⋯ e^{gm})`` to degree ``k``, in basis order, as
    ``(bracket, Fraction)`` pairs (``basis``: ``"lyndon"`` or ``"hall"``)."""
    return _fractions(_strata.bch(m, k, basis))


def bch_integers(m, k, basis="lyndon"):
    """As :func:`bch`, with each coefficient as ``(numerator, denominator)`` integers (for big
    tables: no ``Fraction`` objects)."""
    return [(b, int(n), int(d)) for b, n, d in _strata.bch(m, k, basis)]


def bch_table(m, k, basis="lyndon", format="text"):
    """The table exactly as ``strata bch -m M -k K --basis B --format F`` writes it."""
    return _strata.bch_table(m, k, basis, format)


def bch_classes(m, k):
    """The multidegree classes of the Lyndon basis to degree ``k`` (lists of letter counts):
    the independent units of :func:`bch_class`, e.g. one Ray task each."""
    return _strata.bch_classes(m, k)


def bch_class(m, content):
    """The nonzero terms of one multidegree class, ``(bracket, numerator, denominator)`` with
    the integers as decimal strings (what :func:`bch_merge` takes back)."""
    return _strata.bch_class(m, list(content))


def bch_merge(m, k, terms, format="text"):
    """The Lyndon table to degree ``k`` from the terms of its classes (any order), byte for byte
    what :func:`bch_table` writes."""
    return _strata.bch_merge(m, k, list(terms), format)


def hall_coordinates(m, k, basis="hall"):
    """The backward P. Hall coordinate ODE ``ḣ = A(h) v``: per coordinate ``(bracket, rhs)``,
    the right-hand side as ``strata coords`` prints it."""
    return _strata.hall_coordinates(m, k, basis)


def _rows(a, what):
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3:
        raise StrataError(f"{what} must be an N × 3 array, got shape {a.shape}")
    return a.tolist()


def mu_star(points, normals, torsion=None):
    """The least friction coefficient of force closure of contacts at ``points`` with inward
    unit ``normals`` (N × 3 arrays); soft fingers with ``torsion`` (a length)."""
    return _strata.mu_star(_rows(points, "points"), _rows(normals, "normals"), torsion)


def _forces(t):
    f, tau, margin = t
    return np.array(f).reshape(-1, 3), np.array(tau), np.array(margin)


def squeeze(points, normals, mu, torsion=None):
    """The internal force with the largest least cone margin at ``mu`` (normal forces summing
    to 1): ``(forces N × 3, torsions N, margins N)``."""
    return _forces(
        _strata.squeeze(_rows(points, "points"), _rows(normals, "normals"), mu, torsion)
    )


def loaded_squeeze(points, normals, mu, force, squeeze, moment=(0.0, 0.0, 0.0), torsion=None):
    """The forces with total normal force ``squeeze`` that carry the load ``force`` (and
    ``moment`` about the origin) with the largest least cone margin at ``mu``."""
    return _forces(
        _strata.loaded_squeeze(
            _rows(points, "points"),
            _rows(normals, "normals"),
            mu,
            [float(v) for v in force],
            [float(v) for v in moment],
            float(squeeze),
            torsion,
        )
    )


class System:
    """A smooth driftless system of a spec file, planned by Lafferriere–Sussmann."""

    def __init__(self, native):
        self._native = native

    @classmethod
    def from_spec(cls, path, degree=None):
        """The system of the spec at ``path`` (brackets to ``degree``; default: the least that
        spans the tangent space at the origin)."""
        return cls(_strata.System.from_spec(str(path), degree))

    @property
    def degree(self):
        return self._native.degree

    def plan(self, start, goal):
        """Plan from ``start`` to ``goal``: a dict of ``durations`` (S), ``inputs`` (S × m),
        ``final_state`` and ``error``."""
        d, u, x, e = self._native.plan(
            [float(v) for v in start], [float(v) for v in goal]
        )
        return {
            "durations": np.array(d),
            "inputs": np.array(u),
            "final_state": np.array(x),
            "error": e,
        }


class Trajectory:
    """A hand plan's joint trajectory, sampled at a rate (numpy arrays, world frame)."""

    def __init__(self, native):
        self._native = native
        (t, sub, rot, pos, tips, normals, contact, forces, targets, joints) = native.samples()
        self.time = np.array(t)
        """Time of every sample (s)."""
        self.subsegment = np.array(sub, dtype=int)
        """The task's subsegment of every sample (1-based; 0 at the start)."""
        self.rotation = np.array(rot)
        """Object orientation, N × 3 × 3."""
        self.position = np.array(pos)
        """Object position, N × 3."""
        self.tips = np.array(tips)
        """Fingertips (sphere centres), N × F × 3."""
        self.normals = np.array(normals)
        """Outward surface normal under every finger, N × F × 3."""
        self.contact = np.array(contact, dtype=bool)
        """Which fingers touch, N × F."""
        self.forces = np.array(forces)
        """The force every finger presses on the object, N × F × 3."""
        self.targets = np.array(targets)
        """The commanded fingertip targets (tip + force / stiffness), N × F × 3."""
        self.joints = [np.array([s[i] for s in joints]) for i in range(len(joints[0]))]
        """Per finger, its joint angles, N × joints."""

    def __len__(self):
        return len(self._native)

    @property
    def rate(self):
        return self._native.rate

    def contacts(self, index):
        """Every finger's contact ``(u, v)`` at sample ``index`` (F × 2)."""
        return np.array(self._native.contacts(int(index)))

    def targets_at(self, index, rotation, position):
        """The fingertip targets of sample ``index`` re-anchored on a measured object pose
        (``rotation`` 3 × 3, ``position``): F × 3."""
        r = np.asarray(rotation, dtype=float).tolist()
        return np.array(self._native.targets_at(int(index), r, [float(v) for v in position]))

    def feedback_targets(self, index, rotation, position, gain=1.0, load=None):
        """The fingertip targets of sample ``index`` under object-pose feedback: the plan's grasp
        with the object at the planned pose corrected past it by ``gain`` times the measured
        error (``rotation`` 3 × 3, ``position``), so the fingers push the object back toward the
        plan. ``gain=0`` is open loop. ``load`` (a world force in N on the object's centre, e.g.
        the loop's estimate of weight the plan did not include) is carried on top of the
        planned forces, shared by the pressing fingers in proportion to their normal forces;
        F × 3."""
        r = np.asarray(rotation, dtype=float).tolist()
        p = [float(v) for v in position]
        return np.array(self._native.feedback_targets(int(index), r, p, float(gain), _load(load)))

    def feedback_joint_targets(self, index, rotation, position, gain=1.0, load=None):
        """The joint-servo targets of sample ``index`` under object-pose feedback (hands with
        ``[servo]``): all fingers' ``q + τ / kp`` in one array, finger by finger — the order
        of the MJCF's joint actuators; ``load`` as in :meth:`feedback_targets`, carried
        through the servos' ``τ = J_cᵀ f``."""
        r = np.asarray(rotation, dtype=float).tolist()
        p = [float(v) for v in position]
        q = self._native.feedback_joint_targets(int(index), r, p, float(gain), _load(load))
        return np.concatenate([np.asarray(f, dtype=float) for f in q])


def _load(load):
    """An optional world force as three floats (``None`` stays ``None``)."""
    if load is None:
        return None
    f = [float(v) for v in np.asarray(load, dtype=float).ravel()]
    if len(f) != 3:
        raise ValueError(f"load: a force has 3 components, not {len(f)}")
    return f


class Plan:
    """A hand plan: its segments, its traced frames, and what is made of it."""

    def __init__(self, native):
        self._native = native

    @property
    def seconds(self):
        """Wall time of the plan (s)."""
        return self._native.seconds

    @property
    def subsegments(self):
        return self._native.subsegments

    @property
    def mu_max(self):
        """The largest μ* met along the plan."""
        return self._native.mu_max

    @property
    def segments(self):
        """A dict of ``durations``, ``strata``, ``roles`` (lift, flow, place), ``inputs``."""
        d, s, r, u = self._native.segments()
        return {"durations": np.array(d), "strata": np.array(s), "roles": r, "inputs": u}

    @property
    def frames(self):
        """The frames at every segment end: ``t``, ``rotation`` (K × 3 × 3), ``position``,
        ``fingers`` (K × F × 3: u, v, h), ``joints`` (per frame, per finger), ``mu_star``."""
        t, r, p, f, j, mu = self._native.frames()
        return {
            "t": np.array(t),
            "rotation": np.array(r),
            "position": np.array(p),
            "fingers": np.array(f),
            "joints": j,
            "mu_star": np.array(mu),
        }

    def trajectory(self, rate=50.0):
        """The joint trajectory at ``rate`` samples per second (:class:`Trajectory`)."""
        return Trajectory(self._native.trajectory(float(rate)))

    def write(self, dir, rate=50.0, mjcf=None):
        """Write ``plan.json``, ``joints.csv`` and the figures into ``dir`` (and with ``mjcf``
        the MuJoCo model there); returns the text summary."""
        return self._native.write(str(dir), float(rate), None if mjcf is None else str(mjcf))

    def mjcf(self, dir, rate=50.0):
        """Write the MuJoCo model ``hand.xml`` and ``targets.csv`` into ``dir``."""
        return self._native.mjcf(str(dir), float(rate))

    def summary(self):
        """The text summary, as ``strata hand`` prints it."""
        return self._native.summary()


class Hand:
    """A hand of a spec, ready to plan."""

    def __init__(self, native):
        self._native = native

    @classmethod
    def from_spec(cls, path):
        """The hand of the TOML spec at ``path``."""
        return cls(_strata.Hand.from_spec(str(path)))

    @classmethod
    def from_toml(cls, text, name="spec.toml"):
        """The hand of spec text read as if from the file ``name``."""
        return cls(_strata.Hand.from_toml(text, name))

    @property
    def name(self):
        return self._native.name

    @property
    def fingers(self):
        return self._native.fingers

    @property
    def joints(self):
        return self._native.joints

    @property
    def joint_servos(self):
        """Whether the MuJoCo model drives the fingers at their joints (send
        ``Trajectory.feedback_joint_targets``) rather than at their fingertips."""
        return self._native.joint_servos

    def plan(self, task=None):
        """Plan ``task`` — ``(axis, angle, subsegments)``: turn the object by ``angle`` about
        ``axis`` in that many subsegments — or by default the spec's ``[task]`` (:class:`Plan`)."""
        return Plan(self._native.plan(_task(task)))

    def contacts_at(self, tips, rotation, position, guess):
        """Every finger's contact ``(u, v)`` measured from its fingertip sphere's centre ``tips``
        (world, F × 3) with the object at ``rotation`` (3 × 3) and ``position``, found from
        ``guess`` (the plan's contacts, F × 2): what ``replan`` starts from once the contacts
        have slipped off the plan's."""
        t = np.asarray(tips, dtype=float).tolist()
        r = np.asarray(rotation, dtype=float).tolist()
        g = np.asarray(guess, dtype=float).tolist()
        return np.array(self._native.contacts_at(t, r, [float(v) for v in position], g))

    def replan(self, subsegment, rotation, position, contacts, joints=None, task=None):
        """Re-plan the rest of ``task`` (default: the spec's) from a measured state: from
        ``subsegment`` (0-based) on, with the object at ``rotation`` (3 × 3) and ``position``,
        the fingers' contacts ``(u, v)`` (F × 2) and, where given, the hand's ``joints`` (per
        finger its angles: the re-plan keeps that inverse-kinematics branch)."""
        r = np.asarray(rotation, dtype=float).tolist()
        c = np.asarray(contacts, dtype=float).tolist()
        p = [float(v) for v in position]
        q = None if joints is None else [[float(v) for v in f] for f in joints]
        return Plan(self._native.replan(int(subsegment), r, p, c, q, _task(task)))


def _task(task):
    if task is None:
        return None
    axis, angle, subsegments = task
    return ([float(v) for v in axis], float(angle), int(subsegments))
