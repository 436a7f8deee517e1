"""Exceptions raised by :mod:`kin`.

Every error a user can cause is a :class:`ValueError` (or a subclass), with a
message that names the offending value and the limit it broke.
"""

__all__ = ["Unreachable"]


class Unreachable(ValueError):
    """A target pose lies outside the reach of the mechanism.

    Raised for a *single* target; batch calls return NaN rows instead, so one
    unreachable sample does not abort a whole trajectory.
    """
