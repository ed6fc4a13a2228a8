"""Figures for docs/conventions.md, drawn by envmap itself from the built-in `axes` environment.

``make figures`` runs it with the project's .venv (it needs the installed package and
matplotlib) and rewrites docs/img/*_axes.png; the same matplotlib gives the same bytes.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import envmap
import matplotlib.pyplot as plt
import numpy as np
from envmap.environments import axes

OUT = Path(__file__).parent / "img"
# The horizontal cross of docs/conventions.md, face -> (column, row).
CROSS = {0: (2, 1), 1: (0, 1), 2: (1, 0), 3: (1, 2), 4: (1, 1), 5: (3, 1)}
NAMES = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"]


def display(image: np.ndarray) -> np.ndarray:
    """Linear RGB -> sRGB-ish display values in [0, 1]."""
    return np.clip(image[..., :3], 0, 1) ** (1 / 2.2)


def latlong_figure(latlong: envmap.LatLongMap) -> None:
    h, w = latlong.data.shape[:2]
    fig, ax = plt.subplots(figsize=(8, 4.6), dpi=100)
    ax.imshow(display(latlong.data), extent=(0, 1, 1, 0), aspect=0.5)
    for d, label in [((0, 0, 1), "+z"), ((1, 0, 0), "+x"), ((-1, 0, 0), "-x"), ((0, 0, -1), "-z")]:
        u, v = envmap.latlong_uv(np.array(d, dtype=float))
        for uu in (0.03, 0.97) if label == "-z" else (u,):  # -z is both the left and the right edge
            ax.annotate(
                label, (uu, v), color="white", ha="center", va="center", fontsize=11, weight="bold"
            )
    ax.annotate("+y (top row)", (0.5, 0.04), color="white", ha="center", fontsize=10)
    ax.annotate("-y (bottom row)", (0.5, 0.97), color="white", ha="center", fontsize=10)
    ax.set_xlabel("u = 0.5 + atan2(-x, z) / 2π")
    ax.set_ylabel("v = acos(y) / π")
    ax.set_title(f"lat-long ({w}x{h}) of envmap.environments.axes")
    fig.tight_layout()
    fig.savefig(OUT / "latlong_axes.png")
    plt.close(fig)


def cross_figure(cube: envmap.CubeMap) -> None:
    n = cube.data.shape[1]
    fig, ax = plt.subplots(figsize=(8, 6.2), dpi=100)
    canvas = np.ones((3 * n, 4 * n, 3))
    for f, (col, row) in CROSS.items():
        canvas[row * n : (row + 1) * n, col * n : (col + 1) * n] = display(cube.data[f])
    ax.imshow(canvas)
    for f, (col, row) in CROSS.items():
        x0, y0 = col * n, row * n
        ax.add_patch(plt.Rectangle((x0 - 0.5, y0 - 0.5), n, n, fill=False, color="black", lw=1))
        ax.text(
            x0 + n / 2,
            y0 + n / 2,
            NAMES[f],
            color="white",
            ha="center",
            va="center",
            fontsize=16,
            weight="bold",
        )
        ax.text(x0 + 3, y0 + 3, "s→, t↓", color="white", ha="left", va="top", fontsize=8)
    ax.set_axis_off()
    ax.set_title("horizontal cross (faces as stored, OpenGL orientation, row 0 = t = 0)")
    fig.tight_layout()
    fig.savefig(OUT / "cross_axes.png")
    plt.close(fig)


def sphere_figure(sphere: envmap.SphereMap) -> None:
    s = sphere.data.shape[0]
    fig, ax = plt.subplots(figsize=(4.5, 4.7), dpi=100)
    ax.imshow(display(sphere.data), extent=(0, 1, 0, 1))  # top row is t = 1
    for d, label in [
        ((0, 0, 1), "+z (centre)"),
        ((1, 0, 0), "+x"),
        ((0, 1, 0), "+y"),
        ((-1, 0, 0), "-x"),
    ]:
        st = envmap.spheremap_uv(np.array(d, dtype=float))
        ax.annotate(
            label, tuple(st), color="white", ha="center", va="center", fontsize=10, weight="bold"
        )
    ax.set_xlabel("s")
    ax.set_ylabel("t (1 at the top row)")
    ax.set_title(f"sphere map ({s}x{s}), view = identity")
    fig.tight_layout()
    fig.savefig(OUT / "sphere_axes.png")
    plt.close(fig)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    latlong = envmap.LatLongMap(axes(1024))
    latlong_figure(latlong)
    cross_figure(latlong.to_cube(256))
    sphere_figure(latlong.to_sphere(384))
    for p in sorted(OUT.glob("*_axes.png")):
        print(f"{p} ({p.stat().st_size // 1024} KB)")


if __name__ == "__main__":
    main()
