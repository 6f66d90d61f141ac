"""The picture of a tool's parts: a PNG of the expected size, every part's colour in it, and an
unknown tool refused."""

import numpy as np
import pytest
from matplotlib.image import imread

from toolphys.assets import load_tool
from toolphys.errors import AssetError
from toolphys.figure_file import FIGURE_DPI
from toolphys.record.part_figure import FIGURE_SIZE, draw_parts, parts_figure
from toolphys.record.stream import part_colors


def test_the_parts_figure_is_a_png_holding_every_parts_colour(tmp_path):
    tool = load_tool("hammer")
    path = draw_parts(tool, tmp_path / "figs" / "hammer.png")
    assert path.is_file()
    pixels = (imread(path)[..., :3] * 255).round().astype(np.uint8)
    assert pixels.shape[:2] == (round(FIGURE_SIZE[1] * FIGURE_DPI), round(FIGURE_SIZE[0] * FIGURE_DPI))
    present = {tuple(c) for c in pixels.reshape(-1, 3)}
    assert len(present) > 2 * len(tool.parts)  # not blank: shaded parts, text, grid
    missing = [p.title for p, c in zip(tool.parts, part_colors(len(tool.parts)), strict=True) if tuple(c) not in present]
    assert not missing, f"no pixel of the legend colour of {missing}"


def test_every_part_is_labelled_and_in_the_legend():
    tool = load_tool("knife")
    fig = parts_figure("knife")
    texts = {t.get_text() for ax in fig.axes for t in ax.texts}
    assert texts == {p.label for p in tool.parts}
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert [entry.split(" — ")[0] for entry in legend] == [p.title for p in tool.parts]
    assert any("person's grasp" in e for e in legend) and any("person's strike" in e for e in legend)
    for ax in fig.axes:
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x (m)", "y (m)", "z (m)")


def test_an_unknown_tool_is_refused(tmp_path):
    with pytest.raises(AssetError, match="unknown tool 'spoon'"):
        draw_parts("spoon", tmp_path / "spoon.png")
    assert not (tmp_path / "spoon.png").exists()
