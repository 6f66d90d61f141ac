"""Opening a rerun recording file with its default blueprint."""

from __future__ import annotations

from pathlib import Path

import rerun as rr

__all__ = ["open_recording", "part_colors"]


def open_recording(path, application_id: str, blueprint=None) -> rr.RecordingStream:
    """A recording stream that writes to ``path`` (folders created), with ``blueprint`` sent first.

    The file is complete once the stream is flushed or garbage collected; callers ``flush()``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(application_id)
    rec.save(str(path))
    if blueprint is not None:
        rec.send_blueprint(blueprint)
    return rec


def part_colors(n: int):
    """``n`` distinct RGB colours (uint8, shape (n, 3)) from matplotlib's tab20 map: its ten
    saturated hues first, then their light partners, so that neighbouring indices differ in hue."""
    import matplotlib
    import numpy as np

    cmap = matplotlib.colormaps["tab20"]
    order = [2 * (i % 10) + (i // 10) % 2 for i in range(n)]
    return (np.array([cmap(k)[:3] for k in order]) * 255).astype(np.uint8)
