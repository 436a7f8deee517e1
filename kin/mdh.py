r"""Craig's modified Denavit-Hartenberg (MDH, "proximal") convention.

The transform of frame :math:`n` in frame :math:`n-1` is (report Eq. 2)

.. math::

    {}^{n-1}_{\;\;n}T = R_X(\alpha_{n-1})\, D_X(a_{n-1})\, R_Z(\theta_n)\, D_Z(d_n)
    = \begin{bmatrix}
      c\theta_n & -s\theta_n & 0 & a_{n-1} \\
      s\theta_n c\alpha_{n-1} & c\theta_n c\alpha_{n-1} & -s\alpha_{n-1} & -s\alpha_{n-1} d_n \\
      s\theta_n s\alpha_{n-1} & c\theta_n s\alpha_{n-1} & c\alpha_{n-1} & c\alpha_{n-1} d_n \\
      0 & 0 & 0 & 1 \end{bmatrix}

and a serial chain is the ordered product of its link transforms (Eq. 3).
Lengths are in millimetres and angles in radians throughout.

One function, :func:`mdh_transform`, serves both worlds: given sympy
expressions it returns an exact ``sympy.Matrix``; given numbers or arrays it
returns a numpy array of shape ``(..., 4, 4)``, broadcasting over the inputs.
"""

import numpy as np
import sympy as sp

from ._check import finite_array

__all__ = ["mdh_transform", "chain", "cumulative"]


def _is_symbolic(*args):
    return any(isinstance(a, sp.Basic) for a in args)


def mdh_transform(alpha, a, theta, d):
    r"""Link transform :math:`{}^{n-1}_{\;\;n}T` of Craig's modified DH convention (Eq. 2).

    Parameters
    ----------
    alpha : float, array_like or sympy expression
        Link twist :math:`\alpha_{n-1}` (rad), about :math:`X_{n-1}`.
    a : float, array_like or sympy expression
        Link length :math:`a_{n-1}` (mm), along :math:`X_{n-1}`.
    theta : float, array_like or sympy expression
        Joint angle :math:`\theta_n` (rad), about :math:`Z_n`.
    d : float, array_like or sympy expression
        Link offset :math:`d_n` (mm), along :math:`Z_n`.

    Returns
    -------
    T : sympy.Matrix, shape (4, 4), or ndarray, shape (..., 4, 4)
        A sympy matrix if any argument is symbolic, otherwise a numpy array
        whose leading shape is the broadcast shape of the inputs.

    Examples
    --------
    >>> import numpy as np
    >>> T = mdh_transform(np.pi / 2, 0.0, 0.0, 10.0)
    >>> np.round(T, 12) + 0.0
    array([[  1.,   0.,   0.,   0.],
           [  0.,   0.,  -1., -10.],
           [  0.,   1.,   0.,   0.],
           [  0.,   0.,   0.,   1.]])
    >>> import sympy as sp
    >>> t = sp.Symbol("theta_2")
    >>> mdh_transform(sp.pi / 2, 0, t, 0)
    Matrix([
    [cos(theta_2), -sin(theta_2),  0, 0],
    [           0,             0, -1, 0],
    [sin(theta_2),  cos(theta_2),  0, 0],
    [           0,             0,  0, 1]])
    """
    if _is_symbolic(alpha, a, theta, d):
        ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
        return sp.Matrix(
            [
                [ct, -st, 0, a],
                [st * ca, ct * ca, -sa, -sa * d],
                [st * sa, ct * sa, ca, ca * d],
                [0, 0, 0, 1],
            ]
        )
    args = [finite_array(v, name) for v, name in zip((alpha, a, theta, d), ("alpha", "a", "theta", "d"))]
    try:
        alpha, a, theta, d = np.broadcast_arrays(*args)
    except ValueError as exc:
        shapes = ", ".join(f"{n}{v.shape}" for n, v in zip(("alpha", "a", "theta", "d"), args))
        raise ValueError(f"MDH parameters do not broadcast together: {shapes}") from exc
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    T = np.zeros(alpha.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 3] = ct, -st, a
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st * ca, ct * ca, -sa, -sa * d
    T[..., 2, 0], T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = st * sa, ct * sa, ca, ca * d
    T[..., 3, 3] = 1.0
    return T


def chain(transforms):
    r"""Product of link transforms, :math:`{}^0_nT = {}^0_1T\,{}^1_2T \cdots {}^{n-1}_{\;\;n}T` (Eq. 3).

    Parameters
    ----------
    transforms : sequence of sympy.Matrix, or ndarray, shape (..., n, 4, 4)
        The link transforms in order from the base. For numpy input the
        link index is the third-last axis.

    Returns
    -------
    T : sympy.Matrix or ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> links = mdh_transform(0.0, [0.0, 300.0], 0.0, 0.0)   # two links, a = 0 and 300
    >>> chain(links)[:3, 3]
    array([300.,   0.,   0.])
    """
    if isinstance(transforms, np.ndarray):
        return cumulative(transforms)[..., -1, :, :]
    return cumulative(transforms)[-1]


def cumulative(transforms):
    r"""Running products :math:`{}^0_1T, {}^0_2T, \ldots, {}^0_nT` of a chain (Eq. 3).

    Parameters
    ----------
    transforms : sequence of sympy.Matrix, or ndarray, shape (..., n, 4, 4)

    Returns
    -------
    list of sympy.Matrix, or ndarray, shape (..., n, 4, 4)
        The frame-0 pose of every frame of the chain.

    Examples
    --------
    >>> import numpy as np
    >>> links = mdh_transform(0.0, [100.0, 200.0], 0.0, 0.0)
    >>> cumulative(links)[:, 0, 3]
    array([100., 300.])
    """
    if isinstance(transforms, np.ndarray):
        out = np.array(transforms, dtype=float, copy=True)
        for i in range(1, out.shape[-3]):  # over links (a handful), not over samples
            out[..., i, :, :] = out[..., i - 1, :, :] @ out[..., i, :, :]
        return out
    out = [sp.Matrix(transforms[0])]
    for T in transforms[1:]:
        out.append(out[-1] * T)
    return out
