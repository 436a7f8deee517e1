"""The :class:`Planar3RRR` robot: its geometry, and each kinematic method a few lines over a topic module."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, positive_scalar, sample_budget
from . import fk, ik, velocity, workspace
from .model import LENGTH_RANGE, MAX_ASPECT, PHI, REACH_TOL, Float, Mode, _Geometry


# ------------------------------------------------------------------------------------------ the robot
@dataclass(frozen=True)
class Planar3RRR:
    r"""Planar 3-RRR parallel robot (report Part II, Table 5, geometry of Appendix F).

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

    Raises
    ------
    ValueError
        For a length that is not a finite number, not positive, outside :data:`LENGTH_RANGE`, or
        dimensions spread by more than :data:`MAX_ASPECT`.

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

    def __post_init__(self) -> None:
        lo, hi = LENGTH_RANGE
        values = {}
        for name in ("SA", "L", "R", "r"):
            value = positive_scalar(getattr(self, name), name, unit="mm")
            if not lo <= value <= hi:
                raise ValueError(
                    f"{name} = {value:g} mm is outside the supported range {lo:g} .. {hi:g} mm "
                    f"(areas in mm^2 must stay representable)"
                )
            values[name] = value
            object.__setattr__(self, name, value)
        spread = max(values.values()) / min(values.values())
        if spread > MAX_ASPECT:
            dims = ", ".join(f"{k} = {v:g}" for k, v in values.items())
            raise ValueError(
                f"the dimensions {dims} mm differ by a factor of {spread:.3g}, above the supported "
                f"{MAX_ASPECT:g}: the smaller ones would be lost in the rounding of the larger"
            )

    # derived constants, computed once (cached_property writes to the instance dict: fine when frozen)
    @cached_property
    def _base(self) -> Float:
        base = self.R * np.stack([np.cos(PHI), np.sin(PHI)], axis=-1)
        base.flags.writeable = False
        return base

    @cached_property
    def _base_z(self) -> NDArray[np.complex128]:
        return self._base[:, 0] + 1j * self._base[:, 1]

    @cached_property
    def _scale(self) -> float:
        return max(self.SA, self.L, self.R, self.r)

    @cached_property
    def _geometry(self) -> _Geometry:
        bx, by, phi = (tuple(float(v) for v in col) for col in (self._base[:, 0], self._base[:, 1], PHI))
        return _Geometry(
            self.SA,
            self.L,
            self.r,
            (bx[0], bx[1], bx[2]),
            (by[0], by[1], by[2]),
            (phi[0], phi[1], phi[2]),
            self.SA + self.L,
            abs(self.SA - self.L),
            REACH_TOL * (self.SA + self.L),
        )

    # ------------------------------------------------------------------------------------------ geometry
    @property
    def base_joints(self) -> Float:
        """Base joints :math:`B_i` in {B}, shape (3, 2) (mm): Eq. 38.

        Examples
        --------
        >>> Planar3RRR().base_joints.round(3).tolist()
        [[0.0, 290.0], [-251.147, -145.0], [251.147, -145.0]]
        """
        return self._base.copy()

    def platform_joints(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> Float:
        """Platform joints :math:`P_i = C + r(\\cos(\\alpha + \\varphi_i), \\sin(\\alpha + \\varphi_i))` in {B} (mm).

        Eq. 34 and Eq. 35 with the rotation of Eq. 37, in the geometry of Appendix F: the report's Eq. 35
        and Eq. 36 put :math:`P_1` at ``alpha`` instead of ``alpha + 90 deg``.

        Parameters
        ----------
        x, y : array_like
            Centre :math:`(X_c, Y_c)` of the platform (mm): with ``alpha`` the pose of Eq. 33.
        alpha : array_like
            Orientation of the platform (rad). The three broadcast together to a shape (...).

        Returns
        -------
        ndarray, shape (..., 3, 2)

        Examples
        --------
        >>> Planar3RRR().platform_joints(0.0, 0.0, 0.0).round(3).tolist()
        [[0.0, 130.0], [-112.583, -65.0], [112.583, -65.0]]
        """
        x, y, alpha = self._pose(x, y, alpha)
        ang = alpha[..., None] + PHI  # Eq. 36, corrected: phi_i = alpha + PHI[i]
        return np.stack([x[..., None] + self.r * np.cos(ang), y[..., None] + self.r * np.sin(ang)], axis=-1)

    def elbows(self, theta: ArrayLike) -> Float:
        """Elbow joints :math:`E_i = B_i + S_A (\\cos\\theta_i, \\sin\\theta_i)` (mm): the first link of Eq. 41.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuated angles (rad).

        Returns
        -------
        ndarray, shape (..., 3, 2)

        Examples
        --------
        >>> Planar3RRR().elbows([-np.pi / 2, np.pi / 6, 5 * np.pi / 6]).round(3).tolist()
        [[0.0, 120.0], [-103.923, -60.0], [103.923, -60.0]]
        """
        theta = finite_array(theta, "theta", last=3)
        return self._base + self.SA * np.stack([np.cos(theta), np.sin(theta)], axis=-1)

    def leg_lengths(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> Float:
        """Distances :math:`|P_i - E_i|` (mm), shape (..., 3): equal to ``L`` on a consistent pose.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles (rad).

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.leg_lengths(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0)).round(9).tolist()
        [130.0, 130.0, 130.0]
        """
        w = self.platform_joints(x, y, alpha) - self.elbows(theta)
        return np.hypot(w[..., 0], w[..., 1])

    def passive_angles(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> Float:
        """Angles :math:`\\psi_i` of the passive links from the x axis (Eq. 41), in (-pi, pi] (rad).

        With them ``P_i - B_i = S_A (cos theta_i, sin theta_i) + L (cos psi_i, sin psi_i)``.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles of a working mode of that pose (rad).

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> np.degrees(robot.passive_angles(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0))).round(2).tolist()
        [-160.92, -40.92, 79.08]
        """
        w = self.platform_joints(x, y, alpha) - self.elbows(theta)
        t = np.arctan2(w[..., 1], w[..., 0])
        return np.where(t <= -np.pi, np.pi, t)  # atan2 gives -pi for a tiny negative y: (-pi, pi]

    @staticmethod
    def _checked(x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> tuple[Float, Float, Float]:
        """Checked pose arrays that broadcast together (each keeps its own shape)."""
        x, y, alpha = finite_array(x, "x"), finite_array(y, "y"), finite_array(alpha, "alpha")
        try:
            shape = np.broadcast_shapes(x.shape, y.shape, alpha.shape)
        except ValueError as exc:
            raise ValueError(
                f"x, y, alpha must broadcast together, got shapes {x.shape}, {y.shape}, {alpha.shape}"
            ) from exc
        sample_budget(math.prod(shape), f"poses (x, y, alpha broadcast to shape {shape})")
        return x, y, alpha

    def _pose(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> tuple[Float, Float, Float]:
        """Checked pose arrays broadcast to one shape."""
        bx, by, ba = np.broadcast_arrays(*self._checked(x, y, alpha))
        return bx, by, ba

    # ------------------------------------------------------------------------------------------ inverse
    def reachable(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> NDArray[np.bool_]:
        """Whether every leg reaches its platform joint: ``|S_A - L| <= |P_i - B_i| <= S_A + L``.

        See :func:`kin.parallel.ik.reachable`.
        """
        return ik.reachable(self, x, y, alpha)

    def ik(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++") -> Float:
        """Actuated angles of one working mode (Eq. 40 and Eq. 47, corrected), vectorised over arrays of poses.

        See :func:`kin.parallel.ik.ik`.
        """
        return ik.ik(self, x, y, alpha, mode)

    def ik_all(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> Float:
        """Actuated angles of all 8 working modes of one pose (Eq. 40 and Eq. 47, corrected).

        See :func:`kin.parallel.ik.ik_all`.
        """
        return ik.ik_all(self, x, y, alpha)

    # ------------------------------------------------------------------------------------------ direct
    def fk(self, theta: ArrayLike) -> Float:
        """Direct kinematics: every assembly mode of the platform for given actuated angles.

        See :func:`kin.parallel.fk.fk`.
        """
        return fk.fk(self, theta)

    # ------------------------------------------------------------------------------------------ workspace

    @overload
    def workspace_area(self, alpha: float) -> float: ...

    @overload
    def workspace_area(self, alpha: ArrayLike) -> float | Float: ...

    def workspace_area(self, alpha: ArrayLike) -> float | Float:
        """Exact area of the constant-orientation workspace (mm^2), vectorised over ``alpha``.

        See :func:`kin.parallel.workspace.workspace_area`.
        """
        return workspace.workspace_area(self, alpha)

    def workspace_boundary(self, alpha: float, points_per_radian: float = 40.0) -> list[Float]:
        """The boundary of the constant-orientation workspace as closed polygons, for plotting.

        See :func:`kin.parallel.workspace.workspace_boundary`.
        """
        return workspace.workspace_boundary(self, alpha, points_per_radian)

    # ------------------------------------------------------------------------------------------ singularities

    def jacobians(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> tuple[Float, Float]:
        """The velocity Jacobians ``A`` and ``B`` of ``A [xd, yd, alphad] = B thetad``.

        See :func:`kin.parallel.velocity.jacobians`.
        """
        return velocity.jacobians(self, x, y, alpha, theta)

    def singularity(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++") -> tuple[Float, Float]:
        """Dimensionless distances from the two kinds of singularity, vectorised over poses.

        See :func:`kin.parallel.velocity.singularity`.
        """
        return velocity.singularity(self, x, y, alpha, mode)
