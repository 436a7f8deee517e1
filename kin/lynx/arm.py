"""The :class:`Lynxmotion` arm: the object students use, each method a few lines over a topic module of kin.lynx."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, overload

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from . import fk, frame, ik, paths, velocity, workspace
from .checks import _DEFAULT_LIMITS, _length, _limits
from .model import (
    _TWO_PI,
    ANGLE_TOL,
    DAMPING,
    MIN_LINK_RATIO,
    REACH_RTOL,
    SINGULAR_TOL,
    Elbow,
    Float,
    MDHRow,
    Shoulder,
    _Geometry,
)
from .workspace import WorkspaceSamples, WorkspaceSection


@dataclass(frozen=True)
class Lynxmotion:
    r"""The 5-DOF arm of Part I in Craig's modified DH convention (Table 1).

    ==========  =================  ====================  ===========  ================
    joint n     :math:`a_{n-1}`    :math:`\alpha_{n-1}`  :math:`d_n`  :math:`\theta_n`
    ==========  =================  ====================  ===========  ================
    1           0                  0                     d1           theta1
    2           0                  90 deg                0            theta2
    3           L1                 0                     0            theta3
    4           L2                 0                     0            theta4
    5           0                  90 deg                L3           theta5
    ==========  =================  ====================  ===========  ================

    :math:`{}^0_5T = {}^0_1T\,{}^1_2T\,{}^2_3T\,{}^3_4T\,{}^4_5T` (Eq. 3), each factor from
    :func:`kin.mdh.mdh_transform` (Eq. 2).

    Parameters
    ----------
    d1, L1, L2, L3 : float
        Base height, upper arm, forearm and wrist offset (mm). The defaults are the values of
        Eq. 6 and Table 1. ``L1`` and ``L2`` must be positive (at least :data:`MIN_LENGTH` and
        :data:`MIN_LINK_RATIO` of the arm's size), ``d1`` and ``L3`` non-negative, all at most
        :data:`MAX_LENGTH`.
    limits : 5 (low, high) pairs, optional
        Joint ranges (rad), from section 1.3: theta1, theta3, theta4 in [0, 2 pi], theta2 in
        [0, pi], theta5 unlimited (``-inf, inf``). Stored as a tuple of float pairs. Angles are
        compared modulo 2 pi (see :meth:`within_limits`).

    Raises
    ------
    ValueError
        For a dimension or limit that is not a finite number (inf is allowed as a limit), out of
        its range, or limits that are not 5 pairs with low <= high.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.fk([0, 0, 0, 0, 0])            # arm stretched along x, wrist offset down
    array([600.,   0., -50.,   0.,   0.])
    >>> Lynxmotion(L1=True)
    Traceback (most recent call last):
    ...
    ValueError: L1 must be a finite number (mm), got True
    """

    d1: float = 100.0
    L1: float = 300.0
    L2: float = 300.0
    L3: float = 150.0
    limits: tuple[tuple[float, float], ...] = field(default=_DEFAULT_LIMITS)

    def __post_init__(self) -> None:
        d1 = _length(self.d1, "d1", positive=False)
        L1 = _length(self.L1, "L1", positive=True)
        L2 = _length(self.L2, "L2", positive=True)
        L3 = _length(self.L3, "L3", positive=False)
        size = d1 + L1 + L2 + L3
        for name, value in (("L1", L1), ("L2", L2)):
            if value < MIN_LINK_RATIO * size:
                raise ValueError(
                    f"{name} = {value:g} mm is too short beside the arm's size d1 + L1 + L2 + L3 = "
                    f"{size:g} mm: L1 and L2 must each be at least {MIN_LINK_RATIO:g} of it, "
                    f"or the elbow angle is lost to rounding"
                )
        limits = _limits(self.limits)
        for name, value in (("d1", d1), ("L1", L1), ("L2", L2), ("L3", L3), ("limits", limits)):
            object.__setattr__(self, name, value)
        lim = np.array(limits)
        full = (lim[:, 1] - lim[:, 0]) >= _TWO_PI - ANGLE_TOL
        object.__setattr__(self, "_g", _Geometry(d1, L1, L2, L3, L1 + L2, abs(L1 - L2), REACH_RTOL * size))
        object.__setattr__(self, "_full", full)
        object.__setattr__(self, "_lo", np.where(full, 0.0, lim[:, 0]))
        object.__setattr__(self, "_hi", np.where(full, np.inf, lim[:, 1]))

    # private caches set in __post_init__ (not dataclass fields: equality and hashing use the fields)
    _g: _Geometry = field(init=False, repr=False, compare=False)
    _full: NDArray[np.bool_] = field(init=False, repr=False, compare=False)
    _lo: Float = field(init=False, repr=False, compare=False)
    _hi: Float = field(init=False, repr=False, compare=False)

    # ------------------------------------------------------------------ description
    @property
    def dimensions(self) -> tuple[float, float, float, float]:
        """``(d1, L1, L2, L3)`` in mm.

        Examples
        --------
        >>> Lynxmotion(L3=0).dimensions
        (100.0, 300.0, 300.0, 0.0)
        """
        return (self.d1, self.L1, self.L2, self.L3)

    # ------------------------------------------------------------------ forward
    @overload
    def dh_table(self, symbolic: Literal[False] = ...) -> tuple[MDHRow[float], ...]: ...
    @overload
    def dh_table(self, symbolic: Literal[True]) -> tuple[MDHRow[sp.Expr], ...]: ...
    def dh_table(self, symbolic: bool = False) -> tuple[MDHRow[float], ...] | tuple[MDHRow[sp.Expr], ...]:
        """The rows of Table 1 (modified DH), the source of the symbolic chain.

        See :func:`kin.lynx.fk.dh_table`.
        """
        return fk.dh_table(self, symbolic)

    def fk(self, q: ArrayLike) -> Float:
        """Forward kinematics: pose of the end of the chain (Eq. 5 and Eq. 6).

        See :func:`kin.lynx.fk.fk`.
        """
        return fk.fk(self, q)

    def transforms(self, q: ArrayLike) -> Float:
        """Frame-0 transforms of the joint frames {1}..{5} (Eq. 3), for drawing and for frames.

        See :func:`kin.lynx.fk.transforms`.
        """
        return fk.transforms(self, q)

    def symbolic_fk(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        """The symbolic end transform :math:`{}^0_5T` (Eq. 3) as a sympy matrix.

        See :func:`kin.lynx.fk.symbolic_fk`.
        """
        return fk.symbolic_fk(self, symbolic_dimensions)

    def symbolic_position(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        """The position of the end of the chain: Eq. 6 for general dimensions.

        See :func:`kin.lynx.fk.symbolic_position`.
        """
        return fk.symbolic_position(self, symbolic_dimensions)

    def symbolic_transforms(self, symbolic_dimensions: bool = False) -> list[sp.Matrix]:
        """Symbolic frame-0 transforms of frames {1}..{5} (Eq. 3).

        See :func:`kin.lynx.fk.symbolic_transforms`.
        """
        return fk.symbolic_transforms(self, symbolic_dimensions)

    # ------------------------------------------------------------------ velocity kinematics
    def jacobian(self, q: ArrayLike) -> Float:
        r"""The analytic Jacobian :math:`J = \partial [x, y, z, \psi, \mu] / \partial q` of the pose of Eq. 6.

        See :func:`kin.lynx.velocity.jacobian`.
        """
        return velocity.jacobian(self, q)

    def jacobian_dot(self, q: ArrayLike, qd: ArrayLike) -> Float:
        r"""The time derivative :math:`\dot J = \sum_k (\partial J / \partial\theta_k)\,\dot\theta_k` along a motion.

        See :func:`kin.lynx.velocity.jacobian_dot`.
        """
        return velocity.jacobian_dot(self, q, qd)

    def geometric_jacobian(self, q: ArrayLike) -> Float:
        """The geometric Jacobian of the origin of frame {5} in frame {0} (Robotics Toolbox's ``jacob0``).

        See :func:`kin.lynx.velocity.geometric_jacobian`.
        """
        return velocity.geometric_jacobian(self, q)

    def manipulability(self, q: ArrayLike) -> float | Float:
        r"""Manipulability :math:`|\det J| = L_1 L_2\,|\sin\theta_3|\,|r|` of the analytic Jacobian (mm^3).

        See :func:`kin.lynx.velocity.manipulability`.
        """
        return velocity.manipulability(self, q)

    def singularity(self, q: ArrayLike, tol: float = SINGULAR_TOL) -> str | NDArray[np.object_] | None:
        r"""Name the singularity of a configuration, or None: where :math:`\det J = 0` (Eq. 6 differentiated).

        See :func:`kin.lynx.velocity.singularity`.
        """
        return velocity.singularity(self, q, tol)

    def joint_rates(self, q: ArrayLike, xd: ArrayLike, damping: float = DAMPING) -> Float:
        r"""Resolved-rate motion: the joint velocities that give the pose rate ``xd``, :math:`J\dot q = \dot x`.

        See :func:`kin.lynx.velocity.joint_rates`.
        """
        return velocity.joint_rates(self, q, xd, damping)

    def symbolic_jacobian(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        r"""The analytic Jacobian of the pose of Eq. 6, :math:`\partial[x, y, z, \psi, \mu]/\partial q`, in sympy.

        See :func:`kin.lynx.velocity.symbolic_jacobian`.
        """
        return velocity.symbolic_jacobian(self, symbolic_dimensions)

    def symbolic_jacobian_det(self, symbolic_dimensions: bool = False) -> sp.Expr:
        r"""Det J derived with sympy and factored: :math:`-L_1 L_2 \sin\theta_3\, r` (a few seconds, once).

        See :func:`kin.lynx.velocity.symbolic_jacobian_det`.
        """
        return velocity.symbolic_jacobian_det(self, symbolic_dimensions)

    # ------------------------------------------------------------------ workspace
    @overload
    def sample_workspace(self, n: int, rng: Any = ..., return_q: Literal[False] = ...) -> Float: ...
    @overload
    def sample_workspace(self, n: int, rng: Any = ..., *, return_q: Literal[True]) -> WorkspaceSamples: ...
    def sample_workspace(self, n: int, rng: Any = None, return_q: bool = False) -> Float | WorkspaceSamples:
        """Positions of the end of the chain for ``n`` random joint vectors within the ranges.

        See :func:`kin.lynx.workspace.sample_workspace`.
        """
        return workspace.sample_workspace(self, n, rng, return_q)

    def workspace_section(self, max_step: float = 0.01) -> WorkspaceSection:
        """The exact boundary of the workspace in the arm's vertical half-plane ``(r >= 0, z)``.

        See :func:`kin.lynx.workspace.workspace_section`.
        """
        return workspace.workspace_section(self, max_step)

    def workspace_volume(self) -> float:
        """The exact volume of the workspace of the end of the chain (mm^3).

        See :func:`kin.lynx.workspace.workspace_volume`.
        """
        return workspace.workspace_volume(self)

    @cached_property
    def _section(self) -> WorkspaceSection:
        return self.workspace_section()

    def within_limits(self, q: ArrayLike) -> bool | NDArray[np.bool_]:
        """Whether joint vectors lie within the joint ranges.

        See :func:`kin.lynx.workspace.within_limits`.
        """
        return workspace.within_limits(self, q)

    # ------------------------------------------------------------------ inverse (poses)
    def ik_all(self, pose: ArrayLike) -> Float:
        """Every inverse-kinematics solution of one pose (Eq. 18, corrected).

        See :func:`kin.lynx.ik.ik_all`.
        """
        return ik.ik_all(self, pose)

    def ik(
        self,
        pose: ArrayLike,
        elbow: Elbow = "up",
        shoulder: Shoulder = "front",
        *,
        near: ArrayLike | None = None,
        limits: bool = False,
    ) -> Float:
        """One inverse-kinematics solution per pose, vectorised over a batch (Eq. 18, corrected).

        See :func:`kin.lynx.ik.ik`.
        """
        return ik.ik(self, pose, elbow, shoulder, near=near, limits=limits)

    def ik_path(
        self, poses: ArrayLike, q0: ArrayLike | None = None, *, elbow: Elbow = "up", shoulder: Shoulder = "front"
    ) -> Float:
        """Inverse kinematics along a path, keeping one branch without jumps.

        See :func:`kin.lynx.paths.ik_path`.
        """
        return paths.ik_path(self, poses, q0, elbow=elbow, shoulder=shoulder)

    # ------------------------------------------------------------------ inverse (frames)
    def ik_frame(self, T: ArrayLike, *, strict: bool = False) -> Float:
        """Every joint solution that puts frame {5} at the homogeneous transform ``T``.

        See :func:`kin.lynx.frame.ik_frame`.
        """
        return frame.ik_frame(self, T, strict=strict)

    def pose_of_frame(self, T: ArrayLike) -> Float:
        """The report's pose vector ``[x, y, z, psi, mu]`` of an end frame, with the front shoulder.

        See :func:`kin.lynx.frame.pose_of_frame`.
        """
        return frame.pose_of_frame(self, T)

    # ------------------------------------------------------------------ other tools
    def to_urdf(self, path: str | os.PathLike[str] | None = None) -> str:
        """The arm as a URDF text (metres, radians; joints theta1..theta5 as in kin), also written to ``path``.

        See :func:`kin.urdf.to_urdf`.
        """
        from ..urdf import to_urdf  # here, not at the top: only this method needs it

        return to_urdf(self, path)
