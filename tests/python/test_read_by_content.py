"""Image files are read by their content, not their extension (maketx's .tx)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import envmap
import numpy as np
from envmap.imageio import imread, imwrite


def _tiff(tmp_path: Path) -> tuple[Path, np.ndarray]:
    pixels = np.random.default_rng(1).random((16, 32, 3)).astype(np.float32)
    path = tmp_path / "sky.tif"
    imwrite(path, pixels)
    return path, pixels


def test_a_maketx_tx_file_loads_as_a_map(tmp_path: Path) -> None:
    tif, pixels = _tiff(tmp_path)
    tx = tmp_path / "sky.tx"
    maketx = shutil.which("maketx")
    if maketx:  # a tiled, mip-mapped TIFF
        subprocess.run([maketx, "--format", "tiff", "-d", "float", str(tif),
                        "-o", str(tx)], check=True, capture_output=True)  # fmt: skip
    else:
        shutil.copy(tif, tx)
    np.testing.assert_array_equal(imread(tx), pixels)
    m = envmap.load_envmap(tx)
    assert m.layout == "latlong"
    np.testing.assert_array_equal(m.data, pixels)


def test_a_tiff_by_any_name_reads(tmp_path: Path) -> None:
    tif, pixels = _tiff(tmp_path)
    other = tmp_path / "sky.data"
    shutil.copy(tif, other)
    np.testing.assert_array_equal(imread(other), pixels)
