r"""The 5-DOF Lynxmotion-style arm of Part I: forward and inverse kinematics.

Conventions (stated once, kept everywhere)
------------------------------------------
* Lengths in millimetres, angles in radians.
* Joint vector ``q = [theta1, theta2, theta3, theta4, theta5]``: base yaw,
  shoulder, elbow, wrist pitch, wrist roll (report section 1.1).
* Frames follow Craig's modified DH convention with the parameters of
  Table 1; the *end of the chain* is the origin of frame {5}.
* Pose ``[x, y, z, psi, mu]``: the position of the end of the chain in frame
  {0} (Eqs. 4-5), the pitch ``psi = theta2 + theta3 + theta4`` and the roll
  ``mu = theta5`` (Eq. 6).

The numeric forward kinematics is generated from the symbolic chain product
with :func:`sympy.lambdify`, so the equation shown in the notebook and the
numbers computed from it cannot drift apart.
"""

from dataclasses import dataclass, field
from functools import cache

import numpy as np
import sympy as sp

from ._check import choice, finite_array
from .angles import wrap_unchecked as wrap
from .errors import Unreachable
from .mdh import cumulative, mdh_transform

__all__ = ["Lynxmotion", "THETA", "DIMENSIONS", "BRANCHES"]

#: Joint symbols theta1..theta5.
THETA = sp.symbols("theta1:6", real=True)
#: Dimension symbols d1, L1, L2, L3 (mm).
DIMENSIONS = sp.symbols("d1 L1 L2 L3", positive=True)
#: Order of the inverse-kinematics branches returned by :meth:`Lynxmotion.ik_all`.
BRANCHES = (("front", "up"), ("front", "down"), ("back", "up"), ("back", "down"))

_TWO_PI = 2 * np.pi
_ANGLE_TOL = 1e-9  # rad, slack on joint-range boundaries


def _mdh_rows(d1, L1, L2, L3, right_angle):
    """Rows (alpha_{n-1}, a_{n-1}, d_n) of Table 1 for n = 1..5."""
    return [(0, 0, d1), (right_angle, 0, 0), (0, L1, 0), (0, L2, 0), (right_angle, 0, L3)]


@cache
def _symbolic_chain():
    """Frame-0 transforms of frames 1..5 in the joint and dimension symbols."""
    rows = _mdh_rows(*DIMENSIONS, right_angle=sp.pi / 2)
    links = [mdh_transform(alpha, a, theta, d) for (alpha, a, d), theta in zip(rows, THETA)]
    return cumulative(links)


@cache
def _symbolic_position():
    """Position column of T05, trigonometrically simplified (Eq. 6 in general dimensions)."""
    T05 = _symbolic_chain()[-1]
    return sp.Matrix([sp.trigsimp(T05[i, 3]) for i in range(3)])


@cache
def _position_function():
    """Numeric position of the end of the chain, lambdified from the symbolic T05 (Eq. 5)."""
    return sp.lambdify((*THETA, *DIMENSIONS), list(_symbolic_position()), modules="numpy", cse=True)


def _fmt(values):
    """A short, readable rendering of a vector for error messages."""
    return "[" + ", ".join(f"{v:.6g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


def _default_limits():
    inf = np.inf
    return ((0.0, _TWO_PI), (0.0, np.pi), (0.0, _TWO_PI), (0.0, _TWO_PI), (-inf, inf))


@dataclass(frozen=True)
class Lynxmotion:
    r"""The 5-DOF arm of Part I in Craig's modified DH convention (Table 1).

    ==========  =================  ==============  ===========  ============
    joint n     :math:`a_{n-1}`    :math:`\alpha_{n-1}`  :math:`d_n`  :math:`\theta_n`
    ==========  =================  ==============  ===========  ============
    1           0                  0               d1           theta1
    2           0                  90 deg          0            theta2
    3           L1                 0               0            theta3
    4           L2                 0               0            theta4
    5           0                  90 deg          L3           theta5
    ==========  =================  ==============  ===========  ============

    :math:`{}^0_5T = {}^0_1T\,{}^1_2T\,{}^2_3T\,{}^3_4T\,{}^4_5T` (Eq. 3), each factor
    from :func:`kin.mdh.mdh_transform` (Eq. 2).

    Parameters
    ----------
    d1, L1, L2, L3 : float
        Base height, upper arm, forearm and wrist offset (mm). The defaults
        are the values that Eq. 6 and Table 1 use. ``L1`` and ``L2`` must be
        positive, ``d1`` and ``L3`` non-negative.
    limits : tuple of 5 (low, high) pairs, optional
        Joint ranges (rad), from section 1.3: theta1, theta3, theta4 in
        [0, 2 pi], theta2 in [0, pi], theta5 unlimited. Angles are compared
        modulo 2 pi (see :meth:`within_limits`).

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.fk([0, 0, 0, 0, 0])            # arm stretched along x, wrist offset down
    array([600.,   0., -50.,   0.,   0.])
    """

    d1: float = 100.0
    L1: float = 300.0
    L2: float = 300.0
    L3: float = 150.0
    limits: tuple = field(default_factory=_default_limits)

    def __post_init__(self):
        for name in ("d1", "L1", "L2", "L3"):
            value = getattr(self, name)
            if not isinstance(value, (int, float, np.floating, np.integer)) or not np.isfinite(value):
                raise ValueError(f"{name} must be a finite number of mm, got {value!r}")
            positive = name in ("L1", "L2")
            if value < 0 or (positive and value == 0):
                bound = "> 0" if positive else ">= 0"
                raise ValueError(f"{name} must be {bound} mm, got {value}")
        lim = np.asarray(self.limits, dtype=float)
        if lim.shape != (5, 2) or np.isnan(lim).any() or np.any(lim[:, 0] > lim[:, 1]):
            raise ValueError(f"limits must be 5 (low, high) pairs with low <= high, got {self.limits!r}")

    # ------------------------------------------------------------------ helpers
    @property
    def dimensions(self):
        """``(d1, L1, L2, L3)`` in mm."""
        return (float(self.d1), float(self.L1), float(self.L2), float(self.L3))

    def dh_table(self):
        """Rows of Table 1 as dicts with keys ``n, a, alpha, d, theta_offset`` (mm, rad)."""
        rows = _mdh_rows(*self.dimensions, right_angle=np.pi / 2)
        return [{"n": n, "alpha": float(al), "a": float(a), "d": float(d)} for n, (al, a, d) in enumerate(rows, 1)]

    @staticmethod
    def _joints(q):
        q = finite_array(q, "q", last=5, ndim=(1, 2))
        return q

    @staticmethod
    def _poses(pose):
        return finite_array(pose, "pose", last=5, ndim=(1, 2))

    # ------------------------------------------------------------ forward
    def fk(self, q):
        r"""Forward kinematics: pose of the end of the chain (Eqs. 4-6).

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles theta1..theta5 (rad).

        Returns
        -------
        pose : ndarray, shape (5,) or (N, 5)
            ``[x, y, z, psi, mu]``: position of the origin of frame {5} in
            frame {0} (mm), ``psi = theta2 + theta3 + theta4`` and
            ``mu = theta5`` (rad, not wrapped, exactly as Eq. 6).

        Raises
        ------
        ValueError
            If ``q`` does not have 5 entries along its last axis or is not finite.

        Examples
        --------
        >>> arm = Lynxmotion(L3=0.0)
        >>> arm.fk([0.4636, -0.3717, 0.7435, -0.3717, 0.0]).round(4).tolist()   # Table 3 -> Table 4, K0
        [500.0109, 249.9757, 100.028, 0.0001, 0.0]
        """
        q = self._joints(q)
        t = np.moveaxis(q, -1, 0)
        out = np.empty(q.shape)
        x, y, z = _position_function()(*t, *self.dimensions)
        out[..., 0], out[..., 1], out[..., 2] = x, y, z
        out[..., 3] = t[1] + t[2] + t[3]
        out[..., 4] = t[4]
        return out

    def transforms(self, q):
        """Frame-0 transforms of the joint frames {1}..{5}, for drawing.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        T : ndarray, shape (5, 4, 4) or (N, 5, 4, 4)
            ``T[..., i, :, :]`` is the pose of frame {i+1} in frame {0} (mm).

        Examples
        --------
        >>> T = Lynxmotion().transforms([0, 0, 0, 0, 0])
        >>> T[:, :3, 3].round(9) + 0.0         # origins of frames 1..5
        array([[  0.,   0., 100.],
               [  0.,   0., 100.],
               [300.,   0., 100.],
               [600.,   0., 100.],
               [600.,   0., -50.]])
        """
        q = self._joints(q)
        rows = np.array(_mdh_rows(*self.dimensions, right_angle=np.pi / 2))
        links = mdh_transform(rows[:, 0], rows[:, 1], q, rows[:, 2])
        return cumulative(links)

    def symbolic_fk(self, symbolic_dimensions=False):
        r"""The symbolic transform :math:`{}^0_5T` (Eq. 3) as a sympy matrix.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols; otherwise substitute this
            arm's dimensions as exact numbers.

        Returns
        -------
        sympy.Matrix, shape (4, 4)
            In the symbols :data:`THETA` (and :data:`DIMENSIONS`).

        Examples
        --------
        >>> T = Lynxmotion().symbolic_fk()
        >>> t1, t2, t3, t4, t5 = THETA
        >>> x_eq6 = 150 * sp.cos(t1) * (sp.sin(t2 + t3 + t4) + 2 * sp.cos(t2 + t3) + 2 * sp.cos(t2))
        >>> sp.simplify(T[0, 3] - x_eq6)
        0
        """
        T = _symbolic_chain()[-1]
        if symbolic_dimensions:
            return T
        return T.subs({s: sp.nsimplify(v) for s, v in zip(DIMENSIONS, self.dimensions)})

    def symbolic_position(self, symbolic_dimensions=False):
        r"""The position of the end of the chain, simplified: Eq. 6 for general dimensions.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols.

        Returns
        -------
        sympy.Matrix, shape (3, 1)

        Examples
        --------
        >>> Lynxmotion().symbolic_position(symbolic_dimensions=True)[2]
        L1*sin(theta2) + L2*sin(theta2 + theta3) - L3*cos(theta2 + theta3 + theta4) + d1
        """
        p = _symbolic_position()
        if symbolic_dimensions:
            return p
        return p.subs({s: sp.nsimplify(v) for s, v in zip(DIMENSIONS, self.dimensions)})

    def symbolic_transforms(self):
        """Symbolic frame-0 transforms of frames {1}..{5} (list of sympy matrices, Eq. 3)."""
        return list(_symbolic_chain())

    # ----------------------------------------------------------- workspace
    def sample_workspace(self, n, rng=None, return_q=False):
        """Positions of the end of the chain for ``n`` random joint vectors within the ranges.

        Parameters
        ----------
        n : int
            Number of samples (>= 0).
        rng : int or numpy.random.Generator, optional
            Seed or generator, for reproducible clouds.
        return_q : bool
            Also return the joint samples.

        Returns
        -------
        points : ndarray, shape (n, 3)
            Positions (mm) in frame {0}.
        q : ndarray, shape (n, 5)
            The joint samples (rad), uniform in each range (theta5 in
            [-pi, pi] when unlimited), only if ``return_q``.

        Examples
        --------
        >>> pts = Lynxmotion().sample_workspace(1000, rng=0)
        >>> pts.shape, bool(np.all(np.linalg.norm(pts - [0, 0, 100], axis=1) <= 750 + 1e-9))
        ((1000, 3), True)
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"n must be a non-negative integer, got {n!r}")
        rng = np.random.default_rng(rng)
        lim = np.asarray(self.limits, dtype=float)
        lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -np.pi)
        hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.pi)
        q = lo + (hi - lo) * rng.random((int(n), 5))
        pts = self.fk(q)[:, :3]
        return (pts, q) if return_q else pts

    def within_limits(self, q):
        """Whether joint vectors lie within the joint ranges.

        Angles are compared modulo 2 pi with a slack of 1e-9 rad: a servo
        angle of -30 deg is the same as 330 deg, so a range of 360 deg admits
        every angle and only theta2 in [0, pi] actually restricts the arm.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        bool or ndarray of bool, shape (N,)

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> arm.within_limits([[0, 0.5, -1, 2, 0], [0, -0.3717, 0.7435, -0.3717, 0]])
        array([ True, False])
        """
        return self._in_limits(self._joints(q))

    def _in_limits(self, q):
        """:meth:`within_limits` for a checked array of shape (..., 5)."""
        lim = np.asarray(self.limits, dtype=float)
        lo, hi = lim[:, 0], lim[:, 1]
        full = (hi - lo) >= _TWO_PI - _ANGLE_TOL
        lo_f = np.where(full, 0.0, lo)
        a = lo_f + np.mod(q - lo_f, _TWO_PI)  # representative in [lo, lo + 2 pi)
        ok = (a <= np.where(full, np.inf, hi) + _ANGLE_TOL) | (a >= lo_f + _TWO_PI - _ANGLE_TOL)
        ok = ok | full
        return np.all(ok, axis=-1)

    # ------------------------------------------------------------ inverse
    def _planar(self, P, sigma):
        """Wrist-centre target in the arm plane for shoulder sign ``sigma`` (corrected Eq. 9).

        The FK of Eq. 6 places the end of the chain at ``L3 (sin psi, -cos psi)``
        from the wrist centre (joint 4) in the arm plane, so the wrist centre
        is the end point minus that offset. ``u`` is measured along
        ``(cos theta1, sin theta1)``, ``v`` upwards from the shoulder.
        """
        d1, L1, L2, L3 = self.dimensions
        rho = np.hypot(P[..., 0], P[..., 1])
        u = sigma * rho - L3 * np.sin(P[..., 3])
        v = P[..., 2] - d1 + L3 * np.cos(P[..., 3])
        return u, v

    def _reach_tol(self):
        # rounding slack on the reach limits: 1e-12 of the reach, far below the 1e-9 mm round-trip target
        return 1e-12 * (self.L1 + self.L2)

    def _solve(self, P, branch):
        """One branch (index into :data:`BRANCHES`) for poses ``P`` of shape (N, 5).

        Returns
        -------
        q : ndarray, shape (N, 5)
            Joint angles wrapped to (-pi, pi]; NaN rows where out of reach.
        single : ndarray of bool, shape (N,)
            Elbow stretched or folded: both elbow branches coincide.
        """
        d1, L1, L2, L3 = self.dimensions
        tol = self._reach_tol()
        shoulder, elbow = BRANCHES[branch]
        sigma = 1.0 if shoulder == "front" else -1.0
        u, v = self._planar(P, sigma)
        D = np.hypot(u, v)
        outer, inner = L1 + L2, abs(L1 - L2)
        ok = (D <= outer + tol) & (D >= inner - tol)
        # Elbow from tan^2(theta3/2) = ((L1+L2)^2 - D^2) / (D^2 - (L1-L2)^2), both factored so that
        # neither a stretched nor a folded elbow loses digits (acos of the law of cosines would).
        num = np.where(outer - D <= tol, 0.0, (outer - D) * (outer + D))
        den = np.where(D - inner <= tol, 0.0, (D - inner) * (D + inner))
        num, den = np.maximum(num, 0.0), np.maximum(den, 0.0)
        total = num + den  # = 4 L1 L2 away from the clamps
        c3 = (den - num) / total
        s3 = (-sigma if elbow == "up" else sigma) * 2.0 * np.sqrt(num * den) / total
        t3 = np.arctan2(s3, c3)
        k1, k2 = L1 + L2 * c3, L2 * s3
        t2 = np.arctan2(k1 * v - k2 * u, k1 * u + k2 * v)  # atan2(v, u) - atan2(k2, k1)
        t2 = np.where(D <= tol, np.pi / 2, t2)  # wrist on the shoulder (L1 = L2): theta2 free, upper arm up
        # on the base axis atan2(0, 0) = 0: theta1 := 0 with the front shoulder, pi with the back one
        t1 = np.arctan2(P[:, 1], P[:, 0]) + (0.0 if sigma > 0 else np.pi)
        q = np.stack([t1, t2, t3, P[:, 3] - t2 - t3, P[:, 4]], axis=-1)
        q = np.where(ok[:, None], wrap(q), np.nan)
        return q, ok & ((num == 0.0) | (den == 0.0))

    def _branches(self, P):
        """All four branches for poses ``P`` of shape (N, 5).

        Returns
        -------
        S : ndarray, shape (N, 4, 5)
            Solutions in the order of :data:`BRANCHES`, wrapped to (-pi, pi];
            NaN rows where the branch cannot reach.
        dup : ndarray of bool, shape (N, 4)
            True where a branch repeats the one before it (elbow stretched or
            folded: "down" repeats "up").
        """
        solved = [self._solve(P, b) for b in range(len(BRANCHES))]  # four branches, not a loop over poses
        S = np.stack([q for q, _ in solved], axis=1)
        dup = np.stack([single & (b % 2 == 1) for b, (_, single) in enumerate(solved)], axis=1)
        return S, dup

    def _reach_message(self, pose, shoulder="front"):
        """Why ``pose`` cannot be reached with the given shoulder (for Unreachable)."""
        d1, L1, L2, L3 = self.dimensions
        u, v = self._planar(np.asarray(pose, float), 1.0 if shoulder == "front" else -1.0)
        D = float(np.hypot(u, v))
        where = f"pose {_fmt(pose)}"
        if D > L1 + L2:
            return (f"{where}: wrist centre is {D - (L1 + L2):.6g} mm beyond the reach L1 + L2 = {L1 + L2:g} mm "
                    f"of the shoulder (distance {D:.6g} mm, {shoulder} shoulder)")
        return (f"{where}: wrist centre is {abs(L1 - L2) - D:.6g} mm closer than |L1 - L2| = {abs(L1 - L2):g} mm "
                f"to the shoulder (distance {D:.6g} mm, {shoulder} shoulder)")

    def ik_all(self, pose):
        """Every inverse-kinematics solution of one pose (corrected Eqs. 8-18).

        Parameters
        ----------
        pose : array_like, shape (5,)
            ``[x, y, z, psi, mu]`` (mm, rad).

        Returns
        -------
        q : ndarray, shape (k, 5), 0 <= k <= 4
            The distinct solutions in the order front/up, front/down,
            back/up, back/down (:data:`BRANCHES`), angles wrapped to
            (-pi, pi]. A stretched or folded elbow gives one solution per
            shoulder, not two copies. An unreachable pose gives shape (0, 5).
            Two degenerate cases have a continuum of solutions, of which one
            representative is returned: when the end of the chain is on the
            base axis theta1 is free (the front solution takes theta1 = 0,
            the back one theta1 = pi); when L1 = L2 and the wrist centre sits
            on the shoulder theta2 is free (theta2 = pi/2, upper arm up).

        Examples
        --------
        >>> arm = Lynxmotion(L3=0.0)
        >>> np.round(arm.ik_all([500, 250, 100, 0, 0]), 4)      # K0 of Table 2
        array([[ 0.4636,  0.3717, -0.7435,  0.3717,  0.    ],
               [ 0.4636, -0.3717,  0.7435, -0.3717,  0.    ],
               [-2.6779,  2.7698,  0.7435,  2.7698,  0.    ],
               [-2.6779, -2.7698, -0.7435, -2.7698,  0.    ]])
        """
        P = self._poses(pose)
        if P.ndim != 1:
            raise ValueError(f"ik_all takes one pose of shape (5,), got shape {P.shape}; use ik for batches")
        S, dup = self._branches(P[None])
        keep = ~np.isnan(S[0, :, 0]) & ~dup[0]
        return S[0, keep]

    def ik(self, pose, elbow="up", shoulder="front", *, near=None, limits=False):
        """One inverse-kinematics solution per pose, vectorised over a batch.

        Parameters
        ----------
        pose : array_like, shape (5,) or (N, 5)
            ``[x, y, z, psi, mu]`` (mm, rad).
        elbow : {"up", "down"}
            "up": the elbow above the line from shoulder to wrist centre
            (theta3 <= 0 with the front shoulder); "down": below it, the
            branch of the report's Eq. 19 and Table 3.
        shoulder : {"front", "back"}
            "front": theta1 = atan2(y, x); "back": theta1 + pi, reaching
            over the back.
        near : array_like, shape (5,) or (N, 5), optional
            Previous joint vector(s). If given, the solution nearest to it
            (sum of squared wrapped angle differences) is returned instead of
            the named branch, with each angle the representative nearest to
            ``near`` so that a path has no 2 pi jumps.
        limits : bool
            Only accept solutions within the joint ranges: the named branch
            if it is within them, otherwise the first of :data:`BRANCHES`
            that is (with ``near``: the nearest one within them).

        Returns
        -------
        q : ndarray, shape (5,) or (N, 5)
            Joint angles (rad), wrapped to (-pi, pi] unless ``near`` is given.
            For a batch, rows that cannot be solved are NaN.

        Raises
        ------
        kin.Unreachable
            For a single pose that cannot be reached (the message says by how
            many mm), or has no solution within the joint ranges.
        ValueError
            For NaN, inf, a wrong shape or an unknown branch name.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> q = arm.ik([400, 100, 250, 0.3, 0.1])
        >>> bool(np.allclose(arm.fk(q), [400, 100, 250, 0.3, 0.1], atol=1e-9))
        True
        >>> arm.ik([900, 0, 100, 0, 0])
        Traceback (most recent call last):
        ...
        kin.errors.Unreachable: pose [900, 0, 100, 0, 0]: wrist centre is 312.414 mm beyond the reach ... 600 mm ...
        """
        choice(elbow, "elbow", ("up", "down"))
        choice(shoulder, "shoulder", ("front", "back"))
        P = self._poses(pose)
        single = P.ndim == 1
        P2 = P[None] if single else P
        first = BRANCHES.index((shoulder, elbow))
        if near is None and not limits:  # one named branch: solve only that one
            q, _ = self._solve(P2, first)
            if single:
                if np.isnan(q[0, 0]):
                    raise Unreachable(self._reach_message(P, shoulder))
                return q[0]
            return q
        S, _ = self._branches(P2)
        valid = ~np.isnan(S[..., 0])
        if limits:
            valid &= self._in_limits(np.nan_to_num(S))
        if near is not None:
            q0 = self._joints(near)
            q0 = np.broadcast_to(q0, P2.shape) if q0.ndim == 1 else q0
            if q0.shape != P2.shape:
                raise ValueError(f"near must have shape (5,) or {P2.shape}, got {q0.shape}")
            diff = wrap(S - q0[:, None, :])
            pick = np.argmin(np.where(valid, np.sum(diff**2, axis=-1), np.inf), axis=1)
            q = q0 + np.take_along_axis(diff, pick[:, None, None], axis=1)[:, 0]
        else:
            order = np.array([first] + [b for b in range(4) if b != first])  # named branch first
            pick = order[np.argmax(valid[:, order], axis=1)]
            q = np.take_along_axis(S, pick[:, None, None], axis=1)[:, 0]
        found = valid[np.arange(len(P2)), pick]
        q = np.where(found[:, None], q, np.nan)
        if single:
            if not found[0]:
                raise Unreachable(self._why_not(P, shoulder, limits, S[0]))
            return q[0]
        return q

    def _why_not(self, pose, shoulder, limits, solutions):
        if limits and not np.all(np.isnan(solutions[:, 0])):
            deg = np.degrees(self.limits[1])
            t2 = ", ".join(f"{a:.4f}" for a in solutions[~np.isnan(solutions[:, 0]), 1])
            return (f"pose {_fmt(pose)} is reachable but no solution lies within "
                    f"the joint ranges (theta2 in [{deg[0]:g}, {deg[1]:g}] deg; the solutions have theta2 = {t2} rad)")
        return self._reach_message(pose, shoulder)

    def ik_path(self, poses, q0=None, *, elbow="up", shoulder="front"):
        """Inverse kinematics along a path, keeping one branch without jumps.

        Each sample takes the solution nearest to the one chosen at the
        sample before (the same rule as ``ik(..., near=...)``), starting from
        the solution nearest to ``q0`` or, without ``q0``, from the named
        branch. The sequential choice is computed without a loop over the
        samples: the per-step "nearest successor" maps on the four branches
        are composed with a parallel prefix scan (log2 N numpy steps).

        Parameters
        ----------
        poses : array_like, shape (N, 5)
            Poses along the path (mm, rad).
        q0 : array_like, shape (5,), optional
            Joint vector the path starts from.
        elbow, shoulder : str
            Starting branch when ``q0`` is not given.

        Returns
        -------
        q : ndarray, shape (N, 5)
            Joint angles (rad), unwrapped along the path (continuous), with
            NaN rows where a sample cannot be reached.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> line = np.linspace([450, -100, 150, 0, 0], [450, 100, 150, 0, 0], 5)
        >>> q = arm.ik_path(line)
        >>> bool(np.allclose(arm.fk(q)[:, :3], line[:, :3], atol=1e-9))
        True
        """
        choice(elbow, "elbow", ("up", "down"))
        choice(shoulder, "shoulder", ("front", "back"))
        P = self._poses(poses)
        if P.ndim != 2:
            raise ValueError(f"poses must have shape (N, 5), got {P.shape}")
        n = len(P)
        if n == 0:
            return np.empty((0, 5))
        S, _ = self._branches(P)
        valid = ~np.isnan(S[..., 0])
        if q0 is None:
            start = BRANCHES.index((shoulder, elbow))
            start = start if valid[0, start] else int(np.argmax(valid[0]))
        else:
            q0 = self._joints(q0)
            cost0 = np.where(valid[0], np.sum(wrap(S[0] - q0) ** 2, axis=-1), np.inf)
            start = int(np.argmin(cost0))
        # nxt[i, a]: branch at sample i+1 nearest to branch a at sample i
        step = np.sum(wrap(S[:-1, :, None, :] - S[1:, None, :, :]) ** 2, axis=-1)
        step = np.where(valid[1:, None, :], np.nan_to_num(step, nan=np.inf), np.inf)
        maps = np.argmin(step, axis=2)
        offset = 1
        while offset < len(maps):  # Hillis-Steele scan: maps[i] <- maps[i] o maps[i - offset]
            composed = np.take_along_axis(maps[offset:], maps[:-offset], axis=1)
            maps = np.concatenate([maps[:offset], composed])
            offset *= 2
        branch = np.concatenate([[start], maps[:, start]]) if n > 1 else np.array([start])
        q = S[np.arange(n), branch]
        if not np.isnan(q).any():
            q = np.unwrap(q, axis=0)
            if q0 is not None:  # start from the representative nearest to q0
                q += q0 + wrap(q[0] - q0) - q[0]
        return q
