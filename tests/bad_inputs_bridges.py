"""Bad-input entries for the bridges to the real arm: kin.urdf and kin.ssc32 (see tests/badinput.py).

``send`` writes to a text buffer here (a serial port is exercised in tests/test_ssc32.py); ``Sent`` and
``JointSamples`` are results made by kin.
"""

import io
import tempfile
from pathlib import Path

import numpy as np

from kin.lynx import Lynxmotion
from kin.ssc32 import AL5D, Calibration, commands, resample, send
from kin.trajectory import free_motion
from kin.urdf import to_urdf

from .badinput import BAD_VALUES, Entry

ARM = Lynxmotion()
Q = np.array([[0.0, 1.5, -1.5, 0.0, 0.0], [0.1, 1.4, -1.3, 0.2, 0.1]])
FREE = free_motion(ARM, Q, 1.0, dt=0.1)
LINES = commands(Q, [0.0, 0.05], AL5D, start_ms=20)  # 70 ms when paced
TMP = Path(tempfile.mkdtemp(prefix="kin-bad-inputs-bridges-"))
JOINT_NAMES = ("theta1", "theta2", "theta3", "theta4", "theta5", "every joint")
CALIBRATION = {"channel": (0, 1, 2, 3, 5), "zero_us": 1500.0, "us_per_rad": 600.0, "min_us": 500.0, "max_us": 2500.0}


def _urdf(arm, path):
    return to_urdf(arm, TMP / path if isinstance(path, str) and path else path)


def lines_ok(result):
    return isinstance(result, list) and all(isinstance(line, str) and line.endswith("\r") for line in result)


ENTRIES = [
    Entry(
        "to_urdf",
        _urdf,
        {"arm": ARM, "path": "arm.urdf"},
        allowed={"path": {"None", "string"}},  # a file name
        check=lambda r: isinstance(r, str) and r.startswith("<?xml"),
    ),
    Entry(
        "Calibration",
        lambda channel, zero_us, us_per_rad, min_us, max_us: Calibration(channel, zero_us, us_per_rad, min_us, max_us),
        CALIBRATION,
        # one scalar for every joint: a finite zero pulse or slope is a calibration, if not a useful one
        allowed={"zero_us": {"huge", "tiny", "negative", "zero"}, "us_per_rad": {"huge", "tiny", "negative"}},
        names={k: JOINT_NAMES for k in CALIBRATION},
    ),
    Entry(
        "Calibration.from_marks",
        lambda angles, pulses, channel, min_us, max_us: Calibration.from_marks(
            angles, pulses, channel=channel, min_us=min_us, max_us=max_us
        ),
        {
            "angles": [[0.0, 1.0]] * 5,
            "pulses": [[1500.0, 2100.0]] * 5,
            "channel": (0, 1, 2, 3, 5),
            "min_us": 500.0,
            "max_us": 2500.0,
        },
        names={k: JOINT_NAMES for k in ("angles", "pulses", "channel", "min_us", "max_us")},
    ),
    Entry("Calibration.pulses", lambda q: AL5D.pulses(q), {"q": Q[0]}),
    Entry(
        "commands",
        lambda q, t, cal, rate, start_ms: commands(q, t, cal, rate=rate, start_ms=start_ms),
        {"q": Q, "t": [0.0, 0.5], "cal": AL5D, "rate": 20.0, "start_ms": 2000},
        # rate is used only for a Trajectory; start_ms None leaves out the start line
        allowed={"rate": set(BAD_VALUES), "start_ms": {"None"}},
        names={"q": JOINT_NAMES, "t": ("times",)},
        check=lines_ok,
    ),
    Entry(
        "commands (Trajectory)",
        lambda q, rate, start_ms: commands(q, cal=AL5D, rate=rate, start_ms=start_ms),
        {"q": FREE, "rate": 20.0, "start_ms": 2000},
        allowed={"start_ms": {"None"}},
        names={"q": JOINT_NAMES, "rate": ("Hz",)},
        check=lines_ok,
    ),
    Entry("resample", lambda traj, rate: resample(traj, rate), {"traj": FREE, "rate": 20.0}),
    Entry(
        "send",
        lambda lines, port, baudrate, dry_run, pace: send(lines, port, baudrate, dry_run=dry_run, pace=pace),
        {"lines": LINES, "port": io.StringIO(), "baudrate": 115200, "dry_run": False, "pace": False},
        fuzz=("lines", "baudrate", "dry_run", "pace"),  # a port name that does not open is an OSError: test_ssc32
        allowed={"pace": {"None", "True"}, "dry_run": {"True"}},
        check=lambda r: r.lines == 2,
    ),
]
