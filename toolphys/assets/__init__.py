"""Assets: tools, targets, robots, demonstrations and task configs (DESIGN §2–3), and the builders
of the shipped tools and targets.

Names are resolved lazily so that loading a tool does not import pinocchio, and vice versa.
"""

from __future__ import annotations

from toolphys.lazy import lazy_exports

_EXPORTS = {
    "Part": "toolphys.assets.types",
    "Tool": "toolphys.assets.types",
    "Material": "toolphys.assets.types",
    "Target": "toolphys.assets.types",
    "Demonstration": "toolphys.assets.types",
    "Workspace": "toolphys.assets.types",
    "Robot": "toolphys.assets.types",
    "load_tool": "toolphys.assets.tools",
    "list_tools": "toolphys.assets.tools",
    "load_target": "toolphys.assets.targets",
    "list_targets": "toolphys.assets.targets",
    "load_material": "toolphys.assets.targets",
    "load_robot": "toolphys.assets.robots",
    "list_robots": "toolphys.assets.robots",
    "load_demo": "toolphys.assets.demos",
    "list_demos": "toolphys.assets.demos",
    "save_demo": "toolphys.assets.demos",
    "generate_demos": "toolphys.assets.demo_generator",
    "ToolShape": "toolphys.assets.tool_shapes",
    "TOOL_SHAPES": "toolphys.assets.tool_shapes",
    "build_tool": "toolphys.assets.tool_build",
    "TARGET_SHAPES": "toolphys.assets.target_shapes",
    "target_surface": "toolphys.assets.target_shapes",
    "build_target": "toolphys.assets.target_build",
    "load_task": "toolphys.assets.task",
    "list_tasks": "toolphys.assets.task",
    "data_dir": "toolphys.assets.paths",
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, tuple(__all__))
