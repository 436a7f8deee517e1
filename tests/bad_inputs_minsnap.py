"""Bad-input entries for kin.minsnap: every public function, constructor and method, with every argument.

``MinSnapTrajectory.cost`` and ``snap_cost`` take no arguments; the methods inherited from
``PiecewisePolynomial`` (``segment_of``, ``derivative_coefficients``, ``to_ppoly``) belong to the
``ppoly`` entries.
"""

import dataclasses

from kin.minsnap import MinSnapTrajectory, SolveReport, allocate_times, min_snap, qp_matrices, snap_matrix

from .badinput import Entry

W = [[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]]
T = [1.0, 2.0]
TRAJ = min_snap(W, T)
OPTIONAL_ENDS = {"start": {"None", "empty"}, "end": {"None", "empty"}}  # None: at rest; []: free

ENTRIES = [
    Entry(
        "min_snap",
        lambda waypoints, durations, order, start, end, method, derivative, samples_per_segment: min_snap(
            waypoints,
            durations,
            order,
            start,
            end,
            method,
            derivative=derivative,
            samples_per_segment=samples_per_segment,
        ),
        {
            "waypoints": W,
            "durations": T,
            "order": 7,
            "start": None,
            "end": None,
            "method": "auto",
            "derivative": 4,
            "samples_per_segment": 20,
        },
        allowed={"order": {"None"}, **OPTIONAL_ENDS},
    ),
    Entry(
        "min_snap with bounds",
        lambda waypoints, durations, order, max_speed, max_accel, keep_out, samples_per_segment: min_snap(
            waypoints,
            durations,
            order,
            max_speed=max_speed,
            max_accel=max_accel,
            keep_out=keep_out,
            samples_per_segment=samples_per_segment,
        ),
        {
            "waypoints": W,
            "durations": T,
            "order": 9,
            "max_speed": 100.0,
            "max_accel": 1000.0,
            "keep_out": ([10.0, 10.0], 1.0),
            "samples_per_segment": 10,
        },
        fuzz=("order", "max_speed", "max_accel", "keep_out", "samples_per_segment"),
        allowed={"order": {"None"}, "max_speed": {"None"}, "max_accel": {"None"}, "keep_out": {"None"}},
    ),
    Entry(
        "allocate_times",
        lambda waypoints, total, method, order, start, end, derivative: allocate_times(
            waypoints, total, method, order=order, start=start, end=end, derivative=derivative
        ),
        {"waypoints": W, "total": 3.0, "method": "optimal", "order": None, "start": None, "end": None, "derivative": 4},
        # two waypoints in 7-D are a valid path of one segment
        allowed={"order": {"None"}, "waypoints": {"wrong shape"}, **OPTIONAL_ENDS},
    ),
    Entry(
        "snap_matrix",
        lambda order, T, derivative: snap_matrix(order, T, derivative=derivative),
        {"order": 7, "T": 2.0, "derivative": 4},
    ),
    Entry(
        "qp_matrices",
        lambda waypoints, durations, order, start, end, derivative: qp_matrices(
            waypoints, durations, order, start, end, derivative=derivative
        ),
        {"waypoints": W, "durations": T, "order": 7, "start": None, "end": None, "derivative": 4},
        allowed={"order": {"None"}, **OPTIONAL_ENDS},
    ),
    Entry(
        "MinSnapTrajectory",
        lambda normalised, normalised_end, durations, derivative, report, segment_costs: MinSnapTrajectory(
            normalised, normalised_end, durations, derivative, report, segment_costs
        ),
        {
            "normalised": TRAJ.normalised,
            "normalised_end": TRAJ.normalised_end,
            "durations": T,
            "derivative": 4,
            "report": TRAJ.report,
            "segment_costs": TRAJ.segment_costs,
        },
        allowed={"segment_costs": {"None"}},
    ),
    Entry("MinSnapTrajectory.__call__", lambda t, nu: TRAJ(t, nu), {"t": [0.5, 2.5], "nu": 1}),
    Entry("MinSnapTrajectory.jumps", lambda nu: TRAJ.jumps(nu), {"nu": 3}),
    Entry("MinSnapTrajectory.integral_of_squared", lambda nu: TRAJ.integral_of_squared(nu), {"nu": 4}),
    Entry(
        "SolveReport",
        lambda **fields: SolveReport(**fields),
        dataclasses.asdict(TRAJ.report),
        allowed={
            "status": {"string"},
            "polished": {"True"},
            "optimality": {"None"},
            "backward_error": {"None"},
            "bandwidth": {"None"},
            "solver_error": {"None"},
        },
    ),
]
