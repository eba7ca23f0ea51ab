"""Trajectory planning: timing laws, segment geometries and the table-driven planner.

The implementation package; users import the planner's names from :mod:`scara.trajectory`.
"""

from .planner import PathPoint, PathSegment, PlanningError, Trajectory, TrajectorySample, plan
from .timing import Trapezoid

__all__ = ["PathPoint", "PathSegment", "PlanningError", "Trajectory", "TrajectorySample", "Trapezoid", "plan"]
