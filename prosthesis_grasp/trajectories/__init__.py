"""Human-like approach trajectories of the hand: dome starts, mesh goals, Bezier, slerp, timing."""

from __future__ import annotations

from prosthesis_grasp.trajectories.bezier import bezier, bezier_derivative
from prosthesis_grasp.trajectories.config import TrajectoryConfig
from prosthesis_grasp.trajectories.fov import CameraView, in_field_of_view
from prosthesis_grasp.trajectories.generate import (
    plan_trajectory,
    sample_trajectories,
    sample_trajectory,
)
from prosthesis_grasp.trajectories.poses import (
    GoalPose,
    InfeasibleTrajectoryError,
    check_object_mesh,
    goal_from_mesh,
    look_at_rotation,
    sample_start_positions,
)
from prosthesis_grasp.trajectories.timing import minimum_jerk
from prosthesis_grasp.trajectories.trajectory import Trajectory, TrajectorySample

__all__ = [
    "CameraView",
    "GoalPose",
    "InfeasibleTrajectoryError",
    "Trajectory",
    "TrajectoryConfig",
    "TrajectorySample",
    "bezier",
    "bezier_derivative",
    "check_object_mesh",
    "goal_from_mesh",
    "in_field_of_view",
    "look_at_rotation",
    "minimum_jerk",
    "plan_trajectory",
    "sample_start_positions",
    "sample_trajectories",
    "sample_trajectory",
]
