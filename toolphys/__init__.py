"""toolphys: learn how to use a tool from the physics of what the tool does.

The top-level names are imported lazily (PEP 562), so ``import toolphys`` is cheap and a room's
heavy stack (numba, casadi, pinocchio) loads only when one of its names is used.
"""

from __future__ import annotations

from toolphys.lazy import lazy_exports

__version__ = "0.1.0"

_EXPORTS = {
    # errors
    "ToolphysError": "toolphys.errors",
    "AssetError": "toolphys.errors",
    "SimulationError": "toolphys.errors",
    "LearnError": "toolphys.errors",
    "PlanningError": "toolphys.errors",
    "EvaluationError": "toolphys.errors",
    "ConfigError": "toolphys.errors",
    "RecordingError": "toolphys.errors",
    # values
    "GoalSpec": "toolphys.goal",
    "Tool": "toolphys.assets.types",
    "Part": "toolphys.assets.types",
    "Target": "toolphys.assets.types",
    "Material": "toolphys.assets.types",
    "Demonstration": "toolphys.assets.types",
    "Robot": "toolphys.assets.types",
    "Workspace": "toolphys.assets.types",
    # assets
    "load_tool": "toolphys.assets",
    "load_target": "toolphys.assets",
    "load_robot": "toolphys.assets",
    "load_demo": "toolphys.assets",
    "load_task": "toolphys.assets",
    # simulation
    "simulate": "toolphys.sim",
    "Trace": "toolphys.sim",
    "Effect": "toolphys.sim",
    # batches
    "run_batch": "toolphys.batch",
    "load_records": "toolphys.batch",
    "TrialRecord": "toolphys.batch",
    "BatchReport": "toolphys.batch",
    "trial_key": "toolphys.batch",
    "load_dataset": "toolphys.evaluate",
    # learning
    "fit_expression": "toolphys.learn",
    "idsr": "toolphys.learn",
    "PRG": "toolphys.learn",
    "GoalSampler": "toolphys.learn",
}

__all__ = ["__version__", *_EXPORTS]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, tuple(__all__))
