r"""The planar 3-RRR parallel robot of Part II: IK, DK, exact workspace, singularities.

Geometry (as in the report's code, Appendices F-G)
--------------------------------------------------
* Base frame {B} at the centre of the base triangle; base joints
  ``B_i = R (cos phi_i, sin phi_i)`` with ``phi_i = 90, 210, 330 deg``.
* Platform frame {C} at ``(X_c, Y_c)``, turned by ``alpha``; platform joints
  ``P_i = C + r (cos(alpha + phi_i), sin(alpha + phi_i))``.
* Leg i: the actuated link ``S_A`` from ``B_i`` at the angle ``theta_i``
  (measured from the x axis of {B}) to the elbow ``E_i``, then the passive
  link ``L`` from ``E_i`` to ``P_i``.

Lengths in mm, angles in rad. Each leg has two elbow positions, so a pose
has up to 2**3 = 8 *working modes*, named by one sign per leg: ``"+"`` puts
the elbow counter-clockwise of the line from ``B_i`` to ``P_i``
(``theta_i = atan2(P_i - B_i) + beta_i``), ``"-"`` clockwise.
"""

from dataclasses import dataclass
from itertools import product

import numpy as np

from ._check import choice, finite_array
from .angles import wrap_unchecked as wrap
from .errors import Unreachable

__all__ = ["Planar3RRR", "MODES", "PHI"]

#: Angular positions of the joints on the base and platform circles (rad).
PHI = np.radians([90.0, 210.0, 330.0])
#: The eight working modes, one elbow sign per leg.
MODES = tuple("".join(s) for s in product("+-", repeat=3))

_ROTATION_TOL = 1e-12


def _modes_signs():
    return np.array([[1.0 if c == "+" else -1.0 for c in m] for m in MODES])


@dataclass(frozen=True)
class Planar3RRR:
    r"""Planar 3-RRR parallel robot (report Part II, Table 5).

    Parameters
    ----------
    SA : float
        Length of the actuated (upper) link :math:`S_A` (mm).
    L : float
        Length of the passive (lower) link (mm).
    R : float
        Radius of the base circle through the base joints (mm).
    r : float
        Radius of the platform circle through the platform joints (mm).

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> theta = robot.ik(50.0, 50.0, np.radians(30), mode="+++")
    >>> bool(np.allclose(robot.leg_lengths(50.0, 50.0, np.radians(30), theta), robot.L))
    True
    """

    SA: float = 170.0
    L: float = 130.0
    R: float = 290.0
    r: float = 130.0

    def __post_init__(self):
        for name in ("SA", "L", "R", "r"):
            value = getattr(self, name)
            if not isinstance(value, (int, float, np.integer, np.floating)) or not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be a positive, finite length in mm, got {value!r}")

    # -------------------------------------------------------------- geometry
    @property
    def base_joints(self):
        """Base joints :math:`B_i` in {B}, shape (3, 2) (mm)."""
        return self.R * np.stack([np.cos(PHI), np.sin(PHI)], axis=-1)

    def platform_joints(self, x, y, alpha):
        """Platform joints :math:`P_i` in {B} (Eqs. 34-38), shape (..., 3, 2) (mm).

        Parameters
        ----------
        x, y : array_like
            Centre :math:`(X_c, Y_c)` of the platform (mm).
        alpha : array_like
            Orientation of the platform (rad). The three broadcast together.
        """
        x, y, alpha = self._pose(x, y, alpha)
        ang = alpha[..., None] + PHI
        return np.stack([x[..., None] + self.r * np.cos(ang), y[..., None] + self.r * np.sin(ang)], axis=-1)

    def elbows(self, theta):
        """Elbow joints :math:`E_i = B_i + S_A (\\cos\\theta_i, \\sin\\theta_i)`, shape (..., 3, 2) (mm)."""
        theta = finite_array(theta, "theta", last=3)
        return self.base_joints + self.SA * np.stack([np.cos(theta), np.sin(theta)], axis=-1)

    def leg_lengths(self, x, y, alpha, theta):
        """Distances :math:`|P_i - E_i|` (mm), shape (..., 3): equal to ``L`` on a consistent pose."""
        return np.linalg.norm(self.platform_joints(x, y, alpha) - self.elbows(theta), axis=-1)

    @staticmethod
    def _pose(x, y, alpha, broadcast=True):
        """Checked pose arrays, alpha wrapped; broadcast to one shape unless ``broadcast`` is False."""
        x, y, alpha = (finite_array(v, n) for v, n in zip((x, y, alpha), ("x", "y", "alpha")))
        try:
            np.broadcast_shapes(x.shape, y.shape, alpha.shape)
        except ValueError as exc:
            raise ValueError(f"x, y, alpha must broadcast together, got shapes {x.shape}, {y.shape}, "
                             f"{alpha.shape}") from exc
        alpha = wrap(alpha)
        return tuple(np.broadcast_arrays(x, y, alpha)) if broadcast else (x, y, alpha)

    def _legs(self, x, y, alpha):
        """Vectors ``d_i = P_i - B_i`` (..., 3, 2) and their lengths (..., 3)."""
        d = self.platform_joints(x, y, alpha) - self.base_joints
        return d, np.hypot(d[..., 0], d[..., 1])

    def _tol(self):
        return 1e-12 * (self.SA + self.L)

    # ---------------------------------------------------------------- inverse
    def reachable(self, x, y, alpha):
        """Whether every leg reaches its platform joint: ``|S_A - L| <= |P_i - B_i| <= S_A + L``.

        Vectorised over arrays of any matching (broadcastable) shape.

        Returns
        -------
        ndarray of bool, the broadcast shape of the inputs

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.reachable([0.0, 50.0, 400.0], 0.0, 0.0)
        array([ True,  True, False])
        """
        x, y, alpha = self._pose(x, y, alpha, broadcast=False)  # a scalar alpha stays scalar: 6 trig calls, not 6e6
        tol = self._tol()
        hi2, lo2 = (self.SA + self.L + tol) ** 2, max(abs(self.SA - self.L) - tol, 0.0) ** 2
        shape = np.broadcast_shapes(x.shape, y.shape, alpha.shape)
        ok = np.ones(shape, dtype=bool)
        for (bx, by), phi in zip(self.base_joints, PHI):  # three legs; squared distances, no square roots
            dx = x + (self.r * np.cos(alpha + phi) - bx)
            dy = y + (self.r * np.sin(alpha + phi) - by)
            n2 = dx * dx + dy * dy
            ok &= (n2 <= hi2) & (n2 >= lo2)
        return ok

    def _solve(self, x, y, alpha):
        """Both elbow angles of every leg: theta (..., 3, 2) for signs (+, -), and the reach mask (..., 3)."""
        d, n = self._legs(x, y, alpha)
        a, c, tol = self.SA, self.L, self._tol()
        ok = (n <= a + c + tol) & (n >= abs(a - c) - tol)
        # angle beta at B_i between the leg and S_A: tan^2(beta/2) = (c-a+n)(c+a-n) / ((a+n-c)(a+n+c)), factored
        num = np.maximum(np.where(a + c - n <= tol, 0.0, (c - a + n) * (c + a - n)), 0.0)
        den = np.maximum(np.where(n - abs(a - c) <= tol, 0.0, (a + n - c) * (a + n + c)), 0.0)
        beta = 2.0 * np.arctan2(np.sqrt(num), np.sqrt(den))
        direction = np.arctan2(d[..., 1], d[..., 0])
        theta = wrap(direction[..., None] + np.stack([beta, -beta], axis=-1))
        return theta, ok

    def _unreachable(self, x, y, alpha):
        """The Unreachable error for one pose, naming each leg that fails and by how many mm."""
        _, n = self._legs(x, y, alpha)
        parts = []
        for i, ni in enumerate(np.asarray(n).ravel(), start=1):
            if ni > self.SA + self.L + self._tol():
                parts.append(f"leg {i}: |P{i} - B{i}| = {ni:.6g} mm exceeds S_A + L = {self.SA + self.L:g} mm "
                             f"by {ni - self.SA - self.L:.6g} mm")
            elif ni < abs(self.SA - self.L) - self._tol():
                parts.append(f"leg {i}: |P{i} - B{i}| = {ni:.6g} mm is {abs(self.SA - self.L) - ni:.6g} mm "
                             f"short of |S_A - L| = {abs(self.SA - self.L):g} mm")
        pose = ", ".join(f"{float(np.asarray(v)):g}" for v in (x, y, alpha))
        return Unreachable(f"pose ({pose}): " + "; ".join(parts))

    def ik_all(self, x, y, alpha):
        """Actuated angles of all 8 working modes of one pose (corrected Eqs. 41-47).

        Parameters
        ----------
        x, y : float
            Platform centre (mm).
        alpha : float
            Platform orientation (rad); wrapped to (-pi, pi].

        Returns
        -------
        theta : ndarray, shape (8, 3)
            Row k is working mode ``MODES[k]``; angles in (-pi, pi]. A leg at
            full stretch or fold has one elbow position, so some rows repeat.

        Raises
        ------
        kin.Unreachable
            Naming each leg that cannot reach and by how many mm.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.ik_all(50.0, 50.0, np.radians(30)).shape
        (8, 3)
        >>> robot.ik_all(300.0, 0.0, 0.0)
        Traceback (most recent call last):
        ...
        kin.errors.Unreachable: pose (300, 0, 0): leg 1: |P1 - B1| = 340 mm exceeds S_A + L = 300 mm by 40 mm; ...
        """
        x, y, alpha = self._pose(x, y, alpha)
        if x.ndim:
            raise ValueError(f"ik_all takes one pose (scalars), got shape {x.shape}; use ik for arrays")
        theta, ok = self._solve(x, y, alpha)
        if not ok.all():
            raise self._unreachable(x, y, alpha)
        pick = (_modes_signs() < 0).astype(int)  # column 0 is "+", 1 is "-"
        return theta[np.arange(3), pick]

    def ik(self, x, y, alpha, mode="+++"):
        """Actuated angles of one working mode, vectorised over arrays of poses.

        Parameters
        ----------
        x, y, alpha : array_like
            Platform centre (mm) and orientation (rad), broadcast together.
        mode : str
            One of :data:`MODES`, e.g. ``"+-+"`` (one elbow sign per leg).

        Returns
        -------
        theta : ndarray, shape (..., 3)
            Angles (rad) in (-pi, pi]; for arrays, NaN rows where a leg cannot reach.

        Raises
        ------
        kin.Unreachable
            For a single pose that a leg cannot reach.
        ValueError
            For an unknown mode or non-finite input.
        """
        choice(mode, "mode", MODES)
        theta, ok = self._solve(x, y, alpha)
        pick = np.array([0 if c == "+" else 1 for c in mode])
        out = np.take_along_axis(theta, np.broadcast_to(pick[:, None], theta.shape[:-1] + (1,)), axis=-1)[..., 0]
        reach = ok.all(axis=-1)
        if out.ndim == 1:
            if not reach:
                raise self._unreachable(x, y, alpha)
            return out
        return np.where(reach[..., None], out, np.nan)

    # ----------------------------------------------------------------- direct
    def fk(self, theta):
        """Direct kinematics: every assembly mode of the platform for given actuated angles.

        Method: for a fixed orientation ``alpha`` the three loop equations
        ``|C + r Rot(alpha) u_i - E_i|^2 = L^2`` differ pairwise by equations
        *linear* in ``C``; solving those and substituting into the first leaves
        one equation in ``alpha`` alone, a trigonometric polynomial of degree 6
        (the classical univariate of degree 6). Its Fourier coefficients are
        obtained exactly from 32 samples by an FFT, and *all* its roots from the
        eigenvalues of the companion matrix of ``z^6 F(z)`` (``z = e^{i alpha}``);
        the roots on the unit circle are the real orientations. Each candidate
        is polished by Newton's method on the full 3x3 system and kept only if
        every leg length equals ``L`` to 1e-9 mm. Lengths are scaled by ``R``
        inside, so the polynomial is well conditioned.

        Parameters
        ----------
        theta : array_like, shape (3,)
            Actuated angles (rad).

        Returns
        -------
        poses : ndarray, shape (k, 3), 0 <= k <= 6
            ``(x, y, alpha)`` of each assembly mode (mm, mm, rad), sorted by alpha.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> theta = robot.ik(50.0, 50.0, np.radians(30), mode="+-+")
        >>> poses = robot.fk(theta)
        >>> bool(np.any(np.all(np.abs(poses - [50, 50, np.radians(30)]) < 1e-9, axis=1)))
        True
        """
        theta = finite_array(theta, "theta", last=3, ndim=(1,))
        s = self.R  # scale
        E = self.elbows(theta) / s
        r, L = self.r / s, self.L / s
        u = np.stack([np.cos(PHI), np.sin(PHI)], axis=-1)

        def residual_poly(alpha):
            """F(alpha) = Delta^2 (|C(alpha) + a_1|^2 - L^2), with C from the two linear equations."""
            ca, sa = np.cos(alpha)[:, None], np.sin(alpha)[:, None]
            ru = r * np.stack([ca * u[:, 0] - sa * u[:, 1], sa * u[:, 0] + ca * u[:, 1]], axis=-1)  # (n, 3, 2)
            a = ru - E
            M = 2 * (a[:, 1:] - a[:, :1])                      # (n, 2, 2)
            sq = np.sum(a * a, axis=-1)
            b = -(sq[:, 1:] - sq[:, :1])                       # (n, 2)
            det = M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] * M[:, 1, 0]
            adj_b = np.stack([M[:, 1, 1] * b[:, 0] - M[:, 0, 1] * b[:, 1],
                              -M[:, 1, 0] * b[:, 0] + M[:, 0, 0] * b[:, 1]], axis=-1)  # = det * C
            w = adj_b + a[:, 0] * det[:, None]
            return np.sum(w * w, axis=-1) - (L * det) ** 2, adj_b, det

        n = 32
        samples = 2 * np.pi * np.arange(n) / n
        F, _, _ = residual_poly(samples)
        c = np.fft.rfft(F) / n                                 # F = sum_k c_k z^k + conj, |k| <= 6
        coeffs = np.concatenate([np.conj(c[6:0:-1]), c[:7]])   # z^-6 .. z^6
        if np.max(np.abs(coeffs)) < 1e-14 * max(np.max(np.abs(F)), 1.0):
            raise ValueError("the direct kinematics degenerates for this architecture (F(alpha) vanishes identically)")
        roots = np.roots(coeffs[::-1])                          # highest power first
        alpha = np.angle(roots[np.abs(np.abs(roots) - 1.0) < 1e-3])
        if alpha.size == 0:
            return np.empty((0, 3))
        _, adj_b, det = residual_poly(alpha)
        good = np.abs(det) > 1e-12
        C = adj_b[good] / det[good, None]
        x = np.column_stack([C, alpha[good]])
        x = self._polish(x, E, r, L, u)
        x[:, :2] *= s
        x[:, 2] = wrap(x[:, 2])
        ok = np.all(np.abs(self.leg_lengths(x[:, 0], x[:, 1], x[:, 2], theta) - self.L) <= 1e-9, axis=-1)
        x = x[ok]
        if len(x) == 0:
            return np.empty((0, 3))
        x = x[np.argsort(x[:, 2])]
        # a double root shows up twice: keep one
        keep = np.ones(len(x), dtype=bool)
        keep[1:] = np.any(np.abs(np.diff(x, axis=0)) > np.array([1e-6, 1e-6, 1e-9]), axis=1)
        return x[keep]

    @staticmethod
    def _polish(x, E, r, L, u, steps=8):
        """Newton on g_i = |C + r Rot(alpha) u_i - E_i|^2 - L^2 for candidate rows (x, y, alpha), vectorised."""
        for _ in range(steps):  # a fixed, small number of Newton steps on all candidates at once
            ca, sa = np.cos(x[:, 2])[:, None], np.sin(x[:, 2])[:, None]
            ru = r * np.stack([ca * u[:, 0] - sa * u[:, 1], sa * u[:, 0] + ca * u[:, 1]], axis=-1)
            w = x[:, None, :2] + ru - E                        # P_i - E_i, (k, 3, 2)
            g = np.sum(w * w, axis=-1) - L * L
            dru = np.stack([-ru[..., 1], ru[..., 0]], axis=-1)  # d(ru)/d alpha
            J = np.concatenate([2 * w, 2 * np.sum(w * dru, axis=-1, keepdims=True)], axis=-1)  # (k, 3, 3)
            singular = np.abs(np.linalg.det(J)) < 1e-300
            J[singular] = np.eye(3)
            x = x - np.linalg.solve(J, g[..., None])[..., 0] * ~singular[:, None]
        return x

    # --------------------------------------------------------------- workspace
    def _circles(self, alpha):
        """The six boundary circles for orientations ``alpha`` (A,): centres (A, 6, 2), radii (6,), signs (6,)."""
        ang = alpha[:, None] + PHI
        centres = self.base_joints - self.r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)  # (A, 3, 2)
        centres = np.concatenate([centres, centres], axis=1)
        radii = np.array([self.SA + self.L] * 3 + [abs(self.SA - self.L)] * 3)
        signs = np.array([1.0] * 3 + [-1.0] * 3)  # outer circles bound from inside (CCW), inner from outside (CW)
        return centres, radii, signs

    def _arcs(self, alpha):
        """Boundary arcs of the constant-orientation workspace for orientations ``alpha`` (A,).

        Returns arrays of shape (A, 6, K): start and end angles of candidate arcs on each circle,
        and a mask of those that bound the workspace.
        """
        centres, radii, signs = self._circles(alpha)
        tol = 1e-9 * (self.SA + self.L)
        # intersection angles of circle j with circle k, on circle j
        dvec = centres[:, None, :, :] - centres[:, :, None, :]           # (A, j, k, 2): c_k - c_j
        dist = np.hypot(dvec[..., 0], dvec[..., 1])
        rj, rk = radii[:, None], radii[None, :]
        meets = (dist < rj + rk) & (dist > np.abs(rj - rk)) & (rj > 0) & (rk > 0)
        cos_half = np.where(meets, (dist**2 + rj**2 - rk**2) / (2 * np.where(meets, dist, 1.0) * rj), 0.0)
        half = np.arccos(np.clip(cos_half, -1.0, 1.0))
        base = np.arctan2(dvec[..., 1], dvec[..., 0])
        cuts = np.concatenate([base - half, base + half], axis=-1)       # (A, 6, 12)
        cuts = np.where(np.concatenate([meets, meets], axis=-1), np.mod(cuts, 2 * np.pi), np.nan)
        cuts = np.sort(cuts, axis=-1)                                    # NaNs last
        m = np.sum(~np.isnan(cuts), axis=-1)                             # (A, 6)
        # a circle without cuts is one arc, the full turn [0, 2 pi)
        cuts[..., 0] = np.where(m == 0, 0.0, cuts[..., 0])
        m = np.maximum(m, 1)
        idx = np.arange(cuts.shape[-1])
        nxt = np.concatenate([cuts[..., 1:], np.full(cuts.shape[:-1] + (1,), np.nan)], axis=-1)
        a0 = cuts
        a1 = np.where(idx == (m[..., None] - 1), cuts[..., :1] + 2 * np.pi, nxt)
        valid = idx < m[..., None]
        mid = 0.5 * (a0 + a1)
        pts = centres[..., None, :] + radii[None, :, None, None] * np.stack([np.cos(mid), np.sin(mid)], axis=-1)
        # midpoint inside every annulus (each leg's centre is repeated at j and j + 3)
        rel = pts[:, :, :, None, :] - centres[:, None, None, :3, :]     # (A, 6, K, 3, 2)
        rad = np.hypot(rel[..., 0], rel[..., 1])
        inside = np.all((rad <= radii[0] + tol) & (rad >= radii[3] - tol), axis=-1)
        # a circle identical to an earlier one (possible when r = R) bounds the region only once
        same = (dist <= tol) & (np.abs(rj - rk) <= tol)                  # (A, j, k)
        repeated = np.any(np.tril(np.ones((6, 6), dtype=bool), k=-1) & same, axis=-1)  # some k < j is identical
        keep = valid & inside & (radii[None, :, None] > 0) & np.isfinite(a1) & ~repeated[..., None]
        return centres, radii, signs, np.nan_to_num(a0), np.nan_to_num(a1), keep

    def workspace_area(self, alpha):
        """Exact area of the constant-orientation workspace (mm^2), vectorised over ``alpha``.

        For a fixed orientation each leg confines the centre C to an annulus of
        radii ``|S_A - L|`` and ``S_A + L`` about ``B_i - r (cos(alpha + phi_i),
        sin(alpha + phi_i))``; the workspace is the intersection of the three.
        Its boundary is made of circular arcs, found by cutting every circle at
        its intersections with the others and keeping the pieces whose midpoint
        lies in all three annuli. Green's theorem over an arc of radius rho
        centred at (cx, cy) from a0 to a1 gives
        ``0.5 * (rho^2 (a1 - a0) + rho (cx (sin a1 - sin a0) - cy (cos a1 - cos a0)))``
        (with the sign reversed on inner circles, traversed clockwise). No grid
        and no polygon: exact to rounding.

        Parameters
        ----------
        alpha : float or array_like, shape (A,)
            Platform orientation(s) (rad).

        Returns
        -------
        float or ndarray, shape (A,)
            Area in mm^2; 0 where the annuli have no common point.

        Examples
        --------
        >>> robot = Planar3RRR(SA=170.0, L=130.0, R=290.0, r=290.0)  # platform = base: three concentric annuli
        >>> bool(np.isclose(robot.workspace_area(0.0), np.pi * (300.0**2 - 40.0**2)))
        True
        """
        a = finite_array(alpha, "alpha")
        scalar = a.ndim == 0
        a = wrap(np.atleast_1d(a).ravel())
        centres, radii, signs, a0, a1, keep = self._arcs(a)
        cx, cy = centres[..., 0][..., None], centres[..., 1][..., None]
        rho = radii[None, :, None]
        green = 0.5 * (rho**2 * (a1 - a0) + rho * (cx * (np.sin(a1) - np.sin(a0)) - cy * (np.cos(a1) - np.cos(a0))))
        area = np.sum(np.where(keep, signs[None, :, None] * green, 0.0), axis=(1, 2))
        area = np.maximum(area, 0.0)
        return float(area[0]) if scalar else area.reshape(np.shape(alpha))

    def workspace_boundary(self, alpha, points_per_radian=40):
        """The boundary of the constant-orientation workspace as closed polygons, for plotting.

        Parameters
        ----------
        alpha : float
            Platform orientation (rad).
        points_per_radian : int
            Sampling density of the arcs.

        Returns
        -------
        list of ndarray, each shape (n, 2)
            Closed loops (first point repeated at the end), mm. Empty if the
            workspace is empty.
        """
        a = wrap(np.atleast_1d(finite_array(alpha, "alpha")).ravel()[:1])
        centres, radii, signs, a0, a1, keep = self._arcs(a)
        arcs = []
        for j, k in zip(*np.nonzero(keep[0])):  # the few arcs of one orientation
            n = max(2, int(np.ceil((a1[0, j, k] - a0[0, j, k]) * points_per_radian)) + 1)
            t = np.linspace(a0[0, j, k], a1[0, j, k], n)
            if signs[j] < 0:
                t = t[::-1]  # inner circles run clockwise around the region
            arcs.append(centres[0, j] + radii[j] * np.stack([np.cos(t), np.sin(t)], axis=-1))
        return _chain(arcs, tol=1e-6 * (self.SA + self.L))

    # ----------------------------------------------------------- singularities
    def jacobians(self, x, y, alpha, theta):
        """The velocity Jacobians ``A`` and ``B`` of ``A [xd, yd, alphad] = B thetad``.

        Differentiating each loop equation ``|P_i - E_i|^2 = L^2`` gives, with
        the passive link ``n_i = P_i - E_i``, the platform arm ``p_i = P_i - C``
        and the actuated link ``s_i = E_i - B_i`` (all in mm),

        ``n_i . Cdot + (p_i x n_i)_z alphadot = (s_i x n_i)_z thetadot_i``.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles of the working mode (rad).

        Returns
        -------
        A : ndarray, shape (..., 3, 3)
            Rows ``[n_ix, n_iy, (p_i x n_i)_z]`` (mm, mm, mm^2).
        B : ndarray, shape (..., 3, 3)
            ``diag((s_i x n_i)_z)`` (mm^2).
        """
        x, y, alpha = self._pose(x, y, alpha)
        P = self.platform_joints(x, y, alpha)
        E = self.elbows(theta)
        n = P - E
        p = P - np.stack([x, y], axis=-1)[..., None, :]
        s = E - self.base_joints
        cross = lambda a, b: a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]  # noqa: E731
        A = np.concatenate([n, cross(p, n)[..., None]], axis=-1)
        B = cross(s, n)[..., None] * np.eye(3)
        return A, B

    def singularity(self, x, y, alpha, mode="+++"):
        """Dimensionless distances from the two kinds of singularity, vectorised over poses.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad).
        mode : str
            Working mode (:data:`MODES`).

        Returns
        -------
        type1 : ndarray
            ``min_i |sin|`` of the angle between actuated and passive link: 0 when a
            leg is fully stretched or folded (``B`` singular: the platform
            loses a freedom). NaN where unreachable.
        type2 : ndarray
            ``det A`` with each row scaled by ``L`` and the moment column by
            ``r`` (signed, so that its zero contour over a grid is the locus):
            0 when the three passive links meet in one point or are parallel
            (``A`` singular: the platform gains a freedom).

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> [round(float(v), 4) for v in robot.singularity(0.0, 0.0, 0.0, "+++")]
        [0.8895, 2.4553]
        """
        theta = self.ik(x, y, alpha, mode)
        x, y, alpha = self._pose(x, y, alpha)
        A, B = self.jacobians(x, y, alpha, np.nan_to_num(theta))
        type1 = np.min(np.abs(np.diagonal(B, axis1=-2, axis2=-1)), axis=-1) / (self.SA * self.L)
        A = A / self.L
        A[..., 2] /= self.r
        type2 = np.linalg.det(A)
        bad = np.isnan(theta).any(axis=-1)
        return np.where(bad, np.nan, type1), np.where(bad, np.nan, type2)


def _chain(arcs, tol):
    """Join arcs whose ends meet into closed loops."""
    loops, left = [], list(arcs)
    while left:
        loop = [left.pop(0)]
        while left:
            end = loop[-1][-1]
            gaps = [np.linalg.norm(a[0] - end) for a in left]
            k = int(np.argmin(gaps))
            if gaps[k] > tol:
                break
            loop.append(left.pop(k))
        pts = np.vstack(loop)
        loops.append(np.vstack([pts, pts[:1]]))
    return loops
