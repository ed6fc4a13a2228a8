"""Angular light-probe maps against OpenImageIO's ``maketx --lightprobe`` (openimageio-tools,
installed by the project's apt list): both convert the same probe to a lat-long map."""

from __future__ import annotations

import subprocess
from pathlib import Path

import envmap
import numpy as np
import OpenImageIO as oiio
from helpers import latlong_dir

S = 128


def _probe() -> np.ndarray:
    """An S x S angular map whose texels hold 0.5 + 0.5 d for their direction d (Debevec's
    formula restated: centre +z, right +x, up +y, radius proportional to the angle)."""
    j, i = np.mgrid[0:S, 0:S]
    x = (i + 0.5) / S * 2 - 1
    y = 1 - (j + 0.5) / S * 2
    rho = np.hypot(x, y)
    phi = np.pi * rho
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(rho > 0, np.sin(phi) / rho, np.pi)
    d = np.stack([x * k, y * k, np.cos(phi)], axis=-1)
    d[rho >= 1] = 0.0
    return (0.5 + 0.5 * d).astype(np.float32) * (rho < 1)[..., None]


def test_angular_to_latlong_agrees_with_maketx_lightprobe(tmp_path: Path) -> None:
    probe = _probe()
    source = tmp_path / "probe.exr"
    envmap.imwrite(source, probe)
    theirs_path = tmp_path / "maketx.exr"
    subprocess.run(
        ["maketx", "--lightprobe", str(source), "-o", str(theirs_path)],
        check=True,
        capture_output=True,
    )
    theirs = oiio.ImageBuf(str(theirs_path)).get_pixels(oiio.FLOAT)
    h, w = theirs.shape[:2]
    ours = np.asarray(envmap.AngularMap(probe).to_latlong(w).data)
    assert ours.shape == theirs.shape
    # Away from -z (the probe's rim, a single direction smeared over the whole circle) both
    # read the same smooth map: the difference is resampling only.
    jj, ii = np.mgrid[0:h, 0:w]
    d = latlong_dir(np.stack([(ii + 0.5) / w, (jj + 0.5) / h], axis=-1))
    away = d[..., 2] > -np.cos(np.radians(30))
    diff = np.abs(ours - theirs).max(axis=-1)[away]
    print(f"median {np.median(diff):.2e}, p99 {np.percentile(diff, 99):.2e}, max {diff.max():.2e}")
    # And both hold the direction they claim: our lat-long texel's colour decodes to its own
    # direction, which pins the orientation (a mirrored map would fail by ~1).
    decoded = (ours[away] - 0.5) * 2
    assert np.percentile(np.linalg.norm(decoded - d[away], axis=-1), 99) < 0.05
    assert np.median(diff) < 5e-3
    assert np.percentile(diff, 99) < 5e-2
