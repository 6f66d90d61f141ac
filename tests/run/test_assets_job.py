"""The ``assets`` job: its tables and the recordings of ``--show``."""

import pytest

from toolphys.assets import list_robots, list_targets, list_tools, load_tool
from toolphys.record import read_recording
from toolphys.run.cli import main


def test_assets_table_lists_every_asset(capsys):
    assert main(["assets"]) == 0
    out = capsys.readouterr().out
    for name in list_tools() + list_targets() + list_robots():
        assert name in out
    for section in ("tools", "targets", "robots", "demonstrations"):
        assert f"\n{section}\n" in out


def test_show_tool_records_every_part_and_its_normal(tmp_path, capsys):
    assert main(["assets", "--show", "hammer", "--out", str(tmp_path)]) == 0
    entities = read_recording(tmp_path / "asset-hammer.rrd")
    tool = load_tool("hammer")
    for part in tool.parts:
        assert "Mesh3D:vertex_positions" in entities[f"/tool/parts/{part.name}"].components
    assert "Arrows3D:vectors" in entities["/tool/normals"].components
    assert "rerun" in capsys.readouterr().out


def test_show_tool_png_draws_its_parts(tmp_path, capsys):
    png = tmp_path / "hammer-parts.png"
    assert main(["assets", "--show", "hammer", "--png", str(png)]) == 0
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in capsys.readouterr().out
    assert main(["assets", "--png", str(png)]) == 1
    assert "--png draws the parts of the tool given with --show" in capsys.readouterr().err
    assert main(["assets", "--show", "walnut_coarse", "--png", str(tmp_path / "w.png")]) == 1
    assert "unknown tool 'walnut_coarse'" in capsys.readouterr().err


def test_show_robot_records_its_links(tmp_path):
    assert main(["assets", "--show", "ur5", "--out", str(tmp_path)]) == 0
    entities = read_recording(tmp_path / "asset-ur5.rrd")
    links = [e for e in entities if e.startswith("/robot/")]
    assert len(links) >= 6
    assert "/workspace/target" in entities


def test_show_target_records_its_surface(tmp_path):
    assert main(["assets", "--show", "walnut_coarse", "--out", str(tmp_path)]) == 0
    assert "/target/surface" in read_recording(tmp_path / "asset-walnut_coarse.rrd")


def test_show_unknown_name_lists_valid_ones(tmp_path, capsys):
    assert main(["assets", "--show", "banana", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "no tool, target or robot named 'banana'" in err and "hammer" in err and "ur5" in err


def test_corrupt_recording_is_a_clear_error(tmp_path):
    from toolphys import RecordingError, ToolphysError

    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not a recording")
    with pytest.raises(RecordingError, match="corrupt or not a rerun file"):
        read_recording(bad)
    assert issubclass(RecordingError, ToolphysError)
