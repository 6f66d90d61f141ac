"""The one exception hierarchy of toolphys.

Every error a user can provoke derives from :class:`ToolphysError`, so ``except ToolphysError``
catches all of them. Messages say what was wrong, where (file, field, step), and what is valid.
Data an error carries are declared constructor arguments (`SimulationError`'s ``trace``).
This module imports nothing of toolphys, so every room may raise its errors.
"""

from __future__ import annotations

__all__ = [
    "ToolphysError",
    "AssetError",
    "SimulationError",
    "LearnError",
    "PlanningError",
    "EvaluationError",
    "ConfigError",
    "RecordingError",
]


class ToolphysError(Exception):
    """Base class of every error raised by toolphys."""


class ConfigError(ToolphysError, ValueError):
    """A setting, CLI option or TOML field has an invalid value."""


class AssetError(ToolphysError, ValueError):
    """A tool, target, robot or demonstration is missing or malformed."""


class SimulationError(ToolphysError, RuntimeError):
    """A simulation cannot start or cannot continue (intersection, divergence, NaN).

    Parameters
    ----------
    message : str
        What went wrong, and where (step, time in s, quantity).
    trace : toolphys.sim.Trace, optional
        The trial up to the failing step, when a running simulation failed
        (`toolphys.sim.Simulation.run`): frames 0 … k − 1 for a failure in step k.

    Attributes
    ----------
    trace : toolphys.sim.Trace or None
        The partial trace given to the constructor; None for an error raised before a run
        started or outside one.
    """

    trace: object | None

    def __init__(self, message: str = "", *, trace: object | None = None):
        super().__init__(message)
        self.trace = trace


class LearnError(ToolphysError, ValueError):
    """A dataset or hierarchy cannot be learned from (NaN, constant column, cycle, ...)."""


class PlanningError(ToolphysError, ValueError):
    """A planning input is malformed (goal file, robot, part)."""


class EvaluationError(ToolphysError, RuntimeError):
    """A strategy cannot be executed or an experiment cannot be run."""


class RecordingError(ToolphysError, ValueError):
    """A recording or trace file is missing, unreadable or corrupt."""
