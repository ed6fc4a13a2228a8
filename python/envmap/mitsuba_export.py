"""Exporting a scene to Mitsuba 3: :func:`to_mitsuba` (a dict for ``mitsuba.load_dict``) and
:func:`export_mitsuba` (Mitsuba's XML, with its meshes as PLY and the environment as EXR
beside it), both written from the one plugin tree of :mod:`envmap.mitsuba_plugins` (the
translation, and its :data:`~envmap.mitsuba_plugins.MATERIALS` table). docs/mitsuba.md
explains it. What has no Mitsuba equivalent is listed in one :class:`MitsubaExportWarning`
per export.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from envmap.errors import EnvmapIOError, InvalidInputError
from envmap.mitsuba_plugins import (
    MATERIALS,
    RGB,
    MitsubaExportWarning,
    Plugin,
    Point,
    Transform,
    mitsuba_max_depth,
    scene_plugins,
    warn_unsupported,
)
from envmap.scene import Scene

__all__ = ["MATERIALS", "MitsubaExportWarning", "export_mitsuba", "mitsuba_max_depth", "to_mitsuba"]


# ---- plugin tree -> load_dict dict ----


def _to_dict(mi: Any, node: Plugin, folder: Path) -> Any:
    """The load_dict dict of `node`. An envmap gets its texels as an mi.Bitmap; a mesh is
    loaded at once through Mitsuba's own PLY reader from a file in `folder` (so the dict and
    the XML file hold the same floats: the reader renormalises the normals) and is passed on
    as the loaded shape."""
    params = {key: _dict_value(mi, value, folder) for key, value in node.params.items()}
    if node.texels is not None:
        params["bitmap"] = mi.Bitmap(node.texels)
    if node.mesh is None:
        return {"type": node.type, **params}
    ply = folder / f"mesh{len(list(folder.iterdir()))}.ply"
    ply.write_bytes(_ply_bytes(*node.mesh))
    return mi.load_dict({"type": node.type, "filename": str(ply), **params})


def _dict_value(mi: Any, value: Any, folder: Path) -> Any:
    if isinstance(value, Plugin):
        return _to_dict(mi, value, folder)
    if isinstance(value, RGB):
        return {"type": "rgb", "value": list(value.value)}
    if isinstance(value, Point):
        return mi.ScalarPoint3f(*value.value)
    if isinstance(value, Transform):
        return mi.ScalarTransform4f(value.matrix.tolist())
    return value


def to_mitsuba(scene: Scene, camera: Any, options: Any = None) -> dict[str, Any]:
    """The Mitsuba 3 scene dict (for ``mitsuba.load_dict``) of ``scene`` seen by ``camera``
    with ``options`` (``envmap.RenderOptions``, a dict of its fields as ``load_scene`` returns,
    or None for the defaults). Needs the ``mitsuba`` package; uses its current variant (sets
    ``scalar_rgb`` when none is set). The environment and meshes are held in memory (an
    ``mi.Bitmap`` and loaded meshes). Warns :class:`MitsubaExportWarning` listing what has no
    Mitsuba equivalent (module docstring, docs/mitsuba.md)."""
    import mitsuba as mi

    if mi.variant() is None:
        mi.set_variant("scalar_rgb")
    tree, notes = scene_plugins(scene, camera, options)
    warn_unsupported(notes)
    with tempfile.TemporaryDirectory(prefix="envmap-mitsuba-") as folder:
        return _to_dict(mi, tree, Path(folder))


# ---- plugin tree -> XML and files ----


def _number(x: float) -> str:
    return repr(float(x))


_TAGS = {bool: "boolean", int: "integer", float: "float", str: "string"}


def _xml(node: Plugin, attribute: str, indent: str, files: Mapping[int, str]) -> list[str]:
    """The XML lines of `node`; `attribute` its ``id="..."`` / ``name="..."`` (or ""), `files`
    the file name of each asset plugin by id()."""
    head = ' version="3.0.0"' if node.category == "scene" else f" type={quoteattr(node.type)}"
    lines = [f"{indent}<{node.category}{head}{attribute}>"]
    inner = indent + "    "
    if id(node) in files:
        lines.append(f'{inner}<string name="filename" value={quoteattr(files[id(node)])}/>')
    for key, value in node.params.items():
        label = quoteattr(key)
        if isinstance(value, Plugin):  # the scene's children by id, a plugin's by parameter name
            which = "id" if node.category == "scene" else "name"
            lines += _xml(value, f" {which}={label}", inner, files)
        elif isinstance(value, RGB):
            text = ", ".join(_number(c) for c in value.value)
            lines.append(f"{inner}<rgb name={label} value={quoteattr(text)}/>")
        elif isinstance(value, Point):
            x, y, z = (_number(c) for c in value.value)
            lines.append(f'{inner}<point name={label} x="{x}" y="{y}" z="{z}"/>')
        elif isinstance(value, Transform):
            text = " ".join(_number(c) for c in np.asarray(value.matrix).ravel())
            lines += [f"{inner}<transform name={label}>", f'{inner}    <matrix value="{text}"/>',
                      f"{inner}</transform>"]  # fmt: skip
        else:
            if isinstance(value, bool):
                text = "true" if value else "false"
            else:
                text = _number(value) if isinstance(value, float) else str(value)
            lines.append(f"{inner}<{_TAGS[type(value)]} name={label} value={quoteattr(text)}/>")
    if len(lines) == 1:  # no parameters: one empty element
        return [lines[0][:-1] + "/>"]
    lines.append(f"{indent}</{node.category}>")
    return lines


def _ply_bytes(vertices: np.ndarray, indices: np.ndarray, normals: np.ndarray) -> bytes:
    """A binary little-endian PLY: float x y z nx ny nz per vertex, uchar-int triangle lists."""
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        + "".join(f"property float {c}\n" for c in ("x", "y", "z", "nx", "ny", "nz"))
        + f"element face {len(indices)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    vertex = np.hstack([vertices, normals]).astype("<f4")
    face = np.zeros(len(indices), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face["n"], face["v"] = 3, indices
    return header.encode("ascii") + vertex.tobytes() + face.tobytes()


def _assets(node: Plugin) -> list[Plugin]:
    """Every plugin under `node` (itself included) that is written as a file, in order."""
    found = [node] if node.mesh is not None or node.texels is not None else []
    for value in node.params.values():
        if isinstance(value, Plugin):
            found += _assets(value)
    return found


def _temporary(path: Path) -> Path:
    """A temporary name beside `path`, keeping its extension (the image writer picks the
    format by it)."""
    return path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")


def export_mitsuba(
    path: str | os.PathLike[str], scene: Scene, camera: Any, options: Any = None
) -> list[Path]:
    """Writes the Mitsuba 3 XML scene of ``scene``, ``camera`` and ``options`` (as
    :func:`to_mitsuba`) to ``path``, its meshes beside it as ``<stem>.object<k>.ply`` and the
    environment as ``<stem>.environment.exr`` (referred to by file name, so the folder moves as
    a whole). Every file is written to a temporary name and renamed into place, the XML last,
    so nothing half-written is left. Does not need the ``mitsuba`` package. Returns the paths
    written, the XML first. Warns :class:`MitsubaExportWarning` as :func:`to_mitsuba`."""
    from envmap.imageio import imwrite

    out = Path(os.fspath(path))
    if out.suffix.lower() != ".xml":
        raise InvalidInputError(f"{out}: a Mitsuba scene is an .xml file")
    folder = out.parent
    if not folder.is_dir():
        problem = "is not a folder" if folder.exists() else "does not exist"
        raise EnvmapIOError(f"{out}: cannot write: folder '{folder}' {problem}")
    tree, notes = scene_plugins(scene, camera, options)
    files: dict[int, str] = {}
    for asset in _assets(tree):
        name = "environment.exr" if asset.texels is not None else f"{_key_of(tree, asset)}.ply"
        files[id(asset)] = f"{out.stem}.{name}"
    text = "\n".join(_xml(tree, "", "", files)) + "\n"
    written: list[Path] = []
    temporaries: list[tuple[Path, Path]] = []
    try:
        for asset in _assets(tree):
            target = folder / files[id(asset)]
            tmp = _temporary(target)
            temporaries.append((tmp, target))
            if asset.texels is not None:
                imwrite(tmp, asset.texels)
            else:
                assert asset.mesh is not None
                tmp.write_bytes(_ply_bytes(*asset.mesh))
        tmp = _temporary(out)
        temporaries.append((tmp, out))
        tmp.write_text(text, encoding="utf-8")
        for tmp, target in temporaries:  # assets first: an XML present means a complete scene
            os.replace(tmp, target)
            written.append(target)
    except (OSError, EnvmapIOError) as exc:
        for target in written:  # the assets of a scene whose XML could not be written
            target.unlink(missing_ok=True)
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise EnvmapIOError(f"{out}: cannot write: {reason}") from exc
    finally:
        for tmp, _target in temporaries:
            tmp.unlink(missing_ok=True)
    warn_unsupported(notes)
    return [written[-1], *written[:-1]]


def _key_of(tree: Plugin, asset: Plugin) -> str:
    """The scene-level id of the child that holds `asset`."""
    for key, value in tree.params.items():
        if isinstance(value, Plugin) and any(a is asset for a in _assets(value)):
            return key
    raise AssertionError("asset outside the scene")
