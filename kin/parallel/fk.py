"""Direct kinematics of the 3-RRR robot: every assembly mode of the platform, from a univariate polynomial."""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from operator import itemgetter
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
    3 in ``alpha`` (degree 6 in ``t = tan((alpha - beta) / 2)``). 8 samples determine it exactly;
    the sextic's coefficients are a fixed linear map of them, and *all* its roots the eigenvalues of
    its real companion matrix (beta is half a turn from the largest sample, so the degree never
    drops); the roots that map onto the unit circle ``|e^{i alpha}| = 1`` are the real orientations.
    Where the linear step is rank-deficient (two of the circles ``|C + a_i| = L`` coincide,
    which happens when a side of the elbow triangle equals the platform's), ``C`` comes from
    intersecting the two distinct circles instead. Each candidate is polished by Newton's
    method on the full 3x3 system and kept only if every leg closes to
    :data:`FK_RESIDUAL_TOL`. Lengths are scaled by the largest dimension inside.

    Accuracy. A pose whose legs close to ``rho`` (plus the rounding of that residual, 4 eps) is, to
    first order, within ``kappa rho`` of an exact assembly mode, where ``kappa`` is the norm of the
    inverse of the legs' Jacobian at the pose (its adjugate over its determinant): the pose's
    *radius*. Far from singularities it is near 1e-14 of the largest dimension; near a type II
    singularity or a self-motion the Jacobian is nearly singular and the residual check cannot tell
    apart poses closer than their radii. Where the elbows are within :data:`FK_RANK_TOL` (relative to
    the largest dimension) of a self-motion, such poses are one assembly mode (the first by
    orientation is kept), so at most six come back; where the radius of a pose there exceeds
    FK_RANK_TOL times the largest dimension, no finite list is backed by the tolerance and
    SelfMotion is raised. Elsewhere poses closer than :data:`FK_SAME_POSE_TOL` are one, as before;
    near a fold of two modes (a type II singularity) the first-order radius does not hold, and a pose
    is accurate to about the square root of its residual.

    Parameters
    ----------
    theta : array_like, shape (3,)
        Actuated angles (rad).

    Returns
    -------
    poses : ndarray, shape (k, 3), 0 <= k <= 6
        ``(x, y, alpha)`` of each assembly mode (mm, mm, rad in (-pi, pi]), sorted by alpha; each closes
        every leg to :data:`FK_RESIDUAL_TOL` times ``S_A + L``; where the elbows are within
        :data:`FK_RANK_TOL` (relative) of a self-motion, each is also within FK_RANK_TOL times the
        largest dimension of an exact one, to first order (generically within about 1e-14 of it).

    Raises
    ------
    kin.errors.SelfMotion
        Where the platform has a continuum of poses (it moves with the actuators locked): when
        the elbows form a copy of the platform triangle (it can then translate on a circle of
        radius ``L``), or when they coincide and ``L = r`` (it can turn about them). The
        exception's ``poses`` is a sample of the continuum. Also raised *near* a self-motion, where
        the elbows are within :data:`FK_RANK_TOL` times the largest dimension of a self-motion and
        the residual check fixes a pose only to more than that: the message names both distances
        (mm) and the limit; ``poses`` then holds the poses not resolved, ``isolated``
        the others.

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
    >>> len(Planar3RRR(r=290.0).fk([0.5, 0.5 + 1e-8, 0.5]))  # 1e-8 rad from it: six modes, resolved
    6
    >>> Planar3RRR(r=290.0).fk([0.5, 0.5 + 1e-9, 0.5])
    Traceback (most recent call last):
    ...
    kin.errors.SelfMotion: theta = [0.5, 0.5, 0.5] rad is 5.78e-08 mm from a self-motion (...) and ...
    """
    theta = _angles3(theta)
    s = robot._scale
    g = robot._geometry
    e = [complex(x + g.SA * math.cos(t), y + g.SA * math.sin(t)) / s for x, y, t in zip(g.bx, g.by, theta.tolist())]
    r, L = robot.r / s, robot.L / s
    start, continuum = _starting_poses(e, r, L)
    rU, tol = [r * u for u in _U3], FK_RESIDUAL_TOL * (robot.SA + robot.L) / s
    distance = _self_motion_distance(e, r, L)
    near = distance <= FK_RANK_TOL  # then the candidates are told apart by what their residuals resolve
    rows, radii, rounding = [], [], _CONVERGED * (1.0 + L)  # rounding: what the residual's own error can be
    for C, alpha in start:  # at most six candidates (and a few where two leg circles coincide)
        C, alpha, residual, _, (p, w, m) = _newton(C, alpha, e, rU, L)
        if residual <= tol:
            rows.append((C.real, C.imag, alpha))
            if near:  # how far from an exact pose (scaled units)
                radii.append((residual + rounding) * _radius(p, w, m, L))
    if continuum is not None:
        X = np.array(rows).reshape(-1, 3)
        raise _self_motion(robot, theta, continuum, X[~_on_continuum(continuum, X, e, r, L)].tolist())
    if radii:
        rows = _resolve(robot, theta, rows, radii, distance)
    return _to_poses(robot, rows)


def _resolve(robot: Planar3RRR, theta: Float, rows: list[Any], radii: list[float], distance: float) -> list[Any]:
    """Near a self-motion, the candidates (scaled units) the residual check tells apart, or SelfMotion.

    ``distance`` is the elbows' from the self-motion (:func:`_self_motion_distance`), at most
    :data:`FK_RANK_TOL`: there the legs' Jacobian is nearly singular along a near-continuum of poses, and
    Newton's iterates from different starts stop apart by up to their radii, each closing the legs.

    Two candidates are one assembly mode when they are closer than the sum of their radii (:func:`_radius`
    times the residual and its rounding; at least :data:`FK_SAME_POSE_TOL`); the first by orientation is
    kept, as :func:`_distinct` keeps it. The merging distance is capped at :data:`FK_RANK_TOL`: beyond it
    the first-order radius is not to be trusted (at a fold it is unbounded) and distinct modes stay
    apart. Where a kept pose's radius exceeds FK_RANK_TOL, or more than six modes remain, the tolerance
    cannot tell theta from a self-motion: the poses are not a finite list it can back.
    """
    kept: list[int] = []
    for i in sorted(range(len(rows)), key=lambda i: math.remainder(rows[i][2], _TAU)):  # as _to_poses orders them
        x, y, a = rows[i]
        if all(
            math.hypot(x - rows[k][0], y - rows[k][1], 2 * math.sin(0.5 * (a - rows[k][2])))
            > max(FK_SAME_POSE_TOL, min(radii[i] + radii[k], FK_RANK_TOL))
            for k in kept
        ):
            kept.append(i)
    worst = max(radii[i] for i in kept)
    if len(kept) <= 6 and worst <= FK_RANK_TOL:
        return [rows[i] for i in kept]
    s, angles = robot._scale, ", ".join(f"{t:.6g}" for t in theta)
    loose = [rows[i] for i in kept if radii[i] > FK_RANK_TOL]
    firm = [rows[i] for i in kept if radii[i] <= FK_RANK_TOL]
    limit = f"FK_RANK_TOL * {s:g} = {FK_RANK_TOL * s:.3g} mm"
    why = (
        f"the residual check fixes {len(loose)} of the {len(kept)} poses only to {worst * s:.3g} mm, above {limit}"
        if len(kept) <= 6
        else f"{len(kept)} poses remain apart, more than a 3-RRR's six assembly modes"
    )
    raise SelfMotion(
        f"theta = [{angles}] rad is {distance * s:.3g} mm from a self-motion (the elbows' distance from a copy "
        f"of the platform triangle, or from coinciding with L = r; within {limit}) and {why}: no finite list "
        f"of poses is backed by the tolerance (a near self-motion, a type II singularity; SelfMotion.poses "
        f"holds the poses not resolved, SelfMotion.isolated the others)",
        _to_poses(robot, loose),
        _to_poses(robot, firm),
    )


def _self_motion_distance(e: list[complex], r: float, L: float) -> float:
    """How far (scaled units) the elbows ``e`` are from a self-motion: the smaller of two distances.

    A translation needs the leg circles' centres ``E_i - r z u_i`` to coincide at one ``|z| = 1``: their
    largest distance from their mean (the elbows' mean) at the best ``z``, the phase of
    ``sum (E_i - mean) conj(u_i)``. A rotation needs the elbows to coincide and ``L = r``.
    """
    e0, e1, e2 = e
    mean = (e0 + e1 + e2) / 3
    d0, d1, d2 = e0 - mean, e1 - mean, e2 - mean
    S = d0 * _U3_CONJ[0] + d1 * _U3_CONJ[1] + d2 * _U3_CONJ[2]
    rz = r * S / abs(S) if S else r
    translation = max(abs(d0 - rz * _U3[0]), abs(d1 - rz * _U3[1]), abs(d2 - rz * _U3[2]))
    return min(translation, max(abs(d0), abs(d1), abs(d2), abs(L - r)))


def _to_poses(robot: Planar3RRR, rows: list[Any]) -> Float:
    """Scaled (x, y, alpha) rows to distinct poses in mm and rad in (-pi, pi], sorted by alpha."""
    if not all(-math.pi < a <= math.pi for _, _, a in rows):  # Newton's steps may cross +-pi
        rows = [(x, y, float(wrap_unchecked(a))) for x, y, a in rows]
    X = _distinct(np.array(sorted(rows, key=_ORIENTATION)).reshape(-1, 3))
    X[:, :2] *= robot._scale  # X is new (or a new selection of rows): scaled in place
    return X


_ORIENTATION = itemgetter(2)


def _self_motion(robot: Planar3RRR, theta: Float, continuum: _Continuum, rows: list[Any]) -> SelfMotion:
    """The SelfMotion error: what moves, a sample of the continuum and the isolated poses (mm, rad)."""
    poses, isolated = _to_poses(robot, continuum.poses.tolist()), _to_poses(robot, rows)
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


_Elbows = list[complex] | NDArray[np.complex128]  # E_1, E_2, E_3 (scaled units)


class _Univariate(NamedTuple):
    """The pieces of F(alpha) at orientations alpha (arrays over alpha; lengths scaled)."""

    D2: NDArray[np.complex128]  # (n,): rows D_i = 2 (a_i - a_1), i = 2, 3, of the linear step
    D3: NDArray[np.complex128]
    det: Float  # (n,): its determinant, Im(conj(D_2) D_3)
    adj: NDArray[np.complex128]  # (n,): det * C
    F: Float  # (n,): |adj + a_1 det|^2 - (L det)^2
    size: Float  # (n,): |adj + a_1 det|^2 + (L det)^2, the size of what cancels in F


def _linear_step(z: Any, E: Any, r: float) -> tuple[Any, Any, Any, Any, Any]:
    """The linear step of :func:`_univariate` at ``z = e^{i alpha}``: ``a_1``, the rows ``D_2, D_3``, ``det``, ``adj``.

    ``z`` is an array (the samples) or one complex number (a candidate orientation), ``E`` the three
    elbows; the same lines serve both, one leg after the other.
    """
    a1, a2, a3 = z * (r * _U3[0]) - E[0], z * (r * _U3[1]) - E[1], z * (r * _U3[2]) - E[2]
    D2, D3 = 2.0 * (a2 - a1), 2.0 * (a3 - a1)
    sq1 = (a1 * a1.conjugate()).real
    b2, b3 = sq1 - (a2 * a2.conjugate()).real, sq1 - (a3 * a3.conjugate()).real
    det = (D2.conjugate() * D3).imag
    adj = 1j * (b3 * D2 - b2 * D3)
    return a1, D2, D3, det, adj


def _univariate(z: NDArray[np.complex128], E: _Elbows, r: float, L: float) -> _Univariate:
    """F(alpha) = det^2 (|C(alpha) + a_1|^2 - L^2) at ``z = e^{i alpha}``, with C from the two linear equations.

    Points of the plane are complex numbers (scaled units); the leg circles are ``|C + a_i| = L`` with
    ``a_i = r z u_i - E_i``. Subtracting the circle of leg 1 from
    those of legs 2 and 3 gives ``Re(conj(D_i) C) = b_i`` with ``D_i = 2 (a_i - a_1)``; by
    Cramer's rule ``C = i (b_3 D_2 - b_2 D_3) / det`` with ``det = Im(conj(D_2) D_3)``.
    """
    a1, D2, D3, det, adj = _linear_step(z, E, r)
    w = adj + a1 * det
    ww, dd = (w * w.conj()).real, (L * det) ** 2
    return _Univariate(D2, D3, det, adj, ww - dd, ww + dd)


def _regular(D2: Any, D3: Any, det: Any, L: float, tol: float, maximum: Callable[[Any, Any], Any] = np.maximum) -> Any:
    """Where the linear step (rows D2, D3) is regular: ``|det|`` above ``tol`` times its largest squared row.

    The rows are measured against at least ``(2 L)^2``: rows much shorter than the circles' radius
    mean two nearly coinciding circles, which the linear step cannot separate either. Arrays, or one
    candidate's numbers with ``maximum=max``.
    """
    rows = maximum(maximum((D2 * D2.conjugate()).real, (D3 * D3.conjugate()).real), 4 * L * L)
    return abs(det) > tol * rows


def _orientations(F: Float, j: int) -> list[float]:
    """The orientations alpha (rad) where F vanishes, from its samples ``F`` at :data:`_SAMPLES`.

    They are the real roots of the sextic ``(1 + t^2)^3 F(beta + 2 atan t)``, whose coefficients are a fixed
    linear map of the samples (their DFT and the substitution ``e^{i alpha} = e^{i beta} (1 + i t) / (1 - i t)``,
    :data:`_CAYLEY`), found as the eigenvalues of its real companion matrix. beta is half a turn from the
    sample ``j`` of largest ``|F|``, so the leading coefficient is that sample: the degree never drops and no
    root is at infinity. Each root maps back to ``z``; those with ``| |z| - 1 |`` under
    :data:`FK_UNIT_CIRCLE_TOL` are kept, as the unit-circle roots of ``z^3 F(z)`` would be.
    """
    p = F @ _CAYLEY[j]  # lowest power first; p[6] = F[j], the largest sample
    M = _COMPANION6.copy()
    M[:, -1] = p[:-1] * (-1.0 / p[-1])
    wr, wi, _, _, info = _DGEEV(M, compute_vl=0, compute_vr=0, overwrite_a=1)  # numpy's geev, without its checks
    if info == 0:
        roots = [complex(x, y) for x, y in zip(wr.tolist(), wi.tolist())]
    else:
        roots = np.linalg.eigvals(M).tolist()  # numpy's own error where geev fails
    turn, alpha = _TURNS[j], []  # e^{i beta}
    for t in roots:  # six eigenvalues
        den = 1.0 - 1j * t  # zero only for t = -i, z at infinity: not on the circle
        if den:
            z = (1.0 + 1j * t) / den
            if abs(abs(z) - 1.0) < FK_UNIT_CIRCLE_TOL:
                alpha.append(cmath.phase(turn * z))
    return alpha


def _cayley_maps() -> Float:
    """(8, 8, 7): for each sample j, the map from the 8 samples of F to the sextic of :func:`_orientations`.

    ``F = sum_{|k| <= 3} c_k z^k`` with ``c_k`` the DFT of the samples (F has degree 3, so 8 samples alias
    nothing), and ``z^k = e^{i k beta} (1 + i t)^{3 + k} (1 - i t)^{3 - k} / (1 + t^2)^3``; the imaginary
    parts cancel (F is real), so each map is real.
    """
    k = np.arange(-3, 4)
    n = np.arange(_FFT_SAMPLES)
    plus, minus = np.array([1.0, 1j]), np.array([1.0, -1j])  # 1 + i t, 1 - i t, lowest power first
    basis = []
    for kk in k:
        poly = np.ones(1, dtype=complex)
        for factor, times in ((plus, 3 + kk), (minus, 3 - kk)):
            for _ in range(times):
                poly = np.convolve(poly, factor)
        basis.append(poly)
    dft = np.exp(-2j * np.pi * np.outer(n, k) / _FFT_SAMPLES) / _FFT_SAMPLES  # (8 samples, 7 k)
    maps = [(dft * _SAMPLES[j - 4] ** k) @ np.array(basis) for j in range(_FFT_SAMPLES)]  # e^{i beta} = -z_j
    return np.ascontiguousarray(np.real(maps))


(_DGEEV,) = get_lapack_funcs(("geev",), dtype=np.float64)
_COMPANION6 = np.eye(6, k=-1)  # the sextic's, copied rather than built for every call
_CAYLEY = _cayley_maps()
_TURNS = [complex(_SAMPLES[j - 4]) for j in range(_FFT_SAMPLES)]  # e^{i beta} = -z_j
_DFT = np.exp(-2j * np.pi * np.outer(np.arange(_FFT_SAMPLES), np.arange(4)) / _FFT_SAMPLES) / _FFT_SAMPLES
_FAR = 1e100  # scaled units: |w_i| stays far from overflow in abs()
_U3: tuple[complex, complex, complex] = tuple(_U.tolist())  # type: ignore[assignment]
_U3_CONJ = tuple(u.conjugate() for u in _U3)


def _starting_poses(e: list[complex], r: float, L: float) -> tuple[list[tuple[complex, float]], _Continuum | None]:
    """Starting poses ``(C, alpha)`` for Newton (scaled units), and a continuum of solutions if there is one.

    The orientations are the roots of F on the unit circle, from its 8 samples (:func:`_orientations`),
    and the orientations where two of the leg circles coincide. ``C`` comes from the linear step at
    those orientations; where that is (nearly) rank-deficient, from the intersections of the two leg
    circles whose centres are farthest apart (at a true orientation the pose lies on both).

    Two kinds of continuum: where all three circles coincide at one orientation, the platform
    slides along them (a translation); where F vanishes identically while the linear step is
    regular, every orientation has a pose (a rotation, e.g. about coinciding elbows when L = r).
    """
    uni = _univariate(_SAMPLES, e, r, L)
    size = np.abs(uni.F)
    j = int(size.argmax())
    q = [(e[i] - e[k]) / (r * du) for i, k, du in _PAIRS]  # = e^{i alpha} where circles i and k coincide
    alpha = [cmath.phase(v) for v in q if abs(abs(v) - 1.0) <= FK_RANK_TOL]
    continuum: _Continuum | None = None
    zero = FK_ZERO_TOL * uni.size.max()  # F vanishes identically where its coefficients c_k are below this:
    if size[j] <= 7 * zero and np.abs(uni.F @ _DFT).max() <= zero:  # max |c_k| <= max |F| <= 7 max |c_k|
        if np.any(_regular(uni.D2, uni.D3, uni.det, L, FK_ZERO_TOL)):
            continuum = _Continuum(False, _rotation_sample(e, r, L), 0j)
        # else the linear step is singular for every alpha: solutions only where two circles coincide
    else:
        alpha = _orientations(uni.F, j) + alpha
    start = []
    for a in alpha:  # at most six roots, and the few orientations where two circles coincide
        z = cmath.exp(1j * a)
        _, D2, D3, det, adj = _linear_step(z, e, r)
        if _regular(D2, D3, det, L, FK_RANK_TOL, max):
            start.append((adj / det, a))
            continue
        centres = np.array(e) - r * z * _U  # rank-deficient: the leg circles |C - centre_i| = L
        gaps = np.abs(centres[:, None] - centres[None, :])
        i, k = np.unravel_index(int(np.argmax(gaps)), gaps.shape)
        if gaps[i, k] <= _annulus.COINCIDENT_TOL * L:
            C = centres[0] + L * np.exp(1j * np.linspace(0, 2 * np.pi, 8, endpoint=False))
            continuum = _Continuum(True, np.column_stack([C.real, C.imag, np.full(8, a)]), complex(centres[0]))
            continue
        hit = _annulus.intersect_circles([centres[i].real, centres[i].imag], L, [centres[k].real, centres[k].imag], L)
        if hit.n_points > 0:  # not -1: circles that coincide within its tolerance give no point
            start += [(complex(x, y), a) for x, y in hit.points[: int(hit.n_points)].tolist()]
    return start, continuum


def _rotation_sample(E: _Elbows, r: float, L: float) -> Float:
    """Poses (scaled units) along a continuum where F vanishes identically: C(alpha) for eight alpha."""
    alpha = np.linspace(-np.pi, np.pi, 9)[1:]
    uni = _univariate(np.exp(1j * alpha), E, r, L)
    ok = _regular(uni.D2, uni.D3, uni.det, L, FK_RANK_TOL)
    C = uni.adj[ok] / uni.det[ok]
    return np.column_stack([C.real, C.imag, alpha[ok]])


def _on_continuum(continuum: _Continuum, X: Float, E: _Elbows, r: float, L: float) -> NDArray[np.bool_]:
    """Which poses X (scaled units) belong to the continuum (rather than being isolated assembly modes)."""
    if continuum.translation:
        gap = np.abs(np.angle(np.exp(1j * (X[:, 2] - continuum.poses[0, 2]))))
        return gap <= FK_RANK_TOL
    uni = _univariate(np.exp(1j * X[:, 2]), E, r, L)
    regular = _regular(uni.D2, uni.D3, uni.det, L, FK_RANK_TOL)
    C = uni.adj / np.where(regular, uni.det, 1.0)
    return regular & (np.abs(X[:, 0] + 1j * X[:, 1] - C) <= FK_RANK_TOL)


def _legs(C: complex, alpha: float, e: list[complex], rU: list[complex], L: float) -> tuple[Any, ...]:
    """One pose's legs: ``p_i = P_i - C``, ``w_i = P_i - E_i``, ``|w_i|`` and the largest ``| |w_i| - L |``."""
    z = cmath.exp(1j * alpha)
    p = z * rU[0], z * rU[1], z * rU[2]
    w = C + p[0] - e[0], C + p[1] - e[1], C + p[2] - e[2]
    m = abs(w[0]), abs(w[1]), abs(w[2])
    return p, w, m, max(abs(m[0] - L), abs(m[1] - L), abs(m[2] - L))


def _adjugate(p: tuple[Any, ...], w: tuple[Any, ...]) -> tuple[float, ...]:
    """The adjugate of :func:`_newton_step`'s matrix at one pose, and its determinant: ``(k, u, v, det)`` flat.

    Row i of the matrix is ``(Re w_i, Im w_i, h_i)`` with ``h_i = -Im(conj(w_i) p_i)``. With
    ``k_i = Im(conj(w_j) w_k)`` and ``u_i + i v_i = h_j w_k - h_k w_j`` over the cyclic (i, j, k), its inverse
    maps ``g`` to ``dC = i sum g_i (u_i + i v_i) / det`` and ``dalpha = sum g_i k_i / det``, ``det = sum h_i k_i``.
    """
    (w0, w1, w2), (p0, p1, p2) = w, p
    x0, y0, x1, y1, x2, y2 = w0.real, w0.imag, w1.real, w1.imag, w2.real, w2.imag
    h0, h1, h2 = y0 * p0.real - x0 * p0.imag, y1 * p1.real - x1 * p1.imag, y2 * p2.real - x2 * p2.imag
    k0, k1, k2 = x1 * y2 - y1 * x2, x2 * y0 - y2 * x0, x0 * y1 - y0 * x1
    return (
        k0,
        k1,
        k2,
        h1 * x2 - h2 * x1,
        h2 * x0 - h0 * x2,
        h0 * x1 - h1 * x0,
        h1 * y2 - h2 * y1,
        h2 * y0 - h0 * y2,
        h0 * y1 - h1 * y0,
        h0 * k0 + h1 * k1 + h2 * k2,
    )


def _newton_step(p: tuple[Any, ...], w: tuple[Any, ...], m: tuple[Any, ...], L: float) -> tuple[complex, float] | None:
    """The Newton step ``(dC, dalpha)`` of ``g_i = |w_i|^2 - L^2`` (Cramer's rule); None where its matrix is singular.

    Row i of the matrix is half of ``dg_i / d(x, y, alpha)`` (:func:`_adjugate`; ``g_i`` half the leg's error).
    """
    k0, k1, k2, u0, u1, u2, v0, v1, v2, det = _adjugate(p, w)
    if det == 0.0:
        return None
    m0, m1, m2 = m
    g0, g1, g2 = 0.5 * (m0 - L) * (m0 + L), 0.5 * (m1 - L) * (m1 + L), 0.5 * (m2 - L) * (m2 + L)
    return complex(-(g0 * v0 + g1 * v1 + g2 * v2), g0 * u0 + g1 * u1 + g2 * u2) / det, (
        g0 * k0 + g1 * k1 + g2 * k2
    ) / det


def _radius(p: tuple[Any, ...], w: tuple[Any, ...], m: tuple[Any, ...], L: float) -> float:
    """How far (first order, scaled units) a pose closing every leg to 1 can be from the one closing them exactly.

    The pose's error ``dX = (dx, dy, dalpha)`` solves ``J dX = g`` (:func:`_adjugate`'s matrix) with
    ``|g_i| = | |w_i| - L | (|w_i| + L) / 2``; so ``|dX| <= ||J^{-1}||_F ||g||`` with ``||J^{-1}||_F`` the
    norm of the adjugate over ``|det|`` and ``||g|| <= sqrt(3) (max |w_i| + L) / 2`` per unit of leg error.
    Infinite where the matrix is singular.
    """
    *adj, det = _adjugate(p, w)
    if det == 0.0:
        return math.inf
    return _SQRT3_2 * (max(m) + L) * math.hypot(*adj) / abs(det)


_SQRT3_2 = 0.5 * math.sqrt(3.0)
_TAU = 2 * math.pi


def _newton(
    C: complex, alpha: float, e: list[complex], rU: list[complex], L: float, steps: int = FK_NEWTON_STEPS
) -> tuple[complex, float, float, int, tuple[Any, Any, Any]]:
    """Newton's method on ``g_i = |C + r Rot(alpha) u_i - E_i|^2 - L^2 = 0`` for one candidate (C, alpha).

    ``e`` holds the elbows and ``rU`` the platform joints from {C} at alpha = 0 (scaled units, complex).
    Returns the best iterate ``(C, alpha)``, its largest leg-length error ``max_i | |w_i| - L |``
    (``w_i = P_i - E_i``), the number of steps taken (at most ``steps``, fewer once the legs close to
    rounding) and the iterate's ``(p, w, m)`` of :func:`_legs`. An exactly singular step is the
    least-squares one; a step beyond ``_FAR`` (the poses are within a few units), to inf or to NaN ends
    the search.
    """
    tol = _CONVERGED * (1.0 + L)
    p, w, m, best_res = _legs(C, alpha, e, rU, L)
    best, taken, legs = (C, alpha), 0, (p, w, m)
    while taken < steps and not best_res <= tol:
        step = _newton_step(p, w, m, L)
        if step is None:  # rare: least squares (numpy)
            J = [[wi.real, wi.imag, -(wi.conjugate() * pi).imag] for wi, pi in zip(w, p)]
            d = np.linalg.lstsq(np.array(J), [0.5 * (mi - L) * (mi + L) for mi in m], rcond=None)[0].tolist()
            step = complex(d[0], d[1]), d[2]
        C, alpha = C - step[0], alpha - step[1]
        taken += 1
        if not (abs(C.real) < _FAR and abs(C.imag) < _FAR and abs(alpha) < _FAR):  # diverged (or inf, NaN)
            break
        p, w, m, res = _legs(C, alpha, e, rU, L)
        if res < best_res:
            best, best_res, legs = (C, alpha), res, (p, w, m)
    return best[0], best[1], best_res, taken, legs


def _distinct(X: Float) -> Float:
    """One row per pose (scaled units).

    Rows closer than FK_SAME_POSE_TOL (position, and the chord of the angle) are one assembly mode;
    the first of them is kept. Where every two orientations are farther apart than twice that (the
    usual case: the gaps of the sorted angles tell), no pair needs comparing.
    """
    if len(X) < 2:
        return X
    a = sorted(X[:, 2].tolist())  # a handful of floats
    if min(min([u - v for v, u in zip(a, a[1:])]), 2 * math.pi - (a[-1] - a[0])) > 2 * FK_SAME_POSE_TOL:
        return X
    position = np.hypot(X[:, None, 0] - X[None, :, 0], X[:, None, 1] - X[None, :, 1])
    chord = 2 * np.abs(np.sin(0.5 * (X[:, None, 2] - X[None, :, 2])))  # |e^{i a} - e^{i b}|
    same = (position <= FK_SAME_POSE_TOL) & (chord <= FK_SAME_POSE_TOL)
    return X[~np.any(np.tril(same, k=-1), axis=1)]
