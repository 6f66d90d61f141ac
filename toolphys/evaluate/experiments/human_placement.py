"""Where the person stands: Fig. 4's ranking over the table's height and the walnut's distance.

The paper does not say where its human arm stands relative to the walnut, and Fig. 4's answer
depends on it. `human_placement` repeats `human_strategies` with the table top at each height
``h`` (m, world z; the arm's pelvis is at ``STANDING_PELVIS_HEIGHT``) and the walnut at each
distance ``d`` (m) in front of the pelvis, its lateral offset kept from the arm's workspace:
``Workspace(h, (d, y₀, h))``. Each cell records how many strategies are valid, where the cheapest
human-like one ranks among them (grasp the handle, strike with the face), its total cost and the
cheapest strategy there.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from toolphys.errors import ConfigError
from toolphys.evaluate.experiments.human_strategies import human_strategies
from toolphys.evaluate.experiments.settings import ExperimentSize, batch_subfolder

__all__ = ["HumanPlacement", "human_placement", "draw_human_placement", "DEFAULT_HEIGHTS", "DEFAULT_DISTANCES"]

#: m: table tops from a standing workbench (0.80, 0.58 m below the shoulder) to 0.33 m below the
#: shoulder (1.05), where a seated person's table is
DEFAULT_HEIGHTS = (0.80, 0.95, 1.05)
#: m: the walnut in front of the pelvis, from below the resting hand (0.40) to the reach's edge
DEFAULT_DISTANCES = (0.40, 0.50, 0.60, 0.70)


@dataclass
class HumanPlacement:
    """Result of `human_placement`.

    table : polars DataFrame, one row per placement: ``height``, ``distance`` (m), ``valid``
        (strategies), ``human_rank`` (0 = cheapest, null when no human-like strategy is valid),
        ``effective_rank`` (among the executed strategies that produce the effect, null when
        none is executed or human-like) and ``effective_excess`` (its cost over the cheapest of
        those, as `HumanStrategies.effective_excess`), ``human`` (its parts, ``"p2_back→p6"``),
        ``human_total``, ``best`` and ``best_total``
        (the cheapest strategy's parts and cost, null when none is valid).
    default : ``(height, distance)`` of the robot's own workspace.  robot, tool : names.
    """

    table: object
    default: tuple[float, float]
    robot: str
    tool: str


def human_placement(*, heights=DEFAULT_HEIGHTS, distances=DEFAULT_DISTANCES, tool: str = "hammer",
                    robot: str = "human_arm", size: ExperimentSize | None = None, out=None, executor: str = "serial",
                    workers: int | None = None, address: str | None = None, seed: int = 0,
                    verified: int = 0, progress=None) -> HumanPlacement:
    """Rank the person's strategy at every placement (module docstring).

    Parameters
    ----------
    heights : table-top heights (m, world z), each above 0.  distances : walnut distances in
        front of the pelvis (m), each above 0.
    tool, robot, size, executor, workers, address, seed, verified : as for `human_strategies`
        (by default no strategy is executed: the ranking by planned cost).
    out : folder of the placements' batches, ``out/<height>-<distance>/`` each (resumable);
        None: temporary folders.
    progress : optional callable ``progress(n_done, n_total)`` over the placements.
    """
    import numpy as np
    import polars as pl

    from toolphys.assets import load_robot
    from toolphys.assets.types import Workspace

    heights, distances = [float(h) for h in heights], [float(d) for d in distances]
    for label, values in (("heights", heights), ("distances", distances)):
        if not values or min(values) <= 0.0:
            raise ConfigError(f"human_placement: {label} must be one or more positive lengths (m), got {values}")
    own = load_robot(robot).workspace
    lateral = float(own.target_position[1])
    rows, cells = [], [(h, d) for h in heights for d in distances]
    for i, (h, d) in enumerate(cells):
        r = human_strategies(tool=tool, robot=robot, size=size, out=batch_subfolder(out, f"{h!r}-{d!r}"),
                             executor=executor, workers=workers, address=address, seed=seed, verified=verified,
                             workspace=Workspace(h, np.array([d, lateral, h])))
        valid = r.table.filter(pl.col("status") == "ok")
        human = valid.filter(pl.col("human_like")).head(1)
        rows.append({
            "height": h, "distance": d, "valid": valid.height, "human_rank": r.human_rank,
            "effective_rank": r.effective_rank, "effective_excess": r.effective_excess,
            "human": f"{human['affordance'][0]}→{human['functional'][0]}" if human.height else None,
            "human_total": float(human["total"][0]) if human.height else None,
            "best": f"{valid['affordance'][0]}→{valid['functional'][0]}" if valid.height else None,
            "best_total": float(valid["total"][0]) if valid.height else None,
        })
        if progress is not None:
            progress(i + 1, len(cells))
    schema = {"height": pl.Float64, "distance": pl.Float64, "valid": pl.Int64, "human_rank": pl.Int64,
              "effective_rank": pl.Int64, "effective_excess": pl.Float64,
              "human": pl.String, "human_total": pl.Float64, "best": pl.String, "best_total": pl.Float64}
    return HumanPlacement(table=pl.DataFrame(rows, schema=schema),
                          default=(float(own.table_height), float(own.target_position[0])), robot=robot, tool=tool)


def draw_human_placement(result: HumanPlacement, path) -> Path:
    """Heat map of the person's rank as a fraction of the valid strategies (dark: cheapest), each
    cell labelled ``rank/valid``, grey where none is valid; the arm's own placement outlined.
    Written as a PNG."""
    import matplotlib
    import numpy as np
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    from toolphys.figure_file import save_figure

    t = result.table
    heights, distances = sorted(set(t["height"])), sorted(set(t["distance"]))
    share = np.full((len(heights), len(distances)), np.nan)
    fig = Figure(figsize=(1.6 * len(distances) + 2.5, 1.1 * len(heights) + 1.8))
    ax = fig.subplots()
    for row in t.iter_rows(named=True):
        i, j = heights.index(row["height"]), distances.index(row["distance"])
        if row["human_rank"] is not None:
            share[i, j] = row["human_rank"] / max(row["valid"] - 1, 1)
            label = f"{row['human_rank'] + 1}/{row['valid']}\n{row['human']}"
        else:
            label = "none valid" if row["valid"] == 0 else f"–/{row['valid']}"
        ax.text(j, i, label, ha="center", va="center", fontsize=7)
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="#dddddd")
    image = ax.imshow(np.ma.masked_invalid(share), cmap=cmap, vmin=0.0, vmax=1.0, origin="lower", aspect="auto")
    if result.default[0] in heights and result.default[1] in distances:
        i, j = heights.index(result.default[0]), distances.index(result.default[1])
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=2))
    ax.set_xticks(range(len(distances)), [f"{d:.2f}" for d in distances])
    ax.set_yticks(range(len(heights)), [f"{h:.2f}" for h in heights])
    ax.set_xlabel("walnut in front of the pelvis (m)")
    ax.set_ylabel("table top (m)")
    ax.set_title(f"{result.robot} + {result.tool}: the person's rank / valid strategies\n"
                 "(0 = cheapest; red: the arm's own workspace)", fontsize=9)
    fig.colorbar(image, ax=ax, label="rank / (valid − 1)")
    fig.tight_layout()
    return save_figure(fig, path)
