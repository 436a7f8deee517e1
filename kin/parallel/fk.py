"""Direct kinematics of the 3-RRR robot: every assembly mode of the platform, from a univariate polynomial."""

from __future__ import annotations

import cmath
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import get_lapack_funcs

from .. import _annulus
from ..angles import wrap_unchecked
from ..errors import SelfMotion
from .model import (
    _CONVERGED,
    _FFT_SAMPLES,
    _PAIRS,
    _SAMPLES,
    _U,
    FK_NEWTON_STEPS,
    FK_RANK_TOL,
    FK_RESIDUAL_TOL,
    FK_SAME_POSE_TOL,
    FK_UNIT_CIRCLE_TOL,
    FK_ZERO_TOL,
    Float,
    _angles3,
)

if TYPE_CHECKING:
    from .robot import Planar3RRR


def fk(robot: Planar3RRR, theta: ArrayLike) -> Float:
    """Direct kinematics: every assembly mode of the platform for given actuated angles.

    Method. With the elbows ``E_i`` known, the platform closes leg i when
    ``|C + a_i(alpha)| = L`` with ``a_i = r Rot(alpha) u_i - E_i``. For a fixed ``alpha`` the
    differences of the three equations are *linear* in ``C``; solving them and substituting
    into the first leaves one equation ``F(alpha) = 0``, a trigonometric polynomial of degree
    3 in ``alpha`` (degree 6 in ``tan(alpha / 2)``). Its coefficients come exactly from 8
    samples by an FFT, and *all* its roots from the eigenvalues of the companion matrix of
    ``z^3 F(z)`` (``z = e^{i alpha}``); roots on the unit circle are the real orientations.
    Where the linear step is rank-deficient (two of the circles ``|C + a_i| = L`` coincide,
    which happens when a side of the elbow triangle equals the platform's), ``C`` comes from
    intersecting the two distinct circles instead. Each candidate is polished by Newton's
    method on the full 3x3 system and kept only if every leg closes to
    :data:`FK_RESIDUAL_TOL`. Lengths are scaled by the largest dimension inside.

    Parameters
    ----------
    theta : array_like, shape (3,)
        Actuated angles (rad).

    Returns
    -------
    poses : ndarray, shape (k, 3), 0 <= k <= 6
        ``(x, y, alpha)`` of each assembly mode (mm, mm, rad in (-pi, pi]), sorted by alpha.

    Raises
    ------
    kin.errors.SelfMotion
        Where the platform has a continuum of poses (it moves with the actuators locked): when
        the elbows form a copy of the platform triangle (it can then translate on a circle of
        radius ``L``), or when they coincide and ``L = r`` (it can turn about them). The
        exception's ``poses`` is a sample of the continuum.

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> theta = robot.ik(50.0, 50.0, np.radians(30), mode="+-+")
    >>> poses = robot.fk(theta)
    >>> bool(np.any(np.all(np.abs(poses - [50, 50, np.radians(30)]) < 1e-9, axis=1)))
    True
    >>> Planar3RRR(r=290.0).fk([0.5, 0.5, 0.5])
    Traceback (most recent call last):
    ...
    kin.errors.SelfMotion: theta = [0.5, 0.5, 0.5] rad gives a continuum of platform poses, not a finite list: ...
    """
    theta = _angles3(theta)
    s = robot._scale
    E = (robot._base_z + robot.SA * np.exp(1j * theta)) / s
    r, L = robot.r / s, robot.L / s
    start, continuum = _starting_poses(E, r, L)
    X, residual, _ = _polish(start, E, r, L)
    X = X[residual <= FK_RESIDUAL_TOL * (robot.SA + robot.L) / s]
    if continuum is not None:
        raise _self_motion(robot, theta, continuum, X[~_on_continuum(continuum, X, E, r, L)])
    return _to_poses(robot, X)


def _to_poses(robot: Planar3RRR, X: Float) -> Float:
    """Scaled (x, y, alpha) rows to distinct poses in mm and rad in (-pi, pi], sorted by alpha."""
    a = X[:, 2]
    if not ((a > -np.pi) & (a <= np.pi)).all():  # Newton's steps may cross +-pi
        X = np.column_stack([X[:, :2], wrap_unchecked(a)])
    X = _distinct(X[np.argsort(X[:, 2])])
    X[:, :2] *= robot._scale
    return X


def _self_motion(robot: Planar3RRR, theta: Float, continuum: _Continuum, isolated: Float) -> SelfMotion:
    """The SelfMotion error: what moves, a sample of the continuum and the isolated poses (mm, rad)."""
    poses, isolated = _to_poses(robot, continuum.poses), _to_poses(robot, isolated)
    angles = ", ".join(f"{t:.6g}" for t in theta)
    if continuum.translation:
        tidy = lambda v, unit: 0.0 if abs(v) <= 1e-12 * unit else v  # noqa: E731 - no 1e-17 in the message
        centre, beta = continuum.centre * robot._scale, tidy(poses[0, 2], 1.0)
        how = (
            f"the elbows E_1, E_2, E_3 form a copy of the platform triangle, so at alpha = {beta:.6g} rad "
            f"the platform translates on a circle of radius L = {robot.L:g} mm about "
            f"({tidy(centre.real, robot._scale):.6g}, {tidy(centre.imag, robot._scale):.6g}) mm"
        )
    else:
        how = "for every orientation alpha there is a pose: the platform moves with the actuators locked"
    extra = f"; besides it, {len(isolated)} isolated pose(s)" if len(isolated) else ""
    return SelfMotion(
        f"theta = [{angles}] rad gives a continuum of platform poses, not a finite list: {how} "
        f"(a self-motion, a type II singularity{extra}; SelfMotion.poses holds a sample)",
        poses,
        isolated,
    )


# ------------------------------------------------------------------------------------------ direct kinematics steps
class _Continuum(NamedTuple):
    """A continuum of direct-kinematics solutions (scaled units).

    ``translation``: all three leg circles coincide at one orientation and the platform slides along
    the circle about ``centre``; otherwise the univariate vanishes identically: a pose for every
    orientation. ``poses`` is a sample of it: eight poses evenly spaced along it.
    """

    translation: bool
    poses: Float
    centre: complex


class _Univariate(NamedTuple):
    """The pieces of F(alpha) at orientations alpha (arrays over alpha; lengths scaled)."""

    D: NDArray[np.complex128]  # (n, 2): rows D_i = 2 (a_i - a_1), i = 2, 3, of the linear step
    det: Float  # (n,): its determinant, Im(conj(D_2) D_3)
    adj: NDArray[np.complex128]  # (n,): det * C
    F: Float  # (n,): |adj + a_1 det|^2 - (L det)^2
    size: Float  # (n,): |adj + a_1 det|^2 + (L det)^2, the size of what cancels in F


def _univariate(z: NDArray[np.complex128], E: NDArray[np.complex128], r: float, L: float) -> _Univariate:
    """F(alpha) = det^2 (|C(alpha) + a_1|^2 - L^2) at ``z = e^{i alpha}``, with C from the two linear equations.

    Points of the plane are complex numbers (scaled units); the leg circles are ``|C + a_i| = L`` with
    ``a_i = r z u_i - E_i``. Subtracting the circle of leg 1 from
    those of legs 2 and 3 gives ``Re(conj(D_i) C) = b_i`` with ``D_i = 2 (a_i - a_1)``; by
    Cramer's rule ``C = i (b_3 D_2 - b_2 D_3) / det`` with ``det = Im(conj(D_2) D_3)``.
    """
    a = z[:, None] * (r * _U) - E
    D = 2.0 * (a[:, 1:] - a[:, :1])
    sq = (a * a.conj()).real
    b = sq[:, :1] - sq[:, 1:]
    det = (D[:, 0].conj() * D[:, 1]).imag
    adj = 1j * (b[:, 1] * D[:, 0] - b[:, 0] * D[:, 1])
    w = adj + a[:, 0] * det
    ww, dd = (w * w.conj()).real, (L * det) ** 2
    return _Univariate(D, det, adj, ww - dd, ww + dd)


def _regular(D: NDArray[np.complex128], det: Float, L: float, tol: float) -> NDArray[np.bool_]:
    """Where the linear step (rows D, (k, 2)) is regular: ``|det|`` above ``tol`` times its largest squared row.

    The rows are measured against at least ``(2 L)^2``: rows much shorter than the circles' radius
    mean two nearly coinciding circles, which the linear step cannot separate either.
    """
    rows = np.maximum((D * D.conj()).real.max(axis=1), 4 * L * L)
    return np.abs(det) > tol * rows


def _companion_roots(coefficients: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """All roots of ``sum_k coefficients[k] z^k`` as eigenvalues of its companion matrix.

    Leading (and trailing) coefficients that are zero to rounding are dropped first, so that a
    lower degree does not produce roots at infinity (or at zero).
    """
    size = np.abs(coefficients)
    small = _EIGHT_EPS * size.max()
    c = coefficients
    if not (size[0] > small and size[-1] > small):
        live = np.nonzero(size > small)[0]
        c = coefficients[live[0] : live[-1] + 1]
    degree = len(c) - 1
    if degree < 1:
        return np.empty(0, dtype=complex)
    M = np.eye(degree, k=-1, dtype=complex) if degree != 6 else _COMPANION6.copy()
    M[:, -1] = c[:-1] * (-1.0 / c[-1])
    if np.isfinite(M).all():  # LAPACK's geev as numpy calls it, without numpy's checks around it
        roots, _, _, info = _ZGEEV(M, compute_vl=0, compute_vr=0, overwrite_a=1)
        if info == 0:
            return roots
    return np.linalg.eigvals(M).astype(complex)  # numpy's own errors for what geev refuses


_EIGHT_EPS = 8 * np.finfo(float).eps
(_ZGEEV,) = get_lapack_funcs(("geev",), dtype=np.complex128)
_COMPANION6 = np.eye(6, k=-1, dtype=complex)  # the sextic's, copied rather than built for every call


def _starting_poses(E: NDArray[np.complex128], r: float, L: float) -> tuple[Float, _Continuum | None]:
    """Starting poses (x, y, alpha) for Newton (scaled units), and a continuum of solutions if there is one.

    The orientations are the roots of F on the unit circle, from its exact Fourier coefficients (an
    FFT of 8 samples) and the companion matrix of ``z^3 F(z)``, and the orientations where two of
    the leg circles coincide. ``C`` comes from the linear step at those orientations; where that is
    (nearly) rank-deficient, from the intersections of the two leg circles whose centres are
    farthest apart (at a true orientation the pose lies on both).

    Two kinds of continuum: where all three circles coincide at one orientation, the platform
    slides along them (a translation); where F vanishes identically while the linear step is
    regular, every orientation has a pose (a rotation, e.g. about coinciding elbows when L = r).
    """
    uni = _univariate(_SAMPLES, E, r, L)
    c = np.fft.rfft(uni.F) / _FFT_SAMPLES  # F = sum_{|k| <= 3} c_k z^k, c_{-k} = conj(c_k)
    e = E.tolist()
    q = [(e[i] - e[j]) / (r * du) for i, j, du in _PAIRS]  # = e^{i alpha} where circles i and j coincide
    alpha = np.array([cmath.phase(v) for v in q if abs(abs(v) - 1.0) <= FK_RANK_TOL])
    continuum: _Continuum | None = None
    if np.abs(c).max() <= FK_ZERO_TOL * uni.size.max():  # F vanishes identically
        if np.any(_regular(uni.D, uni.det, L, FK_ZERO_TOL)):
            continuum = _Continuum(False, _rotation_sample(E, r, L), 0j)
        # else the linear step is singular for every alpha: solutions only where two circles coincide
    else:
        roots = _companion_roots(np.concatenate([c[3:0:-1].conj(), c[:4]]))  # z^3 F(z), lowest power first
        on_circle = np.angle(roots[np.abs(np.abs(roots) - 1.0) < FK_UNIT_CIRCLE_TOL])
        alpha = np.concatenate([on_circle, alpha]) if len(alpha) else on_circle
    z = np.exp(1j * alpha)
    at = _univariate(z, E, r, L)
    regular = _regular(at.D, at.det, L, FK_RANK_TOL)
    if regular.all():
        C = at.adj / at.det
        X = np.empty((len(alpha), 3))
        X[:, 0], X[:, 1], X[:, 2] = C.real, C.imag, alpha
        return X, continuum
    C = at.adj[regular] / at.det[regular]
    rows = [np.column_stack([C.real, C.imag, alpha[regular]])]
    for k in np.nonzero(~regular)[0]:  # the few rank-deficient candidates
        centres = E - r * z[k] * _U  # the leg circles |C - centre_i| = L
        gaps = np.abs(centres[:, None] - centres[None, :])
        i, j = np.unravel_index(int(np.argmax(gaps)), gaps.shape)
        if gaps[i, j] <= _annulus.COINCIDENT_TOL * L:
            C = centres[0] + L * np.exp(1j * np.linspace(0, 2 * np.pi, 8, endpoint=False))
            continuum = _Continuum(True, np.column_stack([C.real, C.imag, np.full(8, alpha[k])]), complex(centres[0]))
            continue
        hit = _annulus.intersect_circles([centres[i].real, centres[i].imag], L, [centres[j].real, centres[j].imag], L)
        if hit.n_points > 0:
            rows.append(np.column_stack([hit.points, np.full(2, alpha[k])]))
    return np.vstack(rows), continuum


def _rotation_sample(E: NDArray[np.complex128], r: float, L: float) -> Float:
    """Poses (scaled units) along a continuum where F vanishes identically: C(alpha) for eight alpha."""
    alpha = np.linspace(-np.pi, np.pi, 9)[1:]
    uni = _univariate(np.exp(1j * alpha), E, r, L)
    ok = _regular(uni.D, uni.det, L, FK_RANK_TOL)
    C = uni.adj[ok] / uni.det[ok]
    return np.column_stack([C.real, C.imag, alpha[ok]])


def _on_continuum(continuum: _Continuum, X: Float, E: NDArray[np.complex128], r: float, L: float) -> NDArray[np.bool_]:
    """Which poses X (scaled units) belong to the continuum (rather than being isolated assembly modes)."""
    if continuum.translation:
        gap = np.abs(np.angle(np.exp(1j * (X[:, 2] - continuum.poses[0, 2]))))
        return gap <= FK_RANK_TOL
    uni = _univariate(np.exp(1j * X[:, 2]), E, r, L)
    regular = _regular(uni.D, uni.det, L, FK_RANK_TOL)
    C = uni.adj / np.where(regular, uni.det, 1.0)
    return regular & (np.abs(X[:, 0] + 1j * X[:, 1] - C) <= FK_RANK_TOL)


def _polish(
    X: Float, E: NDArray[np.complex128], r: float, L: float, steps: int = FK_NEWTON_STEPS
) -> tuple[Float, Float, int]:
    """Newton's method on ``g_i = |C + r Rot(alpha) u_i - E_i|^2 - L^2 = 0`` for all candidates at once.

    Returns the best iterate of each candidate (scaled units), its largest leg-length error
    ``max_i | |w_i| - L |`` there (``w_i = P_i - E_i``), and the number of steps taken: at most
    ``steps``, fewer once every candidate closes its legs to rounding.
    """
    J = np.empty((len(X), 3, 3))
    rU = r * _U
    tol = _CONVERGED * (1.0 + L)

    def evaluate(X: Float) -> tuple[Any, Any, Float, Float]:  # p, w (complex), |w|, largest error
        p = np.exp(1j * X[:, 2])[:, None] * rU  # P_i - C
        w = p + (X[:, 0] + 1j * X[:, 1])[:, None]
        w -= E  # P_i - E_i
        m = np.abs(w)
        return p, w, m, np.abs(m - L).max(axis=1)

    p, w, m, best_res = evaluate(X)
    best, taken = X, 0
    while taken < steps and not (best_res <= tol).all():
        J[..., 0], J[..., 1], J[..., 2] = w.real, w.imag, -(w.conj() * p).imag  # half of dg_i / d(x, y, alpha)
        half_g = 0.5 * (m - L) * (m + L)
        try:
            X = X - np.linalg.solve(J, half_g[..., None])[..., 0]
        except np.linalg.LinAlgError:  # an exactly singular Jacobian (rare): least squares, candidate by candidate
            X = X - np.stack([np.linalg.lstsq(Jk, gk, rcond=None)[0] for Jk, gk in zip(J, half_g)])
        taken += 1
        p, w, m, res = evaluate(X)
        better = res < best_res  # a step to inf or NaN has a NaN residual, never better: the best iterate stays
        if better.all():
            best, best_res = X, res
        else:
            best, best_res = np.where(better[:, None], X, best), np.where(better, res, best_res)
    return best, best_res, taken


def _distinct(X: Float) -> Float:
    """One row per pose (scaled units).

    Rows closer than FK_SAME_POSE_TOL (position, and the chord of the angle) are one assembly mode;
    the first of them is kept. Where every two orientations are farther apart than twice that (the
    usual case: the gaps of the sorted angles tell), no pair needs comparing.
    """
    if len(X) < 2:
        return X
    a = np.sort(X[:, 2])
    if min((a[1:] - a[:-1]).min(), 2 * np.pi - (a[-1] - a[0])) > 2 * FK_SAME_POSE_TOL:
        return X
    position = np.hypot(X[:, None, 0] - X[None, :, 0], X[:, None, 1] - X[None, :, 1])
    chord = 2 * np.abs(np.sin(0.5 * (X[:, None, 2] - X[None, :, 2])))  # |e^{i a} - e^{i b}|
    same = (position <= FK_SAME_POSE_TOL) & (chord <= FK_SAME_POSE_TOL)
    return X[~np.any(np.tril(same, k=-1), axis=1)]
