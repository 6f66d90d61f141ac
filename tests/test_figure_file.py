"""Writing figures as PNG files."""

from matplotlib.figure import Figure

from toolphys.figure_file import FIGURE_DPI, save_figure

PNG = b"\x89PNG\r\n\x1a\n"


def test_save_figure_writes_a_png_of_the_stated_resolution_into_new_folders(tmp_path):
    fig = Figure(figsize=(2.0, 1.0))
    fig.subplots().plot([0, 1], [0, 1])
    path = save_figure(fig, tmp_path / "a" / "b" / "line.png")
    data = path.read_bytes()
    assert data[:8] == PNG
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (2 * FIGURE_DPI, FIGURE_DPI)

