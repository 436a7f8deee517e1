"""As printed: Part II, the 3-RRR robot (Table 5, Eqs. 36-47, Appendices E-G)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

# ----------------------------------------------------------------------------- Part II, the 3-RRR robot
#: Table 5: the parallel robot's dimensions (mm).
TABLE5 = {"SA": 170.0, "L": 130.0, "R": 290.0, "r": 130.0}


def _maths(*values: object) -> Any:
    """Sympy if any value is a sympy expression, else numpy (the printed formulas serve both)."""
    if any(type(v).__module__.startswith("sympy") for v in values):
        import sympy

        return sympy
    return np


def eq36_platform_directions(alpha: Any) -> tuple[Any, Any, Any]:
    r"""Eqs. 35-36 as printed: the direction of :math:`\overrightarrow{CPP_i}` in {B} (rad).

    Eq. 35 turns :math:`Trans(X, r)` by :math:`Rot(Z, \phi_i) Rot(Z, \pi/2 + (i-1) 2\pi/3)` with Eq. 36's
    :math:`\phi_1 = \alpha + 3\pi/2`, :math:`\phi_2 = \alpha + \pi/6`, :math:`\phi_3 = \alpha + 5\pi/6`, so the
    platform joints lie at the angles :math:`\alpha + 2\pi, \alpha + 4\pi/3, \alpha + 8\pi/3`: :math:`P_1` at
    :math:`\alpha` where the report's code (Appendix F) and :mod:`kin` put it at :math:`\alpha + \pi/2`.

    Examples
    --------
    >>> [round(float(np.degrees(a)) % 360, 6) for a in eq36_platform_directions(0.0)]
    [0.0, 240.0, 120.0]
    """
    m = _maths(alpha)
    pi = m.pi
    phi = (alpha + 3 * pi / 2, alpha + pi / 6, alpha + 5 * pi / 6)
    return tuple(p + pi / 2 + i * 2 * pi / 3 for i, p in enumerate(phi))  # type: ignore[return-value]


def leg_vectors_as_printed(Xc: Any, Yc: Any, alpha: Any, R: Any, r: Any) -> tuple[tuple[Any, Any], ...]:
    r"""The leg vectors :math:`\overrightarrow{PB_iPP_i}` as printed after Eq. 39 (symbolic), ``(x, y)`` per leg (mm).

    They are wrong: at the home pose with Table 5's values they give (130, 290), (186.2, -32.4) and
    (-316.2, -32.4), so :math:`|d_1| = 318` mm exceeds :math:`S_A + L = 300` mm and the home pose would be
    out of reach; the report's own code (Appendices F and G, :func:`appendix_f_leg_vectors`) gives
    (0, -160), (138.6, 80), (-138.6, 80).

    Examples
    --------
    >>> [tuple(round(float(v), 1) for v in d) for d in leg_vectors_as_printed(0.0, 0.0, 0.0, 290.0, 130.0)]
    [(130.0, 290.0), (186.2, -32.4), (-316.2, -32.4)]
    """
    m = _maths(Xc, Yc, alpha, R, r)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    return (
        (Xc + r * c(alpha), Yc + R - r * s(alpha)),
        (Xc + s3 / 2 * R - r * c(alpha + pi / 3), Yc - R / 2 + r * s(alpha + pi / 3)),
        (Xc - s3 / 2 * R - r * c(alpha - pi / 3), Yc - R / 2 + r * c(alpha + pi / 6)),
    )


def leg_vectors_substituted(Xc: Any, Yc: Any, alpha: Any) -> tuple[tuple[Any, Any], ...]:
    r"""The leg vectors as printed with the Table 5 values substituted, ``(x, y)`` per leg (mm).

    The third leg's y component changes sign against :func:`leg_vectors_as_printed`
    (:math:`- 130\,c(\alpha + \pi/6)` here, :math:`+ r\,c(\alpha + \pi/6)` there).

    Examples
    --------
    >>> [round(float(v), 1) for v in leg_vectors_substituted(0.0, 0.0, 0.0)[2]]
    [-316.2, -257.6]
    """
    m = _maths(Xc, Yc, alpha)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    return (
        (Xc + 130 * c(alpha), Yc - 130 * s(alpha) + 290),
        (Xc - 130 * c(alpha + pi / 3) + 145 * s3, Yc + 130 * s(alpha + pi / 3) - 145),
        (Xc - 130 * c(alpha - pi / 3) - 145 * s3, Yc - 130 * c(alpha + pi / 6) - 145),
    )


def eq40_theta(Xc: Any, Yc: Any, alpha: Any) -> tuple[Any, Any, Any]:
    r"""Eq. 40 as printed: :math:`\theta_i` as the direction of the (substituted) leg vector (rad).

    Two errors. The direction of :math:`B_i \to P_i` is not the angle of the actuated link (it misses the
    angle at :math:`B_i` of the triangle :math:`B_i E_i P_i`); and :math:`\theta_2`'s denominator has
    :math:`c(\alpha + \pi/6)` where the vector above it has :math:`c(\alpha + \pi/3)`. The printed cases
    use a one-argument arctan of a quotient; the two-argument form stated above them is used here (the
    one-argument form would also lose the quadrant).

    Examples
    --------
    >>> [round(float(np.degrees(t)), 2) for t in eq40_theta(0.0, 0.0, 0.0)]
    [65.85, -13.17, -140.83]
    """
    m = _maths(Xc, Yc, alpha)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    atan2 = m.atan2 if m is not np else np.arctan2
    return (
        atan2(Yc - 130 * s(alpha) + 290, Xc + 130 * c(alpha)),
        atan2(Yc + 130 * s(alpha + pi / 3) - 145, Xc - 130 * c(alpha + pi / 6) + 145 * s3),
        atan2(Yc - 130 * c(alpha + pi / 6) - 145, Xc - 130 * c(alpha - pi / 3) - 145 * s3),
    )


def eq43_coefficients(PPx: Any, PPy: Any, SA: Any, L: Any) -> tuple[Any, Any, Any]:
    r"""Eq. 43: :math:`e_1 = -2 PP_{iy} S_A`, :math:`e_2 = -2 PP_{ix} S_A`, :math:`e_3 = |PP_i|^2 + S_A^2 - L^2`.

    (Correct as printed, with :math:`PP_i` measured from :math:`B_i`.)

    Examples
    --------
    >>> eq43_coefficients(0.0, -160.0, 170.0, 130.0)
    (54400.0, -0.0, 37600.0)
    """
    return -2 * PPy * SA, -2 * PPx * SA, PPx * PPx + PPy * PPy + SA * SA - L * L


def eq47_as_printed(e1: Any, e2: Any, e3: Any) -> tuple[Any, Any]:
    r"""Eq. 47 as printed: :math:`\theta = 2\arctan t`, :math:`t = (-e_1 \pm \sqrt{e_1^2 + e_2^2 + e_3^2})/(e_3 - e_2)`.

    The sign under the root is wrong: the quadratic of Eq. 46 has discriminant :math:`4(e_1^2 + e_2^2 - e_3^2)`
    (the report's MATLAB code has the minus). With the plus, the roots are real for every pose, so the reality
    test of Appendix G would accept every pose, and the angles do not close the legs.

    Returns
    -------
    (theta_plus, theta_minus)
        For the ``+`` and ``-`` root (rad).

    Examples
    --------
    >>> [round(float(np.degrees(t)), 2) for t in eq47_as_printed(*eq43_coefficients(0.0, -160.0, 170.0, 130.0))]
    [34.65, -145.35]
    """
    m = _maths(e1, e2, e3)
    root = m.sqrt(e1**2 + e2**2 + e3**2)
    return 2 * m.atan((-e1 + root) / (e3 - e2)), 2 * m.atan((-e1 - root) / (e3 - e2))


def appendix_f_leg_vectors(
    x_c: ArrayLike, y_c: ArrayLike, alpha: ArrayLike, R: float = 290.0, r: float = 130.0
) -> NDArray[np.float64]:
    """Appendix F's ``PBPP = Base + Platform``: the leg vectors :math:`P_i - B_i` of the report's code (mm).

    ``Base(:, i) = -R (cos, sin)(90 + 120 (i - 1) deg)`` and ``Platform(:, i) = C - r (cos, sin)(alpha + 270 +
    120 (i - 1) deg)``: the platform joints at ``alpha + 90, 210, 330 deg``, the geometry :mod:`kin` follows.

    Returns
    -------
    ndarray, shape (..., 3, 2)

    Examples
    --------
    >>> appendix_f_leg_vectors(0.0, 0.0, 0.0).round(1).tolist()
    [[0.0, -160.0], [138.6, 80.0], [-138.6, 80.0]]
    """
    x, y, a = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x_c, y_c, alpha)))
    i = np.arange(3)
    base = -R * np.stack([np.cos(np.radians(90 + 120 * i)), np.sin(np.radians(90 + 120 * i))], axis=-1)
    ang = a[..., None] + np.radians(270 + 120 * i)
    platform = np.stack([x[..., None] - r * np.cos(ang), y[..., None] - r * np.sin(ang)], axis=-1)
    return base + platform


def _appendix_e(
    x_c: ArrayLike, y_c: ArrayLike, alpha: ArrayLike, SA: float, L: float, R: float, r: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    d = appendix_f_leg_vectors(x_c, y_c, alpha, R, r)
    return eq43_coefficients(d[..., 0], d[..., 1], SA, L)


def appendix_f_theta(
    x_c: ArrayLike,
    y_c: ArrayLike,
    alpha: ArrayLike,
    SA: float = 170.0,
    L: float = 130.0,
    R: float = 290.0,
    r: float = 130.0,
) -> NDArray[np.float64]:
    """Appendix F's IK: ``theta = 2 atan2(-e1 + sqrt(e1^2 + e2^2 - e3^2), e3 - e2)``, the ``+`` root (rad).

    It is working mode ``"+++"`` of :meth:`kin.parallel.Planar3RRR.ik` (NaN where a leg cannot reach).

    Examples
    --------
    >>> np.degrees(appendix_f_theta(50.0, 50.0, np.radians(30))).round(2).tolist()
    [-47.44, 47.99, 148.73]
    """
    e1, e2, e3 = _appendix_e(x_c, y_c, alpha, SA, L, R, r)
    disc = e1 * e1 + e2 * e2 - e3 * e3
    theta = 2 * np.arctan2(-e1 + np.sqrt(np.where(disc >= 0, disc, np.nan)), e3 - e2)
    return np.pi - np.mod(np.pi - theta, 2 * np.pi)  # as (-pi, pi], like kin


def appendix_g_theta(
    x_c: ArrayLike,
    y_c: ArrayLike,
    alpha: ArrayLike,
    SA: float = 170.0,
    L: float = 130.0,
    R: float = 290.0,
    r: float = 130.0,
) -> NDArray[np.complex128]:
    """Appendix G's IK: ``t = (-e1 - sqrt(e1^2 + e2^2 - e3^2)) / (e3 - e2)``, ``theta = 2 atan(t)``: the ``-`` root.

    In rad; complex where a leg cannot reach, as MATLAB's ``sqrt`` makes it (Appendix G keeps a point when every
    ``imag(theta)`` is 0). Where it is real it is working mode ``"---"``: not the mode of Appendix F.

    Examples
    --------
    >>> np.degrees(appendix_g_theta(50.0, 50.0, np.radians(30)).real).round(2).tolist()
    [-145.99, -9.51, 71.36]
    """
    e1, e2, e3 = _appendix_e(x_c, y_c, alpha, SA, L, R, r)
    with np.errstate(divide="ignore", invalid="ignore"):  # e3 = e2: t = inf, theta = 180 deg, as in MATLAB
        t = (-e1 - np.emath.sqrt(e1 * e1 + e2 * e2 - e3 * e3)) / (e3 - e2)
        return 2 * np.arctan(t.astype(complex))


def appendix_g_points(
    alpha: float, grid: ArrayLike | None = None, SA: float = 170.0, L: float = 130.0, R: float = 290.0, r: float = 130.0
) -> NDArray[np.float64]:
    """Appendix G's ``points`` array as its MATLAB code leaves it: ``zeros(2, 2*180)``, then one column per kept pose.

    The grid is ``x_c = y_c = -150:6:150`` (mm), ``x_c`` in the outer loop. MATLAB grows the array past 360
    columns if more poses are kept; if fewer, the unused columns stay ``(0, 0)`` and are plotted there.

    Returns
    -------
    ndarray, shape (2, max(360, kept))

    Examples
    --------
    At 60 deg, 298 grid points are kept (the origin among them), so 62 unused columns also plot at (0, 0):

    >>> pts = appendix_g_points(np.radians(60))
    >>> pts.shape, int(np.all(pts == 0, axis=0).sum())
    ((2, 360), 63)
    """
    g = np.arange(-150.0, 151.0, 6.0) if grid is None else np.asarray(grid, dtype=float)
    X, Y = np.meshgrid(g, g, indexing="ij")  # j (x) outer, k (y) inner, as the loops run
    theta = appendix_g_theta(X, Y, alpha, SA, L, R, r)
    kept = np.all(np.abs(theta.imag) == 0, axis=-1).ravel()
    points = np.zeros((2, max(360, int(kept.sum()))))
    points[:, : kept.sum()] = np.stack([X.ravel()[kept], Y.ravel()[kept]])
    return points
