r"""The 5-DOF arm as a URDF, for ROS, pinocchio, Robotics Toolbox or a URDF viewer.

A URDF joint moves its child link by ``origin * R_axis(q)``: a fixed transform, then a rotation
about the joint's axis. A row of Table 1 (Craig's modified DH, Eq. 2) has that shape, because
:math:`R_Z(\theta_n)` and :math:`D_Z(d_n)` commute:

.. math::

    {}^{n-1}_{\;\;n}T = \underbrace{R_X(\alpha_{n-1})\, D_X(a_{n-1})\, D_Z(d_n)}_{\text{origin}}\; R_Z(\theta_n),

so joint ``thetaN`` of the URDF has the origin of row N (with the joint angle at 0) and the axis
``0 0 1``, and link ``linkN`` *is* frame {N}. A joint value in kin is the same number in the URDF
(same sign, same zero), and the chain from ``base_link`` (frame {0}) to ``tool`` (fixed on frame
{5}, the end of the chain) equals :meth:`kin.lynx.Lynxmotion.transforms` ``(q)[-1]``.

Units are the URDF's: metres and radians (kin's millimetres / 1000). The origins are evaluated
from the exact (sympy) rows of Table 1, so a twist of 90 deg gives exact zeros and ones, and every
number is written as its shortest exact text (Python's repr: a float survives the round trip unchanged).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import sympy as sp

from .lynx.model import ANGLE_TOL, DIMENSIONS
from .mdh import mdh_transform

if TYPE_CHECKING:  # Lynxmotion.to_urdf imports this module
    from .lynx.arm import Lynxmotion

__all__ = ["EFFORT", "LINK_RADIUS", "VELOCITY", "to_urdf"]

#: URDF limits need an effort (N m): about the stall torque of a large hobby servo (HS-805BB: 2.4 N m at 6 V).
EFFORT = 2.5
#: URDF limits need a velocity (rad/s): a standard hobby servo's no-load speed (HS-485HB: 60 deg in 0.17-0.20 s).
VELOCITY = 5.5
#: Radius of the links' cylinders, as a fraction of the reach ``L1 + L2 + L3`` (visual only).
LINK_RADIUS = 0.03

_TWO_PI = 2.0 * math.pi


class _Origin(NamedTuple):
    xyz: tuple[float, float, float]  # m
    rpy: tuple[float, float, float]  # rad


def _num(value: float) -> str:
    """Shortest text that reads back as the same float; no ``-0``."""
    return repr(float(value) + 0.0)


def _vec(values: tuple[float, ...]) -> str:
    return " ".join(_num(v) for v in values)


def _shape(value: float) -> str:
    """A number of the drawing (m, rad): to a micrometre or a microradian, which a viewer cannot show anyway."""
    return _num(round(value, 6))


def _shapes(values: tuple[float, ...]) -> str:
    return " ".join(_shape(v) for v in values)


def _rpy(r: list[list[float]]) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of a rotation matrix (rows): ``R = R_z(yaw) R_y(pitch) R_x(roll)``."""
    pitch = math.atan2(-r[2][0], math.hypot(r[0][0], r[1][0]))
    if math.hypot(r[0][0], r[1][0]) < 1e-12:  # pitch = +-90 deg: only roll - yaw (or roll + yaw) is defined
        return (math.atan2(-r[1][2], r[1][1]), pitch, 0.0)
    return (math.atan2(r[2][1], r[2][2]), pitch, math.atan2(r[1][0], r[0][0]))


def _origins(arm: Lynxmotion) -> list[_Origin]:
    """The fixed part ``R_X(alpha) D_X(a) D_Z(d)`` of each row of Table 1, in metres."""
    values = dict(zip(DIMENSIONS, (sp.Rational(v) for v in arm.dimensions)))  # exact: a float is a rational
    out = []
    for row in arm.dh_table(symbolic=True):
        exact = mdh_transform(row.alpha, row.a, row.theta, row.d).subs(values).subs(row.theta, 0)
        T: list[list[float]] = np.array(exact, dtype=float).tolist()
        out.append(_Origin((T[0][3] / 1000.0, T[1][3] / 1000.0, T[2][3] / 1000.0), _rpy([r[:3] for r in T[:3]])))
    return out


def _cylinder(to: tuple[float, float, float], radius: float) -> str:
    """A cylinder from the link's origin to the point ``to`` (m), or nothing if that is the origin."""
    length = math.dist((0.0, 0.0, 0.0), to)
    if length < 1e-12:
        return ""
    # the cylinder's axis is its local z: pitch it onto the segment, then yaw it round
    pitch = math.atan2(math.hypot(to[0], to[1]), to[2])
    yaw = math.atan2(to[1], to[0])
    middle = tuple(0.5 * c for c in to)
    return (
        f'    <visual>\n      <origin xyz="{_shapes(middle)}" rpy="0 {_shape(pitch)} {_shape(yaw)}"/>\n'
        f'      <geometry><cylinder radius="{_shape(radius)}" length="{_shape(length)}"/></geometry>\n'
        f'      <material name="link"/>\n    </visual>\n'
    )


def _servo(radius: float) -> str:
    """A short, wider cylinder along the joint axis (the link frame's z): where the servo sits."""
    return (
        '    <visual>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
        f'      <geometry><cylinder radius="{_shape(1.3 * radius)}" length="{_shape(2.6 * radius)}"/></geometry>\n'
        '      <material name="servo"/>\n    </visual>\n'
    )


def _joint(n: int, parent: str, origin: _Origin, limits: tuple[float, float]) -> str:
    lo, hi = limits
    # kin compares angles modulo 2 pi (Lynxmotion.within_limits): a range of a full turn admits every angle
    free = not (math.isfinite(lo) and math.isfinite(hi)) or hi - lo >= _TWO_PI - ANGLE_TOL
    kind, bounds = ("continuous", "") if free else ("revolute", f'lower="{_num(lo)}" upper="{_num(hi)}" ')
    return (
        f'  <joint name="theta{n}" type="{kind}">\n'
        f'    <parent link="{parent}"/>\n    <child link="link{n}"/>\n'
        f'    <origin xyz="{_vec(origin.xyz)}" rpy="{_vec(origin.rpy)}"/>\n'
        '    <axis xyz="0 0 1"/>\n'
        f'    <limit {bounds}effort="{_num(EFFORT)}" velocity="{_num(VELOCITY)}"/>\n'
        "  </joint>\n"
    )


def _path(path: object) -> Path:
    if isinstance(path, (str, os.PathLike)) and str(path):
        return Path(path)
    raise ValueError(f"path must be a file name or path (or None), got {path!r:.60}")


def to_urdf(arm: Lynxmotion, path: str | os.PathLike[str] | None = None) -> str:
    r"""The URDF of an arm: its dimensions and joint limits, in metres and radians.

    Joints ``theta1`` .. ``theta5`` follow kin's sign and zero: each has the origin
    :math:`R_X(\alpha_{n-1})\, D_X(a_{n-1})\, D_Z(d_n)` of its row of Table 1 (Eq. 2) and turns
    about its link's z axis, so the chain from ``base_link`` to the link ``tool`` is
    ``arm.transforms(q)[-1]`` (Eq. 3), in metres. A joint with a bounded range is ``revolute``
    with ``arm.limits``; one that kin leaves free (an infinite limit, or a range of a full turn,
    which kin's :meth:`~kin.lynx.Lynxmotion.within_limits` compares modulo 2 pi so that it admits
    every angle) is ``continuous``. The URDF compares the number itself: wrap angles
    (:func:`kin.wrap`) before checking them against its limits. Each link is drawn as a
    cylinder to the next joint's origin and each joint as a servo-sized cylinder on its axis.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    path : str or os.PathLike, optional
        Also write the text to this file (UTF-8).

    Returns
    -------
    str
        The URDF document (robot ``lynxmotion``; links ``base_link``, ``link1`` .. ``link5``,
        ``tool``).

    Raises
    ------
    ValueError
        If ``arm`` is not a :class:`kin.lynx.Lynxmotion` or ``path`` is not a file name.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> text = to_urdf(Lynxmotion())
    >>> import re
    >>> re.findall(r'<joint name="(\w+)" type="(\w+)"', text)[:3]   # theta2 is the one joint kin restricts
    [('theta1', 'continuous'), ('theta2', 'revolute'), ('theta3', 'continuous')]
    >>> re.findall(r'<origin xyz="([^"]*)" rpy="([^"]*)"/>\n    <axis', text)[4]   # theta5: d5 = L3 = 0.15 m
    ('0.0 -0.15 0.0', '1.5707963267948966 0.0 0.0')
    """
    if not (callable(getattr(arm, "dh_table", None)) and isinstance(getattr(arm, "limits", None), tuple)):
        raise ValueError(f"arm must be a kin.lynx.Lynxmotion, got {arm!r:.60}")
    target = None if path is None else _path(path)
    origins = _origins(arm)
    radius = LINK_RADIUS * (arm.L1 + arm.L2 + arm.L3) / 1000.0
    parts = [
        '<?xml version="1.0"?>\n',
        "<!-- kin.urdf: Lynxmotion arm "
        + ", ".join(f"{k} = {_num(v)} mm" for k, v in zip(("d1", "L1", "L2", "L3"), arm.dimensions))
        + "; frames of Table 1 (modified DH), joint values as in kin (rad) -->\n",
        '<robot name="lynxmotion">\n',
        '  <material name="link"><color rgba="0.55 0.57 0.6 1"/></material>\n',
        '  <material name="servo"><color rgba="0.1 0.1 0.12 1"/></material>\n',
        '  <material name="tool"><color rgba="0.85 0.33 0.1 1"/></material>\n',
        f'  <link name="base_link">\n{_cylinder(origins[0].xyz, 1.5 * radius)}  </link>\n',
    ]
    for n in range(1, 6):
        parts.append(_joint(n, "base_link" if n == 1 else f"link{n - 1}", origins[n - 1], arm.limits[n - 1]))
        to_next = origins[n].xyz if n < 5 else (0.0, 0.0, 0.0)
        parts.append(f'  <link name="link{n}">\n{_servo(radius)}{_cylinder(to_next, radius)}  </link>\n')
    size = _shapes((2 * radius, 2 * radius, radius))
    parts += [
        '  <joint name="tool_mount" type="fixed">\n    <parent link="link5"/>\n    <child link="tool"/>\n'
        '    <origin xyz="0 0 0" rpy="0 0 0"/>\n  </joint>\n',
        f'  <link name="tool">\n    <visual>\n      <origin xyz="0 0 {_shape(radius / 2)}" rpy="0 0 0"/>\n'
        f'      <geometry><box size="{size}"/></geometry>\n      <material name="tool"/>\n    </visual>\n  </link>\n',
        "</robot>\n",
    ]
    text = "".join(parts)
    if target is not None:
        target.write_text(text, encoding="utf-8")
    return text
