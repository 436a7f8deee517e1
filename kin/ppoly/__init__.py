r"""Piecewise polynomials in local time, the common currency of the trajectory generators.

Two representations of a curve made of pieces:

* :class:`PiecewisePolynomial`: segment ``k`` is :math:`p_k(\tau) = \sum_j c_{k,j} \tau^j` for
  :math:`0 \le \tau \le T_k`, starting at global time :math:`t_0 + T_0 + \dots + T_{k-1}`. Local time
  keeps the powers small (the report's global-time form, Eq. 49, grows as :math:`t^n`). It is exact:
  values, derivatives, the jumps of derivatives at the boundaries, the integral of a squared derivative
  (Eq. 48) and the largest absolute derivative all come from the coefficients.
  :meth:`PiecewisePolynomial.to_ppoly` hands the same curve to :class:`scipy.interpolate.PPoly`.
* :class:`PiecewiseChebyshev`: piece ``i`` is a Chebyshev series in :math:`x \in [-1, 1]` mapped onto
  :math:`[b_i, b_{i+1}]`. :meth:`PiecewiseChebyshev.fit` builds it from any function that is smooth
  (analytic) inside each piece, such as the joint angles that the inverse kinematics gives along a
  straight line, to a stated tolerance; the series is then differentiated and integrated exactly, and a
  second, independent fit checks every figure computed from it.

Units: time in seconds; the values in whatever the coefficients carry (rad for joints, mm for positions).

Modules
-------
``polynomial`` (:class:`PiecewisePolynomial`, :func:`falling_factorial`, the tolerances) and ``chebyshev``
(:class:`PiecewiseChebyshev`).
"""

from .chebyshev import PiecewiseChebyshev
from .polynomial import (
    CHOP_TOL,
    FIT_AGREE_RTOL,
    FIT_TOL,
    JUMP_RTOL,
    MAX_NODES,
    MAX_SPLITS,
    NORM_RTOL,
    QUAD_LIMIT,
    QUAD_RTOL,
    ROOT_IMAG_TOL,
    ROUNDING_EPS,
    SPLIT_TERMS,
    TIME_SLACK,
    PiecewisePolynomial,
    falling_factorial,
)

__all__ = [
    "CHOP_TOL",
    "FIT_TOL",
    "JUMP_RTOL",
    "MAX_NODES",
    "MAX_SPLITS",
    "NORM_RTOL",
    "QUAD_RTOL",
    "ROOT_IMAG_TOL",
    "SPLIT_TERMS",
    "TIME_SLACK",
    "PiecewiseChebyshev",
    "PiecewisePolynomial",
    "falling_factorial",
]
