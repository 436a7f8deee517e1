"""Trajectories: the container, :class:`Trajectory`, its exact figures, summary and comparison table."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .._check import finite_array, finite_scalar, integer, option, positive_scalar
from ..ppoly import PiecewisePolynomial
from ..sphere import ClearanceReport
from .options import Space, _norms, _text
from .paths import Motion


# ------------------------------------------------------------------------------------------ the container
@dataclass(frozen=True)
class TrajectorySummary:
    """The comparison figures of one trajectory (:meth:`Trajectory.summary`), all exact or to tolerance.

    Attributes
    ----------
    name : str
    duration : float
        (s)
    path_length : float
        End-effector path length (mm).
    peak_joint_speed : float
        Largest absolute joint velocity (rad/s).
    squared_jerk : float
        Integral of the squared joint jerk, summed over the joints (rad^2/s^5); ``math.inf`` when a
        lower derivative jumps.
    continuity : int or math.inf
        The continuity class (see :attr:`Trajectory.continuity`).

    Examples
    --------
    >>> TrajectorySummary("line", 2.0, 100.0, 0.3, math.inf, 0).why_infinite.split(",")[0]
    'the velocity jumps (continuity C^0)'
    """

    name: str
    duration: float
    path_length: float
    peak_joint_speed: float
    squared_jerk: float
    continuity: float

    def __post_init__(self) -> None:
        _text(self.name, "name")
        for field_name in ("duration", "path_length", "peak_joint_speed"):
            object.__setattr__(
                self, field_name, positive_scalar(getattr(self, field_name), field_name, allow_zero=True)
            )
        jerk = self.squared_jerk
        if not (isinstance(jerk, (int, float, np.floating)) and jerk == math.inf):
            jerk = positive_scalar(jerk, "squared_jerk", allow_zero=True)
        object.__setattr__(self, "squared_jerk", float(jerk))
        object.__setattr__(self, "continuity", _continuity_class(self.continuity))

    @property
    def why_infinite(self) -> str:
        """Why the squared jerk is infinite (empty when it is finite).

        Examples
        --------
        >>> TrajectorySummary("quintic", 8.0, 1000.0, 1.0, 90.4, 2).why_infinite
        ''
        """
        return _why_infinite(self.continuity, 3) if math.isinf(self.squared_jerk) else ""


_DERIVATIVES = ("position", "velocity", "acceleration", "jerk", "snap")


def _continuity_class(value: object) -> float:
    """An integer >= -1, or math.inf (the continuity class)."""
    if isinstance(value, (float, np.floating)) and value == math.inf:
        return math.inf
    c = finite_scalar(value, "continuity")
    if c < -1 or c != int(c):
        raise ValueError(f"continuity must be an integer >= -1 or math.inf, got {value!r:.40}")
    return int(c)


def _why_infinite(continuity: float, nu: int) -> str:
    """Why the integral of the squared ``nu``-th derivative is infinite, for continuity < nu - 1 (nu <= 4)."""
    jumps = int(continuity) + 1  # the derivative that jumps: 0 .. nu - 1
    via = "" if jumps + 1 == nu else f" (and the {_DERIVATIVES[nu]} is a derivative of those)"
    return (
        f"the {_DERIVATIVES[jumps]} jumps (continuity C^{int(continuity)}), so the {_DERIVATIVES[jumps + 1]} "
        f"contains impulses{via}: the integral of the squared {_DERIVATIVES[nu]} is infinite"
    )


@dataclass(eq=False)
class Trajectory:
    """Joint and end-effector samples of a motion, with the exact motion behind them.

    ``eq=False``: two trajectories are equal only if they are the same object (comparing arrays
    elementwise has no single truth value).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s), increasing.
    q, qd, qdd : ndarray, shape (N, 5)
        Joint angles (rad), velocities (rad/s), accelerations (rad/s^2).
    p : ndarray, shape (N, 3)
        End-effector positions from the FK of ``q`` (mm).
    keyframe_times : ndarray, shape (K,)
        Times at which the keyframes are reached (s), non-decreasing (samples, unless ``times`` chose others).
    name : str
    pd : ndarray, shape (N, 3), optional
        End-effector velocity (mm/s): ``J(q) qd`` (position rows of :meth:`kin.lynx.Lynxmotion.jacobian`)
        for every generator.
    spline : PiecewisePolynomial, optional
        The joint-space piecewise polynomial, for motions that are one (free motion).
    clearance : kin.obstacles.ClearanceReport, optional
        Clearances from an obstacle, for motions planned around one (it holds its sphere).
    continuity : int or math.inf, optional
        The highest derivative order of ``q(t)`` that is continuous everywhere on ``[t[0], t[-1]]``:
        0 the velocity jumps somewhere, 1 the acceleration, ...; ``math.inf`` if none does. The
        generator records it.
    motion : Motion, optional
        The exact motion (recorded by the generators): the figures below are computed from it.

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> traj = free_motion(arm, keyframe_joints(arm, TABLE2))
    >>> traj.continuity, traj.squared_jerk()          # the cubic's acceleration jumps at K1, K2, K3
    (1, inf)
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    qdd: NDArray[np.float64]
    p: NDArray[np.float64]
    keyframe_times: NDArray[np.float64]
    name: str = ""
    pd: NDArray[np.float64] | None = None
    spline: PiecewisePolynomial | None = None
    clearance: ClearanceReport | None = None
    continuity: float | None = None
    motion: Motion | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.t = finite_array(self.t, "t", ndim=(1,))
        n = len(self.t)
        if n == 0 or np.any(np.diff(self.t) <= 0):
            raise ValueError(f"t must hold at least one time, strictly increasing, got {n} times")
        for name, width in (("q", 5), ("qd", 5), ("qdd", 5), ("p", 3)):
            value = finite_array(getattr(self, name), name, last=width, ndim=(2,))
            if len(value) != n:
                raise ValueError(f"{name} must have one row per time: {len(value)} rows for {n} times")
            setattr(self, name, value)
        if self.pd is not None:
            self.pd = finite_array(self.pd, "pd", last=3, ndim=(2,))
            if len(self.pd) != n:
                raise ValueError(f"pd must have one row per time: {len(self.pd)} rows for {n} times")
        self.keyframe_times = finite_array(self.keyframe_times, "keyframe_times", ndim=(1,))
        if np.any(np.diff(self.keyframe_times) < 0):
            raise ValueError(f"keyframe_times must be non-decreasing, got {self.keyframe_times.tolist()[:6]}")
        _text(self.name, "name")
        if self.spline is not None and not isinstance(self.spline, PiecewisePolynomial):
            raise ValueError(f"spline must be a kin.ppoly.PiecewisePolynomial or None, got {self.spline!r:.40}")
        if self.clearance is not None and not isinstance(self.clearance, ClearanceReport):
            raise ValueError(f"clearance must be a kin.obstacles.ClearanceReport or None, got {self.clearance!r:.40}")
        if self.motion is not None and not isinstance(self.motion, Motion):
            raise ValueError(f"motion must be a kin.trajectory.Motion or None, got {self.motion!r:.40}")
        if self.continuity is None and self.motion is not None:
            self.continuity = self.motion.continuity
        if self.continuity is not None:
            self.continuity = _continuity_class(self.continuity)

    @property
    def duration(self) -> float:
        """Duration (s).

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> free_motion(arm, keyframe_joints(arm, TABLE2), 1.5).duration
        6.0
        """
        return float(self.t[-1] - self.t[0])

    def path_length(self) -> float:
        """Length of the end-effector path (mm): exact for Cartesian motions, to 1e-9 for free motion.

        Free motion integrates the speed of the FK of the spline (:meth:`PiecewiseChebyshev.integral_of_norm`).
        A trajectory built from samples only (no :attr:`motion`) sums the chords between samples.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> round(straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).path_length(), 6)
        984.015827
        """
        if self.motion is None:
            return float(np.sum(_norms(np.diff(self.p, axis=0))))
        if self.motion.length is not None:
            return float(self.motion.length)
        return self.motion.task_fit().integral_of_norm(1)

    def peak_joint_speed(self) -> float:
        """Largest absolute joint velocity over all joints and the whole motion (rad/s), not just the samples.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> q = keyframe_joints(arm, TABLE2)
        >>> bool(np.isclose(free_motion(arm, q).peak_joint_speed(), 1.5 * np.abs(np.diff(q, axis=0)).max() / 2))
        True
        """
        if self.motion is None:
            return float(np.max(np.abs(self.qd)))
        spline = self.motion.joint_spline
        peak = spline.max_abs(1) if spline is not None else self.motion.joint_fit().max_abs(1)
        return float(np.max(peak))

    def integral_of_squared(self, nu: int, space: Space = "joint") -> float:
        r"""Integral over the motion of the squared ``nu``-th time derivative, summed over components.

        ``space="joint"``: of ``q(t)`` (rad^2/s^(2 nu - 1)); ``space="task"``: of the end-effector
        position ``p(t)`` (mm^2/s^(2 nu - 1)). ``nu = 3`` is the squared jerk, ``nu = 4`` the snap
        of Eq. 48.

        * ``math.inf`` when derivative ``nu - 1`` jumps somewhere (:attr:`continuity` < ``nu - 1``):
          derivative ``nu`` then contains an impulse, whose square has no finite integral.
        * Exact where the motion is a piecewise polynomial (free motion in joint space, straight lines
          in task space): :meth:`kin.ppoly.PiecewisePolynomial.integral_of_squared`.
        * Otherwise (the IK along a path, the FK of a spline) from a Chebyshev fit of the motion on
          each smooth piece, evaluated through the exact path (not the samples) and differentiated
          exactly, to :data:`kin.ppoly.QUAD_RTOL` relative, checked against a second fit.

        None of these depends on the sample spacing ``dt``.

        Parameters
        ----------
        nu : int
            Derivative order (>= 0).
        space : {"joint", "task"}

        Raises
        ------
        ValueError
            For a trajectory built from samples only (no :attr:`motion`), or a tolerance not reached.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> quintic = free_motion(arm, keyframe_joints(arm, TABLE2), kind="quintic")
        >>> round(quintic.integral_of_squared(3), 6), quintic.integral_of_squared(4)
        (90.421138, inf)
        """
        nu = integer(nu, "nu", minimum=0)
        option(space, "space", ("joint", "task"))
        if self.motion is None:
            raise ValueError(
                "this Trajectory was built from samples only (motion is None): its integrals need "
                "the exact motion its generator records"
            )
        continuity = self.motion.continuity
        if nu >= 1 and continuity < nu - 1:
            return math.inf
        exact = self.motion.joint_spline if space == "joint" else self.motion.task_spline
        if exact is not None:
            return exact.integral_of_squared(nu)
        fit = self.motion.joint_fit() if space == "joint" else self.motion.task_fit()
        return fit.integral_of_squared(nu)

    def squared_jerk(self) -> float:
        r"""Integral of the squared joint jerk, summed over joints (rad^2/s^5): ``integral_of_squared(3)``.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).squared_jerk()   # the velocity turns at K1..K3
        inf
        """
        return self.integral_of_squared(3, "joint")

    def summary(self) -> TrajectorySummary:
        """The comparison figures: duration, path length, peak joint speed, squared jerk, continuity.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> s = straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).summary()
        >>> round(s.duration, 4), s.squared_jerk, s.why_infinite.split(",")[0]
        (19.6803, inf, 'the velocity jumps (continuity C^0)')
        """
        if self.continuity is None:
            raise ValueError("this Trajectory has no continuity class (built from samples only): no summary")
        return TrajectorySummary(
            self.name, self.duration, self.path_length(), self.peak_joint_speed(), self.squared_jerk(), self.continuity
        )

    def at(self, time: float) -> int:
        """Index of the sample nearest to ``time`` (s), for scrubbing; a time outside gives the nearest end.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> traj = straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0)
        >>> traj.at(traj.keyframe_times[2]), bool(traj.t[traj.at(1e9)] == traj.t[-1])
        (163, True)
        """
        time = finite_scalar(time, "time", unit="s")
        i = int(np.clip(np.searchsorted(self.t, time), 1, len(self.t) - 1)) if len(self.t) > 1 else 0
        if len(self.t) > 1 and abs(self.t[i - 1] - time) <= abs(self.t[i] - time):
            i -= 1
        return i

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``t, theta1..theta5, x, y, z`` (s, rad, mm) to a CSV file with a header line.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     free_motion(arm, keyframe_joints(arm, TABLE2)).to_csv(pathlib.Path(folder) / "t.csv")
        """
        if not isinstance(path, (str, os.PathLike)) or (isinstance(path, str) and not path):
            raise ValueError(f"path must be a file name or path, got {path!r:.40}")
        data = np.column_stack([self.t, self.q, self.p])
        header = "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,theta5_rad,x_mm,y_mm,z_mm"
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def comparison_table(trajectories: Mapping[str, Trajectory]) -> str:
    """A text table of :meth:`Trajectory.summary` for several plans; ∞ for an infinite figure, with the reason.

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> print(comparison_table({"line": straight_line(arm, TABLE2[:2], 50.0)}).splitlines()[1].split()[1:])
    ['4.36', '217.9', '0.235', '0.004335', 'C^∞']
    """
    if not isinstance(trajectories, Mapping) or not trajectories:
        raise ValueError(f"trajectories must be a non-empty mapping of names to Trajectory, got {trajectories!r:.40}")
    rows, notes = [], {}
    header = (
        f"{'plan':28s} {'duration [s]':>12s} {'path [mm]':>10s} {'peak joint speed [rad/s]':>25s} "
        f"{'∫ jerk² dt [rad²/s⁵]':>22s} {'continuity':>10s}"
    )
    for name, traj in trajectories.items():
        if not isinstance(traj, Trajectory):
            raise ValueError(f"trajectories[{name!r}] must be a Trajectory, got {traj!r:.40}")
        s = traj.summary()
        if math.isinf(s.squared_jerk):
            mark = "*" * (list(notes).index(s.why_infinite) + 1 if s.why_infinite in notes else len(notes) + 1)
            notes.setdefault(s.why_infinite, mark)
            jerk = f"∞{notes[s.why_infinite]}"
        else:
            jerk = f"{s.squared_jerk:.4g}"
        cont = "C^∞" if s.continuity == math.inf else f"C^{s.continuity:.0f}"
        rows.append(
            f"{name:28s} {s.duration:12.2f} {s.path_length:10.1f} {s.peak_joint_speed:25.3f} {jerk:>22s} {cont:>10s}"
        )
    return "\n".join([header, *rows, *(f"{mark} {why}" for why, mark in notes.items())])
