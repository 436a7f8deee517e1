"""kin.ssc32: calibrations, SSC-32 group moves, their refusals, and send() on a pseudo-terminal standing in for the controller."""

import io
import math
import os
import pty
import select
import threading
import time

import numpy as np
import pytest

from kin import ssc32
from kin.lynx import Lynxmotion
from kin.report import TABLE2
from kin.ssc32 import AL5D, Calibration, commands, resample, send
from kin.trajectory import Trajectory, free_motion, keyframe_joints, straight_line

#: Round numbers, so that every expected pulse below is worked out by hand: pw = 1500 + 1000 q.
SIMPLE = Calibration(channel=(4, 7, 0, 31, 12), zero_us=1500, us_per_rad=1000, min_us=500, max_us=2500)


# ------------------------------------------------------------------------------------------ the lines


def test_lines_are_the_group_moves_of_the_issue():
    q = [[0, 0, 0, 0, 0], [0.1, -0.2, 0.3, 0.25, -0.5], [0.1, -0.2, 0.3, 0.25, -0.5004]]
    assert commands(q, [0.0, 0.25, 1.0], SIMPLE) == [
        "#4P1500#7P1500#0P1500#31P1500#12P1500T2000\r",  # the start line: the arm to q[0] in START_MS
        "#4P1600#7P1300#0P1800#31P1750#12P1000T250\r",
        "#4P1600#7P1300#0P1800#31P1750#12P1000T750\r",  # 999.6 us rounds to 1000
    ]
    assert commands(q, [0.0, 0.25, 1.0], SIMPLE, start_ms=None) == commands(q, [0.0, 0.25, 1.0], SIMPLE)[1:]
    assert commands(q[:1], [3.0], SIMPLE, start_ms=500) == ["#4P1500#7P1500#0P1500#31P1500#12P1500T500\r"]


def test_move_times_round_to_milliseconds():
    lines = commands([[0] * 5] * 3, [0.0, 0.0504, 0.1006], SIMPLE, start_ms=None)
    assert [line.split("T")[1] for line in lines] == ["50\r", "50\r"]


def test_al5d_default_is_the_documented_one():
    assert AL5D.channel == (0, 1, 2, 3, 5)
    # 1500 us: pointing along x, upper arm vertical, forearm at right angles, wrist in line, roll 0
    assert AL5D.pulses([0, math.pi / 2, -math.pi / 2, 0, 0]).tolist() == [1500] * 5
    # 1000 us per 90 deg; the elbow turns the other way
    assert AL5D.pulses([math.pi / 2, 0, 0, -math.pi / 2, math.pi / 4]).tolist() == [2500, 500, 500, 500, 2000]
    assert AL5D.us_per_rad[2] < 0 < AL5D.us_per_rad[1]
    assert (AL5D.min_us, AL5D.max_us) == ((500.0,) * 5, (2500.0,) * 5)
    assert np.allclose(AL5D.angle_limits()[2], [-math.pi, 0.0])


def test_from_marks_is_the_line_through_two_marks():
    angles = [[0.0, 1.0], [0.5, -0.5], [-1.0, 1.0], [0.0, 2.0], [1.0, 1.5]]
    pulses = [[1500, 2100], [1800, 1200], [1000, 2000], [900, 1900], [1500, 1450]]
    cal = Calibration.from_marks(angles, pulses, channel=(5, 4, 3, 2, 1), min_us=600, max_us=[2400] * 5)
    assert cal.us_per_rad == (600.0, 600.0, 500.0, 500.0, -100.0)
    assert cal.zero_us == (1500.0, 1500.0, 1500.0, 900.0, 1600.0)
    assert cal.channel == (5, 4, 3, 2, 1) and cal.min_us == (600.0,) * 5
    for mark in (0, 1):  # the calibration reproduces both marks
        assert cal.pulses(np.array(angles)[:, mark]).tolist() == np.array(pulses)[:, mark].tolist()


def test_from_marks_refuses_marks_at_one_angle_and_a_servo_that_does_not_move():
    angles = [[0.0, 1.0]] * 5
    with pytest.raises(ValueError, match=r"theta3: both marks are at 0\.2 rad"):
        Calibration.from_marks([[0, 1], [0, 1], [0.2, 0.2], [0, 1], [0, 1]], [[1000, 2000]] * 5)
    with pytest.raises(ValueError, match="theta2: us_per_rad = 0 us/rad"):
        Calibration.from_marks(angles, [[1000, 2000], [1500, 1500], [1000, 2000], [1000, 2000], [1000, 2000]])
    with pytest.raises(ValueError, match=r"angles must have shape \(5, 2\)"):
        Calibration.from_marks([[0.0, 1.0]] * 4, [[1000, 2000]] * 4)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"min_us": [500, 499, 500, 500, 500]}, "theta2: min_us = 499 us is outside the SSC-32's 500-2500 us"),
        ({"max_us": [2500, 2500, 2500, 2500, 2501]}, "theta5: max_us = 2501 us is outside the SSC-32's 500-2500 us"),
        ({"min_us": 1600, "max_us": [2500, 2500, 1600, 2500, 2500]}, "theta3: min_us = 1600 us must be below max_us"),
        ({"channel": (0, 1, 2, 32, 4)}, "theta4: channel 32 is not one of the SSC-32's channels 0-31"),
        ({"channel": (-1, 1, 2, 3, 4)}, "theta1: channel -1 is not one"),
        ({"channel": (0, 1.5, 2, 3, 4)}, "theta2: channel 1.5 is not one"),
        ({"channel": (0, 1, 2, 1, 4)}, r"theta4: channel 1 is used twice \(theta2 has it too\)"),
        ({"us_per_rad": [600, 600, 0, 600, 600]}, "theta3: us_per_rad = 0 us/rad"),
        ({"us_per_rad": [600, math.inf, 600, 600, 600]}, "theta2: us_per_rad = inf us/rad is not a finite number"),
        ({"us_per_rad": math.nan}, "every joint: us_per_rad = nan us/rad is not a finite number"),
        ({"zero_us": [1500, 1500, 1500, 1500, math.nan]}, "theta5: zero_us = nan us is not a finite number"),
        ({"zero_us": [1500] * 4}, "zero_us must hold 5 values"),
        ({"channel": "01234"}, "channel must be numeric"),
    ],
)
def test_calibration_refusals_name_the_joint_and_the_value(change, message):
    good = {"channel": (0, 1, 2, 3, 4), "zero_us": 1500, "us_per_rad": 600, "min_us": 500, "max_us": 2500}
    with pytest.raises(ValueError, match=message):
        Calibration(**dict(good, **change))


# ------------------------------------------------------------------------------------------ refusals of commands


def test_a_pulse_beyond_a_limit_is_refused_not_clipped():
    q = np.zeros((3, 5))
    q[1, 1] = 1.01  # 2510 us at t = 0.5 s
    with pytest.raises(ValueError, match=r"^theta2 needs 2510 us at t = 0\.5 s, beyond its 2500 us limit \(max_us\)"):
        commands(q, [0.0, 0.5, 1.0], SIMPLE)
    q[1, 1], q[2, 3] = 0.0, -1.01
    with pytest.raises(ValueError, match=r"^theta4 needs 490 us at t = 1 s, beyond its 500 us limit \(min_us\)"):
        commands(q, [0.0, 0.5, 1.0], SIMPLE)
    narrow = Calibration(SIMPLE.channel, 1500, 1000, [500, 500, 1400, 500, 500], 2500)
    with pytest.raises(ValueError, match=r"^theta3 needs 1300 us at t = 0 s, beyond its 1400 us limit"):
        commands(np.full((2, 5), -0.2), [0.0, 0.5], narrow)


def test_the_first_beyond_a_limit_in_time_is_named():
    q = np.zeros((4, 5))
    q[3, 0], q[2, 4] = 2.0, 2.0
    with pytest.raises(ValueError, match=r"^theta5 needs 3500 us at t = 0\.3 s"):
        commands(q, [0.0, 0.1, 0.3, 0.6], SIMPLE)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_angles_are_refused_by_joint_and_time(value):
    q = np.zeros((3, 5))
    q[2, 2] = value
    with pytest.raises(ValueError, match=rf"^theta3 is {value} at t = 0\.25 s \(sample 2\)"):
        commands(q, [0.0, 0.125, 0.25], SIMPLE)


@pytest.mark.parametrize(
    "t, message",
    [
        ([0.0, 0.5, 0.5], r"t must increase strictly: t\[2\] = 0\.5 s does not follow t\[1\] = 0\.5 s"),
        ([0.0, 0.5, 0.4], r"t\[2\] = 0\.4 s does not follow t\[1\] = 0\.5 s"),
        (
            [0.0, 0.5, 0.519],
            r"from t = 0\.5 s to t = 0\.519 s lasts T = 19 ms, shorter than the SSC-32 can time \(20 ms\)",
        ),
        ([0.0, 65.536, 70.0], r"lasts T = 65536 ms, longer than the SSC-32 can time \(65535 ms\)"),
        ([0.0, 0.5, math.nan], "t must be finite"),
        ([0.0, 0.5], "q must have one row per time: 3 rows for 2 times"),
        ([[0.0, 0.5, 1.0]], "t must have 1 dimension"),
    ],
)
def test_bad_times_are_refused(t, message):
    with pytest.raises(ValueError, match=message):
        commands(np.zeros((3, 5)), t, SIMPLE)


def test_the_shortest_and_longest_moves_the_controller_times_pass():
    lines = commands(np.zeros((3, 5)), [0.0, 0.02, 65.555], SIMPLE, start_ms=None)
    assert [line.split("T")[1] for line in lines] == ["20\r", "65535\r"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"start_ms": 19}, "start_ms must be >= 20"),
        ({"start_ms": 65536}, "start_ms must be <= 65535"),
        ({"start_ms": 2.5}, "start_ms must be an integer"),
        ({"cal": "al5d"}, "cal must be a kin.ssc32.Calibration"),
        ({"q": np.zeros((2, 4))}, "q must have 5 entries"),
        ({"q": np.zeros((1, 5)), "t": [0.0], "start_ms": None}, "q holds one sample and start_ms is None"),
    ],
)
def test_other_refusals(kwargs, message):
    args = dict({"q": np.zeros((2, 5)), "t": [0.0, 1.0], "cal": SIMPLE}, **kwargs)
    with pytest.raises(ValueError, match=message):
        commands(**args)


# ------------------------------------------------------------------------------------------ trajectories

ARM = Lynxmotion(L3=0.0)
FREE = free_motion(ARM, keyframe_joints(ARM, TABLE2), 2.0)  # sampled every 10 ms: too fast for the controller


def test_a_trajectory_is_resampled_on_whole_milliseconds_through_its_keyframes():
    s = resample(FREE, rate=20.0)
    assert np.array_equal(s.t, np.arange(0, 8001, 50) / 1000.0)  # 8 s, 2 s a segment: all on the 50 ms grid
    assert np.abs(s.q - FREE.spline(s.t)).max() < 1e-12  # the exact motion, not the samples
    odd = resample(FREE, rate=3.0)  # 2 s / 0.333 s: 6 moves a segment, each 333 or 334 ms
    ms = np.rint(odd.t * 1000).astype(int)
    assert np.allclose(odd.t * 1000, ms, rtol=0, atol=1e-9) and set(np.diff(ms)) == {333, 334}
    assert set(FREE.keyframe_times * 1000) <= set(ms)


def test_commands_of_a_trajectory_are_those_of_its_resampled_joints():
    lines = commands(FREE, cal=AL5D, rate=20.0)
    s = resample(FREE, 20.0)
    assert lines == commands(s.q, s.t, AL5D)
    assert len(lines) == 161 and sum(int(line.split("T")[1]) for line in lines[1:]) == 8000
    with pytest.raises(ValueError, match="t must be None for a Trajectory"):
        commands(FREE, FREE.t)
    with pytest.raises(ValueError, match="shorter than the SSC-32 can time"):  # the raw 10 ms samples
        commands(FREE.q, FREE.t)


def test_a_cartesian_path_is_resampled_on_its_path_through_every_keyframe():
    line = straight_line(ARM, TABLE2, 50.0)  # keyframes at 4.35889894 s, ...: not on whole milliseconds
    s = resample(line, 10.0)
    P = ARM.fk(s.q)[:, :3]
    on_segment = [
        np.linalg.norm(np.cross(P - a, b - a), axis=1) / np.linalg.norm(b - a)
        for a, b in zip(TABLE2[:-1, :3], TABLE2[1:, :3])
    ]
    assert np.min(on_segment, axis=0).max() < 1e-9  # every sample on one of the lines
    for key, when in zip(TABLE2[:, :3], line.keyframe_times):  # every keyframe reached exactly, at its time to 0.5 ms
        k = int(np.argmin(np.linalg.norm(P - key, axis=1)))
        assert np.linalg.norm(P[k] - key) < 1e-9 and abs(s.t[k] - when) <= 0.0005


def test_a_trajectory_of_samples_only_is_interpolated():
    t = np.array([0.0, 1.0, 3.0])
    q = np.array([[0, 0, 0, 0, 0], [1, 2, 3, 4, 5], [3, 2, 1, 0, -1]], dtype=float) / 10
    zeros = np.zeros((3, 5))
    traj = Trajectory(t, q, zeros, zeros, np.zeros((3, 3)), t)
    s = resample(traj, 2.0)
    assert s.t.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    assert np.allclose(s.q[1], q[1] / 2) and np.allclose(s.q[4], (q[1] + q[2]) / 2)


@pytest.mark.parametrize(
    "traj, rate, message",
    [
        (FREE, 51.0, "rate = 51 Hz gives moves of 19.6 ms, shorter than the SSC-32 can time"),
        (FREE, 0.0, "rate must be positive"),
        ("free", 20.0, "traj must be a kin.trajectory.Trajectory"),
    ],
)
def test_resample_refusals(traj, rate, message):
    with pytest.raises(ValueError, match=message):
        resample(traj, rate)


# ------------------------------------------------------------------------------------------ send

LINES = commands([[0, 0, 0, 0, 0], [0.1, 0.2, 0.3, 0.4, 0.5], [0, 0, 0, 0, 0]], [0.0, 0.15, 0.4], SIMPLE, start_ms=100)


def test_send_to_files_writes_the_lines_as_they_go_down_the_wire():
    text, raw = io.StringIO(), io.BytesIO()
    report = send(LINES, text)
    send(LINES, raw)
    assert text.getvalue() == "".join(LINES) and raw.getvalue() == "".join(LINES).encode("ascii")
    assert report.lines == 3 and report.bytes == len("".join(LINES)) and report.planned_s == pytest.approx(0.5)
    assert report.elapsed_s < 0.4  # a file is not paced by default


def test_dry_run_prints_each_line_with_its_time(capsys):
    send(LINES, "/dev/does-not-exist", dry_run=True)
    out = capsys.readouterr().out.splitlines()
    assert out == [
        "    0.000 s  #4P1500#7P1500#0P1500#31P1500#12P1500T100",
        "    0.100 s  #4P1600#7P1700#0P1800#31P1900#12P2000T150",
        "    0.250 s  #4P1500#7P1500#0P1500#31P1500#12P1500T250",
    ]


@pytest.mark.parametrize(
    "lines, message",
    [
        ("#0P1500T100\r", "lines must be a non-empty list"),
        ([], "lines must be a non-empty list"),
        (["#0P1500T100\r", "#0P1500T100"], r"lines\[1\] is not an SSC-32 group move"),
        (["#0P1500T100\r", "#0P1500 T100\r"], r"lines\[1\] is not"),
        (["#0P1500T100\r", b"#0P1500T100\r"], r"lines\[1\] is not"),
        (["#0P1500T100\r", "#0P1500T100\r#1P1500T100\r"], r"lines\[1\] is not"),
    ],
)
def test_bad_lines_are_refused_before_anything_is_written(lines, message):
    out = io.StringIO()
    with pytest.raises(ValueError, match=message):
        send(lines, out)
    assert out.getvalue() == ""


def test_a_line_that_cannot_be_sent_in_its_move_time_is_refused():
    fast = commands(np.zeros((2, 5)), [0.0, 0.02], SIMPLE, start_ms=None)  # 41 bytes in 20 ms
    assert send(fast, io.StringIO(), baudrate=115200).lines == 1  # 3.8 ms
    with pytest.raises(
        ValueError, match=r"lines\[0\] takes 42\.7 ms to send at baudrate = 9600, longer than its move T = 20 ms"
    ):
        send(fast, io.StringIO(), baudrate=9600)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"baudrate": 0}, "baudrate must be >= 1"),
        ({"baudrate": 9600.0}, "baudrate must be an integer"),
        ({"port": ""}, "port must be a serial port name or an open file"),
        ({"port": 3}, "port must be a serial port name or an open file"),
        ({"dry_run": "yes"}, "dry_run must be True or False"),
        ({"pace": 1}, "pace must be True or False"),
    ],
)
def test_send_refusals(kwargs, message):
    with pytest.raises(ValueError, match=message):
        send(**dict({"lines": LINES, "port": io.StringIO()}, **kwargs))


def test_a_port_that_does_not_open_is_an_os_error():
    with pytest.raises(OSError):
        send(LINES, "/dev/kin-no-such-serial-port")


class Controller:
    """The controller's end of a pseudo-terminal: records when each line's carriage return arrives."""

    def __init__(self):
        self.master, self.slave = pty.openpty()
        self.port = os.ttyname(self.slave)
        self.data, self.arrivals = b"", []
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        while not self.stop.is_set():
            ready, _, _ = select.select([self.master], [], [], 0.01)
            if ready:
                chunk = os.read(self.master, 4096)
                now = time.monotonic()
                self.arrivals += [now] * chunk.count(b"\r")
                self.data += chunk

    def close(self):
        time.sleep(0.05)
        self.stop.set()
        self.thread.join()
        os.close(self.master)
        os.close(self.slave)


@pytest.fixture
def controller():
    c = Controller()
    yield c
    c.close()


def test_send_on_a_pty_delivers_the_bytes_paced_by_each_move(controller):
    began = time.monotonic()
    report = send(LINES, controller.port, baudrate=115200)
    returned = time.monotonic() - began
    time.sleep(0.05)
    assert controller.data == "".join(LINES).encode("ascii")
    assert len(controller.arrivals) == 3
    due = np.array([0.0, 0.1, 0.25])  # line k goes when move k - 1 ends: T = 100, then 150 ms
    seen = np.array(controller.arrivals) - controller.arrivals[0]
    assert np.all(seen >= due - 0.02), seen  # never ahead of the arm
    assert np.all(seen <= due + 0.5), seen  # generous: a loaded machine may be late
    assert 0.5 - 0.02 <= returned < 2.5 and report.elapsed_s >= 0.5 - 0.02  # back when the last move (250 ms) ends
    assert report == (3, len("".join(LINES)), pytest.approx(0.5), report.elapsed_s)


def test_without_pacing_the_lines_arrive_at_once(controller):
    send(LINES, controller.port, pace=False)
    time.sleep(0.1)
    assert controller.data == "".join(LINES).encode("ascii")
    assert controller.arrivals[-1] - controller.arrivals[0] < 0.2  # a paced send spreads them over 250 ms


def test_constants():
    assert ssc32.PULSE_RANGE == (500, 2500) and ssc32.CHANNELS == 32
    assert ssc32.MIN_MOVE_MS == 20 and ssc32.MAX_MOVE_MS == 65535
    assert ssc32.US_PER_RAD * math.pi / 2 == pytest.approx(1000.0)


@pytest.mark.parametrize("module", ["kin.ssc32", "kin.urdf"])
def test_public_names_exist(module):
    import importlib

    mod = importlib.import_module(module)
    assert mod.__all__ and all(hasattr(mod, name) for name in mod.__all__)
