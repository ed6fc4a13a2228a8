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
    __path__.insert(0, _os.environ["ENVMAP_DEV_BUILD"])  # noqa: F821 - package __path__

from envmap import _core  # noqa: E402

__version__: str = _core.__version__

__all__ = [
    "EnvmapError",
    "EnvmapFileNotFoundError",
    "EnvmapIOError",
    "InvalidInputError",
    "__version__",
]
