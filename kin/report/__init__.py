r"""The coursework report's data and formulas *as printed*: one source for notebooks and tests.

Everything here is transcribed from the report (kept at ``../shared/seed/``), with its table,
equation or appendix number, so that a notebook or a test can show exactly where the printed
version goes wrong next to what :mod:`kin` computes. Nothing in the rest of :mod:`kin` imports
this module: it is evidence, not machinery.

Units as in the report: millimetres and radians (degrees only where a table prints them).

Sections
--------
* Part I, forward kinematics (Table 1, Eq. 6, Appendix A)
* Part I, inverse kinematics (Tables 2-4, Eqs. 9-19)
* Part I, trajectories (Eqs. 22-32, Appendices B-D)
* Part II, the planar 3-RRR robot (Table 5, Eqs. 33-47, Appendices F-G)
* Part III, minimum snap (Eqs. 48-55, Tables 6-7, Appendix H)

Modules
-------
``lynx_fk``, ``lynx_ik``, ``trajectories`` (Part I), ``parallel`` (Part II) and ``minsnap`` (Part III).
"""

from .lynx_fk import (
    APPENDIX_A_ROWS,
    APPENDIX_A_T,
    SECTION_1_3,
    TABLE1,
    Section13,
    T45_printed,
    Table1Row,
    appendix_a_ef_pitch,
    appendix_a_links,
    appendix_a_workspace,
    distal_val,
    eq6,
)
from .lynx_ik import (
    TABLE2,
    TABLE3,
    TABLE4,
    eq9_wrist,
    eq10_cos_theta_c,
    eq12_theta3,
    eq14_theta2,
    eq15_theta4,
    eq17_theta1,
    eq18,
    eq19,
    get_ik,
)
from .minsnap import (
    APPENDIX_H_A,
    APPENDIX_H_CALL,
    APPENDIX_H_D,
    APPENDIX_H_H,
    EQ48_DESCRIBED_AS,
    EQ48_LABELS,
    TABLE7,
    eq49_snap_matrix_as_printed,
    snap_cost_as_printed,
    snap_integral_as_printed,
    snap_squared_as_printed,
    table6_a_eq,
)
from .parallel import (
    TABLE5,
    appendix_f_leg_vectors,
    appendix_f_theta,
    appendix_g_points,
    appendix_g_theta,
    eq36_platform_directions,
    eq40_theta,
    eq43_coefficients,
    eq47_as_printed,
    leg_vectors_as_printed,
    leg_vectors_substituted,
)
from .trajectories import (
    APPENDIX_B,
    APPENDIX_C,
    APPENDIX_D,
    FIGURE_CAPTIONS,
    appendix_b_velocity,
    appendix_c_path,
    appendix_c_ticks,
    eq32_segment_time,
    get_coeff,
    look_ahead_point,
)

__all__ = [
    "APPENDIX_A_ROWS",
    "APPENDIX_A_T",
    "APPENDIX_B",
    "APPENDIX_C",
    "APPENDIX_D",
    "APPENDIX_H_A",
    "APPENDIX_H_CALL",
    "APPENDIX_H_D",
    "APPENDIX_H_H",
    "EQ48_DESCRIBED_AS",
    "EQ48_LABELS",
    "FIGURE_CAPTIONS",
    "SECTION_1_3",
    "TABLE1",
    "TABLE2",
    "TABLE3",
    "TABLE4",
    "TABLE5",
    "TABLE7",
    "Section13",
    "T45_printed",
    "Table1Row",
    "appendix_a_ef_pitch",
    "appendix_a_links",
    "appendix_a_workspace",
    "appendix_b_velocity",
    "appendix_c_path",
    "appendix_c_ticks",
    "appendix_f_leg_vectors",
    "appendix_f_theta",
    "appendix_g_points",
    "appendix_g_theta",
    "distal_val",
    "eq6",
    "eq9_wrist",
    "eq10_cos_theta_c",
    "eq12_theta3",
    "eq14_theta2",
    "eq15_theta4",
    "eq17_theta1",
    "eq18",
    "eq19",
    "eq32_segment_time",
    "eq36_platform_directions",
    "eq40_theta",
    "eq43_coefficients",
    "eq47_as_printed",
    "eq49_snap_matrix_as_printed",
    "get_coeff",
    "get_ik",
    "leg_vectors_as_printed",
    "leg_vectors_substituted",
    "look_ahead_point",
    "snap_cost_as_printed",
    "snap_integral_as_printed",
    "snap_squared_as_printed",
    "table6_a_eq",
]
