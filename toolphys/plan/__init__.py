"""Planning tool use (DESIGN §6): CasADi dynamics from pinocchio, the Virtual Kinematic Chain, the
goal by IK or inside the optimal-control problem, free-final-time optimal control, strategy search
and baselines. Names are resolved lazily so that importing the package does not build CasADi."""

from __future__ import annotations

import sys
import types

from toolphys.lazy import lazy_exports

_EXPORTS = {
    "Dynamics": "toolphys.plan.dynamics",
    "Payload": "toolphys.plan.dynamics",
    "VKC": "toolphys.plan.vkc",
    "build_vkc": "toolphys.plan.vkc",
    "grasp_transform": "toolphys.plan.vkc",
    "Chain": "toolphys.plan.chain",
    "GoalIK": "toolphys.plan.ik",
    "IKResult": "toolphys.plan.ik",
    "goal_velocity": "toolphys.plan.ik",
    "OCP": "toolphys.plan.ocp",
    "OCPResult": "toolphys.plan.ocp",
    "Strategy": "toolphys.plan.strategy",
    "save_strategy": "toolphys.plan.strategy_store",
    "load_strategies": "toolphys.plan.strategy_store",
    "strategy_key": "toolphys.plan.strategy_store",
    "Planner": "toolphys.plan.solve",
    "solve": "toolphys.plan.solve",
    "limit_violations": "toolphys.plan.solve",
    "search": "toolphys.plan.search",
    "SearchResult": "toolphys.plan.search",
    "strategy_combinations": "toolphys.plan.search",
    "mimic_human": "toolphys.plan.baselines",
    "kinematic_planner": "toolphys.plan.baselines",
    "compiled_nlpsol": "toolphys.plan.compiled",
}

__all__ = list(_EXPORTS)


class _Package(types.ModuleType):
    """Keeps the exported functions ``search`` and ``solve`` visible when their submodules
    ``toolphys.plan.search`` / ``toolphys.plan.solve`` are imported: the import system binds a
    loaded submodule as an attribute of its package, which would shadow the function."""

    def __setattr__(self, name, value):
        if name in _EXPORTS and isinstance(value, types.ModuleType) and value.__name__ == f"{__name__}.{name}":
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, tuple(__all__))
