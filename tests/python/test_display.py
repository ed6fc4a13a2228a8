"""Short reprs and Jupyter displays (envmap.display), and the notebook under examples/ run by a
real Jupyter kernel (nbclient, ipykernel of this interpreter). PNGs are decoded by Pillow and
compared with the tone mapping stated in numpy (envmap.plot.tonemap is itself checked against
the formulas in test_tonemap.py)."""

from __future__ import annotations

import base64
import io
import json
import re
import sys
from pathlib import Path

import envmap
import numpy as np
import pytest
from envmap.plot import tonemap

ROOT = Path(__file__).resolve().parents[2]


def _decode(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int64)


def _codes(display: np.ndarray) -> np.ndarray:
    return np.round(np.clip(display, 0, 1) * 255).astype(np.int64)


def _same(shown: np.ndarray, want: np.ndarray) -> bool:
    """8-bit codes equal but for rounding: none off by more than 1, almost all exact."""
    diff = np.abs(np.asarray(shown, np.float64) - want)
    return bool(diff.max() <= 1 and np.mean(diff == 0) >= 0.99)


@pytest.fixture(scope="module")
def maps() -> list[object]:
    rng = np.random.default_rng(5)
    image = rng.uniform(0.0, 4.0, size=(8, 16, 3)).astype(np.float32)
    faces = rng.uniform(0.0, 2.0, size=(6, 5, 5, 4)).astype(np.float32)
    square = rng.uniform(0.0, 1.0, size=(9, 9, 3)).astype(np.float32)
    return [
        envmap.LatLongMap(image),
        envmap.CubeMap(faces),
        envmap.SphereMap(square),
        envmap.AngularMap(square),
        envmap.FisheyeMap(square),
        envmap.DualFisheyeMap(rng.uniform(0, 1, size=(6, 12, 3)).astype(np.float32)),
    ]


def test_map_reprs_are_short_and_state_shape_layout_range(maps: list[object]) -> None:
    for m in maps:
        data = np.asarray(m.data)  # type: ignore[attr-defined]
        shape = "x".join(str(n) for n in m.shape)  # type: ignore[attr-defined]
        want = (
            f"{type(m).__name__}({shape}, layout={m.layout}, "  # type: ignore[attr-defined]
            f"range=[{data.min():.4g}, {data.max():.4g}])"
        )
        assert repr(m) == want
        assert len(repr(m)) < 120


def test_map_png_is_the_tone_mapped_latlong_thumbnail(maps: list[object]) -> None:
    for m in maps:
        png = m._repr_png_()  # type: ignore[attr-defined]
        latlong = np.asarray(m.to_latlong(256).data)[..., :3]  # type: ignore[attr-defined]
        assert _same(_decode(png), _codes(tonemap(latlong, "auto"))), type(m)


@pytest.fixture(scope="module")
def comparison() -> envmap.Comparison:
    from envmap.builtin_comparisons import build

    scene, camera, options, _ = build("glass_sphere_true", 40, 30, env_width=64)
    return envmap.compare(scene, camera, **options)


def test_render_result_repr_and_png() -> None:
    from envmap.builtin_comparisons import build

    scene, camera, _, _ = build("glass_sphere_true", 600, 20, env_width=64)
    result = envmap.render(scene, camera, mode="raytrace", aovs=["depth"])
    lo, hi = result.image.min(), result.image.max()
    assert (
        repr(result) == f"RenderResult(image=600x20x3, range=[{lo:.4g}, {hi:.4g}], aovs=['depth'])"
    )
    shown = _decode(result._repr_png_())
    # 600 wide: every 3rd pixel (the smallest stride that fits 256).
    assert shown.shape == (7, 200, 3)
    assert _same(shown, _codes(tonemap(result.image[::3, ::3])))


def test_comparison_repr_and_html(comparison: envmap.Comparison) -> None:
    from envmap.plot import LABEL_COLORS, error_colors, flip_colors, label_colors

    c = comparison
    text = repr(c)
    assert text.startswith("Comparison(40x30, ") and len(text) < 300 and "\n" not in text
    assert f"object_pixels={c.object_pixels}" in text
    html = c._repr_html_()
    pictures = [
        base64.b64decode(s) for s in re.findall(r'src="data:image/png;base64,([^"]+)"', html)
    ]
    want = [tonemap(c.envmap), tonemap(c.raytrace), error_colors(c.error), flip_colors(c.flip),
            label_colors(c.labels)]  # fmt: skip
    assert len(pictures) == len(want)
    for png, colors in zip(pictures, want):
        assert _same(_decode(png), _codes(colors))
    for label in envmap.Label:
        s = c.stats[label.name]
        row = f"<td>{label.name}</td><td>{s['pixels']}</td>"
        assert (row in html) == (s["pixels"] > 0), label.name
        if s["pixels"]:
            color = ",".join(str(v) for v in LABEL_COLORS[int(label)])
            assert f"rgb({color})" in html
            assert f"<td>{s['mean_flip']:.4f}</td>" in html


def test_the_example_notebook_runs_in_a_kernel(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import nbformat
    from nbclient import NotebookClient

    # A kernel spec of this very interpreter (the venv's), whatever else Jupyter finds.
    spec = tmp_path / "kernels" / "envmap-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "envmap test", "language": "python",
    }))  # fmt: skip
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path))
    notebook = nbformat.read(ROOT / "examples" / "jupyter_compare.ipynb", as_version=4)
    client = NotebookClient(notebook, kernel_name="envmap-test", timeout=600,
                            resources={"metadata": {"path": str(tmp_path)}})  # fmt: skip
    client.execute()
    assert (tmp_path / "figure.pdf").read_bytes().startswith(b"%PDF-")
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    kinds = [set(o.get("data", {})) for o in outputs if o.output_type == "execute_result"]
    assert sum("image/png" in k for k in kinds) >= 3, kinds  # map, render, figure
    assert any("text/html" in k for k in kinds), kinds  # the comparison
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "LatLongMap(" in printed and "layout=" in printed and "Comparison(96x72" in printed
    assert "mean FLIP" in printed
