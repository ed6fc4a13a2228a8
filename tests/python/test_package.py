"""The package imports and its error types map as documented."""

from __future__ import annotations

import subprocess
import sys

import envmap


def test_version_is_the_cmake_project_version() -> None:
    from pathlib import Path

    cmake = (Path(__file__).parents[2] / "CMakeLists.txt").read_text()
    assert f"project(envmap VERSION {envmap.__version__} " in cmake


def test_error_types_derive_from_builtin_conventions() -> None:
    assert issubclass(envmap.InvalidInputError, ValueError)
    assert issubclass(envmap.EnvmapIOError, OSError)
    assert issubclass(envmap.EnvmapFileNotFoundError, FileNotFoundError)
    for cls in (envmap.InvalidInputError, envmap.EnvmapIOError, envmap.EnvmapFileNotFoundError):
        assert issubclass(cls, envmap.EnvmapError)


def test_cli_without_command_prints_help_and_exits_2() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "envmap"], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert "usage: envmap" in proc.stdout
