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


class SelfMotion(ValueError):
    """The actuated joints are locked, yet the mechanism can still move: a continuum of solutions.

    Raised by :meth:`kin.parallel.Planar3RRR.fk` for actuated angles at which the platform has
    infinitely many poses (a *self-motion*), so that no finite list of poses is the answer.

    Attributes
    ----------
    poses : ndarray, shape (k, 3)
        A sample of the continuum, rows ``(x, y, alpha)`` (mm, mm, rad), each closing every leg.
    isolated : ndarray, shape (m, 3)
        The assembly modes outside the continuum, if any (same units).
    """

    def __init__(self, message: str, poses: object = None, isolated: object = None) -> None:
        super().__init__(message)
        self.poses = poses
        self.isolated = isolated


__all__ += ["SelfMotion"]


class DampedWarning(UserWarning):
    """Joint rates were damped near a singularity: they do not meet the requested rate exactly.

    Issued by :meth:`kin.lynx.Lynxmotion.joint_rates` where a scaled singular value of the Jacobian is
    below the damping (with the default damping: exactly where :meth:`kin.lynx.Lynxmotion.singularity`
    names a singularity). Turn it into an error with ``warnings.simplefilter("error", kin.DampedWarning)``.
    """


__all__ += ["DampedWarning"]
