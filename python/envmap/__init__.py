"""envmap: environment mapping, exactly.

Cube, sphere and latitude-longitude environment maps with tested conventions, an Embree ray
caster with classic environment-mapping, fixed-function and ray-tracing modes, and a
per-pixel account of where environment mapping departs from ray tracing.

Arrays in and out are numpy: directions have shape (..., 3); images are H x W x C float32,
linear RGB.
"""

from __future__ import annotations

import os as _os

from envmap.errors import EnvmapError, EnvmapFileNotFoundError, EnvmapIOError, InvalidInputError

# Developer loop: ENVMAP_DEV_BUILD=<cmake build dir> imports a freshly built _core from there
# instead of the installed one (see README, "Developing").
if _os.environ.get("ENVMAP_DEV_BUILD"):
    __path__.insert(0, _os.environ["ENVMAP_DEV_BUILD"])

from envmap import _core

__version__: str = _core.__version__

from envmap import environment_maps, environments, geometry, mapping, names, transform
from envmap.compare import Comparison, Label, compare, needs_decomposition
from envmap.environment_maps import (
    AngularMap,
    CubeMap,
    DualFisheyeMap,
    EnvironmentMap,
    FisheyeMap,
    LatLongMap,
    PrefilteredMap,
    SphereMap,
    alpha_for_level,
    cube_dir,
    cube_face_uv,
    latlong_dir,
    latlong_uv,
    level_for_alpha,
    load_envmap,
    spheremap_dir,
    spheremap_uv,
)
from envmap.imageio import auto_exposure, imread, imread_channels, imwrite, read_aovs, tonemap
from envmap.irradiance import sh_eval_irradiance, sh_irradiance, sh_irradiance_cube
from envmap.mitsuba_export import MitsubaExportWarning, export_mitsuba, to_mitsuba
from envmap.optics import IOR, fresnel, reflect, refract, schlick
from envmap.prefiltered_io import load_prefiltered
from envmap.probe import Probe, capture
from envmap.proxy_fit import ProxyFit, ProxyOpeningWarning, fit_box_proxy
from envmap.render import RenderOptions, RenderResult, render
from envmap.scene import (
    Camera,
    Diffuse,
    Emissive,
    Glass,
    Light,
    Mirror,
    Phong,
    RoughGlass,
    RoughMirror,
    Scene,
)
from envmap.scene_io import load_scene, save_scene
from envmap.split_sum import dfg, dfg_table, dfg_table_axes, save_dfg
from envmap.sweep import Sweep, sweep

maps = environment_maps
"""The former name of :mod:`envmap.environment_maps` (kept so that ``envmap.maps`` works)."""

__all__ = [
    "IOR",
    "AngularMap",
    "Camera",
    "Comparison",
    "CubeMap",
    "Diffuse",
    "DualFisheyeMap",
    "Emissive",
    "EnvironmentMap",
    "EnvmapError",
    "EnvmapFileNotFoundError",
    "EnvmapIOError",
    "FisheyeMap",
    "Glass",
    "InvalidInputError",
    "Label",
    "LatLongMap",
    "Light",
    "Mirror",
    "MitsubaExportWarning",
    "Phong",
    "PrefilteredMap",
    "Probe",
    "ProxyFit",
    "ProxyOpeningWarning",
    "RenderOptions",
    "RenderResult",
    "RoughGlass",
    "RoughMirror",
    "Scene",
    "SphereMap",
    "Sweep",
    "__version__",
    "alpha_for_level",
    "auto_exposure",
    "capture",
    "compare",
    "cube_dir",
    "cube_face_uv",
    "dfg",
    "dfg_table",
    "dfg_table_axes",
    "environment_maps",
    "environments",
    "export_mitsuba",
    "fit_box_proxy",
    "fresnel",
    "geometry",
    "imread",
    "imread_channels",
    "imwrite",
    "latlong_dir",
    "latlong_uv",
    "level_for_alpha",
    "load_envmap",
    "load_prefiltered",
    "load_scene",
    "mapping",
    "maps",
    "names",
    "needs_decomposition",
    "read_aovs",
    "reflect",
    "refract",
    "render",
    "save_dfg",
    "save_scene",
    "schlick",
    "sh_eval_irradiance",
    "sh_irradiance",
    "sh_irradiance_cube",
    "spheremap_dir",
    "spheremap_uv",
    "sweep",
    "to_mitsuba",
    "tonemap",
    "transform",
]
