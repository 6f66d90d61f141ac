"""Writing a matplotlib figure to a PNG file.

The figures are `matplotlib.figure.Figure` objects made without pyplot, so drawing one neither
switches the process's backend nor registers a figure that has to be closed (a notebook's own
plots are left alone).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["save_figure", "FIGURE_DPI"]

#: resolution of the PNG files the experiments and jobs write (dots per inch)
FIGURE_DPI = 120


def save_figure(fig, path, *, dpi: int = FIGURE_DPI) -> Path:
    """Write ``fig`` to ``path`` as PNG at ``dpi`` (folders created); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path
