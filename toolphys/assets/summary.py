"""Tables of every shipped asset (what ``python -m toolphys.run assets`` prints).

Each function returns a polars DataFrame, one row per asset, SI units in the column names.
"""

from __future__ import annotations

import numpy as np
import polars as pl

__all__ = ["tools_table", "targets_table", "robots_table", "demos_table", "asset_names"]


def tools_table() -> pl.DataFrame:
    """Tools: material, density (kg/m³), mass (kg), bounding-box size (m), faces, parts, the parts a
    person grasps and strikes with (``label (index name)``)."""
    from toolphys.assets.tools import list_tools, load_tool

    rows = []
    for name in list_tools():
        tool = load_tool(name)
        ext = np.asarray(tool.mesh.extents)
        rows.append({
            "tool": name,
            "material": tool.material,
            "density_kg_m3": float(tool.density),
            "mass_kg": round(float(tool.mass), 4),
            "size_m": "×".join(f"{e:.3f}" for e in ext),
            "faces": int(len(tool.mesh.faces)),
            "parts": len(tool.parts),
            "grasp/strike": f"{tool.part(tool.human_grasp).title} / {tool.part(tool.human_strike).title}",
        })
    return pl.DataFrame(rows)


def targets_table() -> pl.DataFrame:
    """Targets: vertices, tets, minimum dihedral angle (deg), material (E Pa, ν, ρ, stretch)."""
    from toolphys.assets.targets import list_targets, load_target
    from toolphys.assets.tet_quality import tet_quality

    rows = []
    for name in list_targets():
        target = load_target(name)
        q = tet_quality(target.vertices, target.tets)
        m = target.material
        rows.append({
            "target": name,
            "vertices": q.n_vertices,
            "tets": q.n_tets,
            "min_dihedral_deg": round(float(np.degrees(q.min_dihedral)), 2),
            "size_m": "×".join(f"{e:.4f}" for e in np.ptp(target.vertices, axis=0)),
            "E_Pa": m.E,
            "nu": m.nu,
            "rho_kg_m3": m.rho,
            "fracture_stretch": m.fracture_stretch,
        })
    return pl.DataFrame(rows)


def robots_table() -> pl.DataFrame:
    """Robots: DoF, end-effector frame, joint ranges, max |q̇| (rad/s) and max |τ| (N m)."""
    from toolphys.assets.robots import list_robots, load_robot

    rows = []
    for name in list_robots():
        robot = load_robot(name)
        rows.append({
            "robot": name,
            "dof": robot.dof,
            "ee_frame": robot.ee_frame,
            "q_range_rad": f"[{np.min(robot.q_min):.2f}, {np.max(robot.q_max):.2f}]",
            "v_max_rad_s": f"{np.min(robot.v_max):.2f}–{np.max(robot.v_max):.2f}",
            "tau_max_Nm": f"{np.min(robot.tau_max):.1f}–{np.max(robot.tau_max):.1f}",
            "target_m": np.round(robot.workspace.target_position, 3).tolist(),
            "table_z_m": robot.workspace.table_height,
        })
    return pl.DataFrame(rows)


def demos_table() -> pl.DataFrame:
    """Demonstration sets: task, count, tool, target, effect labels with their counts."""
    from collections import Counter

    from toolphys.assets.demos import list_demos, load_demo
    from toolphys.assets.paths import data_dir

    rows = []
    for task_dir in sorted(p for p in (data_dir() / "demos").iterdir() if p.is_dir()):
        names = list_demos(task_dir.name)
        if not names:
            continue
        demos = [load_demo(n) for n in names]
        labels = Counter(d.effect for d in demos)
        rows.append({
            "task": task_dir.name,
            "demos": len(demos),
            "tool": demos[0].tool,
            "target": demos[0].target,
            "labels": ", ".join(f"{k} {v}" for k, v in sorted(labels.items())),
            "duration_s": f"{min(d.t[-1] - d.t[0] for d in demos):.2f}–{max(d.t[-1] - d.t[0] for d in demos):.2f}",
        })
    return pl.DataFrame(rows)


def asset_names() -> dict[str, list[str]]:
    """Every shipped name by kind: ``{"tool": [...], "target": [...], "robot": [...]}``."""
    from toolphys.assets.robots import list_robots
    from toolphys.assets.targets import list_targets
    from toolphys.assets.tools import list_tools

    return {"tool": list_tools(), "target": list_targets(), "robot": list_robots()}
