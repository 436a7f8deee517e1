r"""Joint trajectories as servo commands for the Lynxmotion SSC-32 controller, and the serial line to it.

The AL5-series arms are driven by hobby servos, each told its angle by the width of a pulse
(microseconds) on one channel of an SSC-32. Its *group move*

.. code-block:: text

    #<ch>P<pw>#<ch>P<pw>...T<ms>\r

moves every listed servo from where it is to its new pulse width in ``ms`` milliseconds, all
starting and stopping together, the pulse width changing linearly in time. A trajectory sampled at
times :math:`t_0 < t_1 < \dots` thus becomes one group move per sample, from sample :math:`k-1` to
:math:`k`, with

.. math::

    pw_j = \operatorname{round}(z_j + s_j\,\theta_j), \qquad T_k = \operatorname{round}(1000\,(t_k - t_{k-1})),

where :math:`z_j` is servo j's pulse at kin's zero angle and :math:`s_j` its pulse change per radian
(its sign is the servo's direction): a :class:`Calibration`. Between samples the arm moves
linearly in joint space: sample a curved path densely enough (:data:`RATE`).

Nothing is clipped: a pulse outside a servo's limits, a non-finite angle, a time that does not
increase or a move too short for the controller is refused (``ValueError``, naming the joint, the
value and the limit) before any line is built, so that the arm never goes where the plan did not.
"""

from __future__ import annotations

import io
import math
import os
import re
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import IO, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import finite_array, flag, integer, positive_scalar
from .trajectory import Trajectory, sample_times

__all__ = [
    "AL5D",
    "CHANNELS",
    "JOINTS",
    "MAX_MOVE_MS",
    "MIN_MOVE_MS",
    "PULSE_RANGE",
    "RATE",
    "START_MS",
    "US_PER_RAD",
    "Calibration",
    "JointSamples",
    "Sent",
    "commands",
    "resample",
    "send",
]

#: Joint names, in the order of the 5-tuples.
JOINTS = ("theta1", "theta2", "theta3", "theta4", "theta5")
#: Pulse widths the SSC-32 produces (us).
PULSE_RANGE = (500, 2500)
#: Number of servo channels of the SSC-32 (0 .. 31).
CHANNELS = 32
#: Shortest move the controller can time (ms): one servo frame; it updates each pulse every 20 ms.
MIN_MOVE_MS = 20
#: Longest move the controller can time (ms): its ``T`` is a 16-bit number.
MAX_MOVE_MS = 65535
#: Nominal pulse change per radian of a hobby servo (us/rad): 1000 us for about 90 deg (Lynxmotion's SSC-32U guide).
US_PER_RAD = 2000.0 / math.pi
#: Default resampling rate of a Trajectory (Hz): 50 ms moves, a few bytes per servo frame.
RATE = 20.0
#: Duration of the first line, which brings the arm to the first sample (ms). After power-up the
#: SSC-32 does not know where the servos are, so that first move may be made at full speed anyway.
START_MS = 2000

_LINE = re.compile(r"(?:#\d{1,2}P\d{3,4})+T(\d{1,5})\r")


def _nonfinite(value: Any) -> tuple[tuple[int, ...], float] | None:
    """The index and value of the first NaN or infinity in a numeric array, if it is one."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
    bad = np.argwhere(~np.isfinite(arr))
    return (tuple(int(i) for i in bad[0]), float(arr[tuple(bad[0])])) if len(bad) else None


def _per_joint(value: Any, name: str, unit: str) -> NDArray[np.float64]:
    """Five numbers, one per joint (a scalar is the same for every joint); a non-finite one named by its joint."""
    try:
        arr = finite_array(value, name, ndim=(0, 1))
    except ValueError:
        bad = _nonfinite(value)
        if bad is None or np.ndim(value) > 1:
            raise
        joint = JOINTS[bad[0][0]] if bad[0] else "every joint"
        raise ValueError(f"{joint}: {name} = {bad[1]} {unit} is not a finite number") from None
    arr = np.full(5, float(arr)) if arr.ndim == 0 else arr
    if arr.shape != (5,):
        raise ValueError(f"{name} must hold 5 values, one per joint theta1..theta5, got shape {arr.shape}")
    return arr


@dataclass(frozen=True, init=False)
class Calibration:
    """How each servo turns kin's joint angle into a pulse: ``pw = zero_us + us_per_rad * theta``.

    Every field holds 5 values, for theta1 .. theta5 (a scalar is taken for all five).

    Attributes
    ----------
    channel : tuple of int
        The SSC-32 channel of each joint's servo (0 .. 31, each used once).
    zero_us : tuple of float
        Pulse width at kin's zero angle (us); it may lie outside the servo's limits.
    us_per_rad : tuple of float
        Pulse change per radian of kin's angle (us/rad), non-zero: its sign says which way the servo turns.
    min_us, max_us : tuple of float
        The servo's pulse limits (us), within the SSC-32's :data:`PULSE_RANGE`, ``min_us < max_us``.

    Raises
    ------
    ValueError
        Naming the joint and the value: a pulse limit outside 500-2500 us, ``min_us >= max_us``, a
        channel outside 0-31, not a whole number or used twice, a zero or non-finite slope.

    Examples
    --------
    >>> cal = Calibration(channel=(0, 1, 2, 3, 5), zero_us=1500, us_per_rad=US_PER_RAD, min_us=500, max_us=2500)
    >>> cal.pulses([0.0, 0.5, -0.5, 0.1, 0.0]).tolist()
    [1500, 1818, 1182, 1564, 1500]
    >>> Calibration(channel=(0, 1, 2, 3, 3), zero_us=1500, us_per_rad=600, min_us=500, max_us=2500)
    Traceback (most recent call last):
    ...
    ValueError: theta5: channel 3 is used twice (theta4 has it too)
    """

    channel: tuple[int, ...]
    zero_us: tuple[float, ...]
    us_per_rad: tuple[float, ...]
    min_us: tuple[float, ...]
    max_us: tuple[float, ...]

    def __init__(
        self, channel: ArrayLike, zero_us: ArrayLike, us_per_rad: ArrayLike, min_us: ArrayLike, max_us: ArrayLike
    ) -> None:
        chan = _per_joint(channel, "channel", "")
        zero = _per_joint(zero_us, "zero_us", "us")
        slope = _per_joint(us_per_rad, "us_per_rad", "us/rad")
        lo, hi = _per_joint(min_us, "min_us", "us"), _per_joint(max_us, "max_us", "us")
        low, high = PULSE_RANGE
        for j, joint in enumerate(JOINTS):
            c = chan[j]
            if c != round(c) or not 0 <= c < CHANNELS:
                raise ValueError(f"{joint}: channel {c:g} is not one of the SSC-32's channels 0-{CHANNELS - 1}")
            if c in chan[:j]:
                raise ValueError(f"{joint}: channel {c:g} is used twice ({JOINTS[list(chan).index(c)]} has it too)")
            for name, value in (("min_us", lo[j]), ("max_us", hi[j])):
                if not low <= value <= high:
                    raise ValueError(f"{joint}: {name} = {value:g} us is outside the SSC-32's {low}-{high} us")
            if lo[j] >= hi[j]:
                raise ValueError(f"{joint}: min_us = {lo[j]:g} us must be below max_us = {hi[j]:g} us")
            if slope[j] == 0:
                raise ValueError(f"{joint}: us_per_rad = 0 us/rad: the servo would not move; it must be non-zero")
        object.__setattr__(self, "channel", tuple(int(c) for c in chan))
        for name, values in (("zero_us", zero), ("us_per_rad", slope), ("min_us", lo), ("max_us", hi)):
            object.__setattr__(self, name, tuple(float(v) for v in values))

    @classmethod
    def from_marks(
        cls,
        angles: ArrayLike,
        pulses: ArrayLike,
        *,
        channel: ArrayLike = (0, 1, 2, 3, 5),
        min_us: ArrayLike = PULSE_RANGE[0],
        max_us: ArrayLike = PULSE_RANGE[1],
    ) -> Calibration:
        r"""A calibration from two measured marks per joint: the angle and the pulse at each.

        Drive a servo until its link points at a mark whose kin angle you know (for the shoulder:
        the upper arm horizontal, :math:`\theta_2 = 0`, then vertical, :math:`\pi/2`), and note
        the pulse width at each. The line through the two points is the servo's calibration:
        ``us_per_rad = (pw_b - pw_a) / (theta_b - theta_a)``, ``zero_us = pw_a - us_per_rad * theta_a``.

        Parameters
        ----------
        angles : array_like, shape (5, 2)
            Per joint theta1..theta5, kin's angle at mark a and at mark b (rad), different.
        pulses : array_like, shape (5, 2)
            The pulse widths measured there (us), different.
        channel, min_us, max_us : array_like, shape (5,) or scalar
            As in :class:`Calibration`; the defaults are the AL5D's wiring and the SSC-32's full range.

        Returns
        -------
        Calibration

        Raises
        ------
        ValueError
            For marks at one angle (naming the joint), and everything :class:`Calibration` refuses.

        Examples
        --------
        >>> import numpy as np
        >>> angles = [[0, np.pi / 2], [0, np.pi / 2], [-np.pi / 2, 0], [0, np.pi / 2], [0, np.pi / 2]]
        >>> pulses = [[1500, 2450], [560, 1500], [1500, 580], [1480, 2410], [1500, 2460]]
        >>> cal = Calibration.from_marks(angles, pulses)
        >>> [round(v, 1) for v in cal.us_per_rad], [round(v, 1) for v in cal.zero_us]
        ([604.8, 598.4, -585.7, 592.1, 611.2], [1500.0, 560.0, 580.0, 1480.0, 1500.0])
        """
        a = finite_array(angles, "angles", last=2, ndim=(2,))
        p = finite_array(pulses, "pulses", last=2, ndim=(2,))
        for name, arr in (("angles", a), ("pulses", p)):
            if arr.shape != (5, 2):
                raise ValueError(
                    f"{name} must have shape (5, 2): two marks for each of theta1..theta5, got {arr.shape}"
                )
        span = a[:, 1] - a[:, 0]
        if np.any(span == 0):
            j = int(np.argmax(span == 0))
            raise ValueError(f"{JOINTS[j]}: both marks are at {a[j, 0]:g} rad: the angles must differ")
        slope = (p[:, 1] - p[:, 0]) / span
        zero = p[:, 0] - slope * a[:, 0]
        return cls(channel, zero, slope, min_us, max_us)

    def pulses(self, q: ArrayLike) -> NDArray[np.int64]:
        """Pulse widths ``round(zero_us + us_per_rad * q)`` (us) of joint angles ``q`` (rad), unchecked.

        Parameters
        ----------
        q : array_like, shape (..., 5)

        Returns
        -------
        ndarray of int64, shape (..., 5)
            Rounded half to even, as Python's ``round``.

        Examples
        --------
        >>> AL5D.pulses([[0.0, 1.5708, -1.5708, 0.0, 0.0], [0.5, 0.0, -0.5, 0.25, -0.1]]).tolist()
        [[1500, 1500, 1500, 1500, 1500], [1818, 500, 818, 1659, 1436]]
        """
        Q = finite_array(q, "q", last=5)
        return np.rint(np.asarray(self.zero_us) + np.asarray(self.us_per_rad) * Q).astype(np.int64)

    def angle_limits(self) -> NDArray[np.float64]:
        """The joint angles (rad) at which each servo reaches its pulse limits, shape (5, 2), low first.

        Examples
        --------
        >>> AL5D.angle_limits()[1].round(4).tolist()   # the shoulder: horizontal to horizontal, over the top
        [0.0, 3.1416]
        """
        zero, slope = np.asarray(self.zero_us), np.asarray(self.us_per_rad)
        ends = (np.column_stack([self.min_us, self.max_us]) - zero[:, None]) / slope[:, None]
        return np.sort(ends, axis=1)


#: A nominal calibration of the Lynxmotion AL5D on an SSC-32, to start from, not to trust: channels
#: 0 base, 1 shoulder, 2 elbow, 3 wrist, 5 wrist rotate (4 is the gripper, not a joint of kin);
#: :data:`US_PER_RAD` for every servo, the elbow's turning the other way; 1500 us with the arm
#: pointing along x (theta1 = 0), the upper arm vertical (theta2 = pi/2), the forearm at right
#: angles to it (theta3 = -pi/2), the wrist in line with the forearm (theta4 = 0) and the roll at
#: 0. Limits: the SSC-32's 500-2500 us. Measure your own arm with :meth:`Calibration.from_marks`.
AL5D = Calibration(
    channel=(0, 1, 2, 3, 5),
    zero_us=(1500.0, 1500.0 - 1000.0, 1500.0 - 1000.0, 1500.0, 1500.0),
    us_per_rad=(US_PER_RAD, US_PER_RAD, -US_PER_RAD, US_PER_RAD, US_PER_RAD),
    min_us=PULSE_RANGE[0],
    max_us=PULSE_RANGE[1],
)


class JointSamples(NamedTuple):
    """Joint samples for the controller: times ``t`` (s, shape (N,), whole ms) and angles ``q`` (rad, (N, 5))."""

    t: NDArray[np.float64]
    q: NDArray[np.float64]


def resample(traj: Trajectory, rate: float = RATE) -> JointSamples:
    """Joint samples of a trajectory at ``rate`` samples per second, every keyframe time among them.

    The samples are at :func:`kin.trajectory.sample_times` of the trajectory's span and keyframes,
    with spacing at most ``1 / rate``: the angles are the trajectory's exact motion there (its joint
    fit, to rounding accuracy), so the arm passes through every keyframe; a trajectory built from
    samples only is interpolated linearly between them. The times are reported rounded to whole
    milliseconds, the controller's unit, so that the moves add up to the trajectory's duration:
    a sample is early or late by at most 0.5 ms, never off the path.

    Parameters
    ----------
    traj : kin.trajectory.Trajectory
    rate : float
        Samples per second (Hz), at most ``1000 / MIN_MOVE_MS`` = 50.

    Returns
    -------
    JointSamples

    Raises
    ------
    ValueError
        For a rate above 50 Hz, or a trajectory of one sample.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.trajectory import free_motion
    >>> arm = Lynxmotion()
    >>> s = resample(free_motion(arm, [[0, 1, -1, 0, 0], [0.5, 1, -1, 0, 0]], 1.0), rate=4.0)
    >>> s.t.tolist(), s.q[:, 0].round(4).tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.0, 0.0781, 0.25, 0.4219, 0.5])
    """
    if not isinstance(traj, Trajectory):
        raise ValueError(f"traj must be a kin.trajectory.Trajectory, got {traj!r:.60}")
    rate = positive_scalar(rate, "rate", unit="Hz")
    if rate > 1000.0 / MIN_MOVE_MS:
        raise ValueError(
            f"rate = {rate:g} Hz gives moves of {1000.0 / rate:.3g} ms, shorter than the SSC-32 can time "
            f"({MIN_MOVE_MS} ms): at most {1000.0 / MIN_MOVE_MS:g} Hz"
        )
    t0, t1 = float(traj.t[0]), float(traj.t[-1])
    if len(traj.t) < 2:
        raise ValueError(f"traj has one sample (t = {t0:g} s): there is no move to resample")
    breaks = np.unique(np.clip(np.concatenate([[t0], traj.keyframe_times, [t1]]), t0, t1))
    exact = sample_times(breaks, 1.0 / rate)
    # the angles at the exact times (the arm passes through every keyframe), reported on the controller's clock
    ms, first = np.unique(np.rint(1000.0 * exact), return_index=True)
    t, at = ms / 1000.0, exact[first]
    if traj.motion is not None:
        q = traj.motion.joint_fit()(at)
    else:
        q = np.column_stack([np.interp(at, traj.t, traj.q[:, j]) for j in range(5)])
    return JointSamples(t, q)


def _times(t: Any) -> NDArray[np.float64]:
    times = finite_array(t, "t", ndim=(1,))
    if len(times) == 0:
        raise ValueError("t must hold at least one time (s), got none")
    step = np.diff(times)
    if np.any(step <= 0):
        k = int(np.argmax(step <= 0)) + 1
        raise ValueError(
            f"t must increase strictly: t[{k}] = {times[k]:g} s does not follow t[{k - 1}] = {times[k - 1]:g} s"
        )
    return times


def _angles(q: Any, t: NDArray[np.float64]) -> NDArray[np.float64]:
    try:
        Q = finite_array(q, "q", last=5, ndim=(2,))
    except ValueError:
        bad = _nonfinite(q)
        if bad is None or len(bad[0]) != 2 or np.shape(q) != (len(t), 5):
            raise
        (k, j), value = bad
        raise ValueError(f"{JOINTS[j]} is {value} at t = {t[k]:g} s (sample {k}): the angles must be finite") from None
    if len(Q) != len(t):
        raise ValueError(f"q must have one row per time: {len(Q)} rows for {len(t)} times")
    return Q


def _check_pulses(pw: NDArray[np.int64], t: NDArray[np.float64], cal: Calibration) -> None:
    low, high = pw < np.asarray(cal.min_us), pw > np.asarray(cal.max_us)
    if np.any(low | high):
        k, j = (int(i) for i in np.argwhere(low | high)[0])  # the first in time
        name, limit = ("min_us", cal.min_us[j]) if low[k, j] else ("max_us", cal.max_us[j])
        raise ValueError(
            f"{JOINTS[j]} needs {pw[k, j]} us at t = {t[k]:g} s, beyond its {limit:g} us limit ({name}); "
            f"nothing is clipped: change the plan or the calibration"
        )


def _check_moves(ms: NDArray[np.int64], t: NDArray[np.float64]) -> None:
    for bad, words in ((ms < MIN_MOVE_MS, "shorter"), (ms > MAX_MOVE_MS, "longer")):
        if np.any(bad):
            k = int(np.argmax(bad))
            bound = MIN_MOVE_MS if words == "shorter" else MAX_MOVE_MS
            raise ValueError(
                f"the move from t = {t[k]:g} s to t = {t[k + 1]:g} s lasts T = {ms[k]} ms, {words} than the "
                f"SSC-32 can time ({bound} ms)"
            )


def commands(
    q: ArrayLike | Trajectory,
    t: ArrayLike | None = None,
    cal: Calibration = AL5D,
    *,
    rate: float = RATE,
    start_ms: int | None = START_MS,
) -> list[str]:
    r"""SSC-32 group moves that play joint samples: one line per move from sample k-1 to k.

    Each line is ``#<ch>P<pw>...T<ms>\r`` with, for every joint in the order theta1..theta5,
    ``pw = round(zero_us + us_per_rad * q)`` (us) and ``T = round(1000 * (t[k] - t[k-1]))`` (ms).
    Times that are not whole milliseconds lose up to 0.5 ms a move to that rounding;
    :func:`resample` gives whole milliseconds.

    Parameters
    ----------
    q : array_like, shape (N, 5), or kin.trajectory.Trajectory
        Joint angles theta1..theta5 (rad) at the times ``t``; a Trajectory is first resampled
        (:func:`resample` at ``rate``).
    t : array_like, shape (N,)
        Strictly increasing times (s); ``None`` for a Trajectory.
    cal : Calibration
        The servos; default :data:`AL5D` (nominal: calibrate your own arm).
    rate : float
        Resampling rate of a Trajectory (Hz), at most 50.
    start_ms : int or None
        The first line puts the arm at ``q[0]`` in this many ms (:data:`START_MS`); ``None`` leaves it out.

    Returns
    -------
    list of str
        ``N - 1`` moves, after the start line if any.

    Raises
    ------
    ValueError
        Before any line is built, naming the joint and the value: a pulse outside the joint's
        ``[min_us, max_us]``, a NaN or infinite angle, times that do not increase, a move shorter
        than :data:`MIN_MOVE_MS` or longer than :data:`MAX_MOVE_MS`.

    Examples
    --------
    >>> q = [[0.0, 1.5708, -1.5708, 0.0, 0.0], [0.1, 1.4, -1.3, -0.2, 0.5]]
    >>> commands(q, [0.0, 0.5])
    ['#0P1500#1P1500#2P1500#3P1500#5P1500T2000\r', '#0P1564#1P1391#2P1328#3P1373#5P1818T500\r']
    >>> commands([[0.0, 1.5708, -1.5708, 0.0, 0.0], [0, 3.2, -1.5, 0, 0]], [0.0, 0.5])
    Traceback (most recent call last):
    ...
    ValueError: theta2 needs 2537 us at t = 0.5 s, beyond its 2500 us limit (max_us); nothing is clipped: ...
    """
    if not isinstance(cal, Calibration):
        raise ValueError(f"cal must be a kin.ssc32.Calibration, got {cal!r:.60}")
    if start_ms is not None:
        start_ms = integer(start_ms, "start_ms", minimum=MIN_MOVE_MS, maximum=MAX_MOVE_MS)
    if isinstance(q, Trajectory):
        if t is not None:
            raise ValueError("t must be None for a Trajectory: its samples are resampled at rate (Hz)")
        times, Q = resample(q, rate)
    elif t is None:
        raise ValueError(f"q must be a Trajectory, or joint samples with their times t; got q = {q!r:.40} and no t")
    else:
        times = _times(t)
        Q = _angles(q, times)
    if start_ms is None and len(times) < 2:
        raise ValueError(f"q holds one sample and start_ms is None: there is no move (t = {times[0]:g} s)")
    pw = np.rint(np.asarray(cal.zero_us) + np.asarray(cal.us_per_rad) * Q).astype(np.int64)
    _check_pulses(pw, times, cal)
    ms = np.rint(1000.0 * np.diff(times)).astype(np.int64)
    _check_moves(ms, times)
    heads = [f"#{c}P" for c in cal.channel]
    body = ["".join(h + str(p) for h, p in zip(heads, row)) for row in pw.tolist()]
    lines = [f"{body[0]}T{start_ms}\r"] if start_ms is not None else []
    return lines + [f"{b}T{m}\r" for b, m in zip(body[1:], ms.tolist())]


class Sent(NamedTuple):
    """What :func:`send` did: ``lines`` and ``bytes`` written, the moves' total ``planned_s`` and ``elapsed_s`` (s)."""

    lines: int
    bytes: int
    planned_s: float
    elapsed_s: float


def _move_ms(lines: Any) -> list[int]:
    """The T of every line, after checking that each is one SSC-32 group move."""
    if isinstance(lines, (str, bytes)) or not isinstance(lines, Sequence) or len(lines) == 0:
        raise ValueError(f"lines must be a non-empty list of SSC-32 lines (from commands), got {lines!r:.60}")
    out = []
    for k, line in enumerate(lines):
        match = _LINE.fullmatch(line) if isinstance(line, str) else None
        if match is None:
            raise ValueError(f"lines[{k}] is not an SSC-32 group move '#<ch>P<pw>...T<ms>\\r': {line!r:.60}")
        out.append(int(match[1]))
    return out


def send(
    lines: Sequence[str],
    port: str | os.PathLike[str] | IO[Any],
    baudrate: int = 115200,
    *,
    dry_run: bool = False,
    pace: bool | None = None,
) -> Sent:
    r"""Write SSC-32 lines to the controller, waiting each move's ``T`` before the next.

    Line k is written when move k - 1 ends (on a monotonic clock, so the waits do not drift):
    the arm is never sent ahead of itself, and :func:`send` returns when the last move ends.

    Parameters
    ----------
    lines : list of str
        Lines from :func:`commands`, each checked before anything is sent.
    port : str, os.PathLike or file object
        A serial port (``"/dev/ttyUSB0"``, ``"COM3"``), opened with pyserial at ``baudrate``, 8N1;
        or an open file, which gets the lines as they would go down the wire: ``str`` for a text
        file (an ``io.TextIOBase``), ASCII ``bytes`` for anything else with a ``write`` method.
    baudrate : int
        The controller's baud rate (the SSC-32's jumpers; 115200 by default).
    dry_run : bool
        Print the lines (with the time each would be sent) instead; nothing is opened.
    pace : bool, optional
        Wait each move's ``T``: by default for a serial port, not for a file or a dry run.

    Returns
    -------
    Sent

    Raises
    ------
    ValueError
        For a line that is not a group move, a baud rate that is not a positive integer, or a line
        that takes longer to transmit at that rate than its own move.
    OSError
        From pyserial, if the port cannot be opened.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> send(commands([[0, 1.6, -1.6, 0, 0], [0.1, 1.5, -1.5, 0, 0]], [0.0, 0.5]), out).lines
    2
    >>> out.getvalue().split("\r")[1]
    '#0P1564#1P1455#2P1455#3P1500#5P1500T500'
    """
    ms = _move_ms(lines)
    baudrate = integer(baudrate, "baudrate", minimum=1)
    dry_run = flag(dry_run, "dry_run")
    is_file = hasattr(port, "write")
    if not (dry_run or is_file or (isinstance(port, (str, os.PathLike)) and str(port))):
        raise ValueError(f"port must be a serial port name or an open file, got {port!r:.60}")
    pace = (not dry_run and not is_file) if pace is None else flag(pace, "pace")
    seconds_per_byte = 10.0 / baudrate  # a start bit, 8 data bits, a stop bit
    for k, (line, T) in enumerate(zip(lines, ms)):
        if 1000.0 * len(line) * seconds_per_byte > T:
            raise ValueError(
                f"lines[{k}] takes {1000.0 * len(line) * seconds_per_byte:.1f} ms to send at baudrate = "
                f"{baudrate}, longer than its move T = {T} ms: raise the baud rate or lengthen the moves"
            )
    stream: Any
    if dry_run:
        stream, close = sys.stdout, None
    elif is_file:
        stream, close = port, None
    else:
        import serial  # pyserial: only a real port needs it

        stream = serial.Serial(os.fspath(port), baudrate=baudrate, timeout=1.0, write_timeout=5.0)  # pyright: ignore
        close = stream.close
    return _write(lines, ms, stream, close, dry_run=dry_run, pace=pace)


def _write(lines: Sequence[str], ms: list[int], stream: Any, close: Any, *, dry_run: bool, pace: bool) -> Sent:
    binary = not dry_run and not isinstance(stream, io.TextIOBase)
    start = time.monotonic()
    due, written = 0.0, 0
    try:
        for line, T in zip(lines, ms):
            if pace:
                time.sleep(max(0.0, start + due - time.monotonic()))
            if dry_run:
                print(f"{due:9.3f} s  {line.rstrip(chr(13))}", file=stream)
            else:
                data: Any = line.encode("ascii") if binary else line
                stream.write(data)
                if hasattr(stream, "flush"):
                    stream.flush()  # a serial port: wait until the bytes are on the wire
            written += len(line)
            due += T / 1000.0
        if pace:
            time.sleep(max(0.0, start + due - time.monotonic()))  # return when the last move ends
    finally:
        if close is not None:
            close()
    return Sent(len(lines), written, due, time.monotonic() - start)
