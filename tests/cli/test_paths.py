"""Output paths are checked before any work starts (railbridge.cli.paths)."""

from __future__ import annotations

from pathlib import Path

import pytest

from railbridge.cli.paths import figure_file, output_directory
from railbridge.errors import InputError


def test_output_directory_is_created(tmp_path: Path) -> None:
    target = tmp_path / "a" / "b"
    assert output_directory("--out", str(target)) == target
    assert target.is_dir()


def test_output_directory_refuses_a_file(tmp_path: Path) -> None:
    existing = tmp_path / "file.txt"
    existing.write_text("x")
    with pytest.raises(InputError, match=r"--out: .*names an existing file"):
        output_directory("--out", str(existing))


def test_output_directory_refuses_a_link(tmp_path: Path) -> None:
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    with pytest.raises(InputError, match="symbolic link"):
        output_directory("--out", str(tmp_path / "link"))


@pytest.mark.parametrize("name", ["noext", "figure.xyz", "figure."])
def test_figure_file_needs_a_known_extension(tmp_path: Path, name: str) -> None:
    with pytest.raises(InputError, match=r"--plot: .*ending in one of \.png"):
        figure_file("--plot", str(tmp_path / name))


def test_figure_file_needs_its_folder(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="folder that exists"):
        figure_file("--plot", str(tmp_path / "missing" / "f.png"))


def test_figure_file_says_it_replaces(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    existing = tmp_path / "f.PNG"
    existing.write_bytes(b"")
    assert figure_file("--plot", str(existing)) == existing
    assert "replaces the existing file" in capsys.readouterr().err
