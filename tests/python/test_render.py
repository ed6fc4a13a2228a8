"""render(): determinism across threads, the GIL, progress, AOVs and bad input."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import envmap
import numpy as np
import pytest

# The AOVs of the envmap and fixed-function modes.
AOVS = ("depth", "normal", "position", "object_id", "direction", "uv")


@pytest.fixture
def env(rng: np.random.Generator) -> envmap.LatLongMap:
    return envmap.LatLongMap(rng.uniform(0, 1, size=(32, 64, 3)).astype(np.float32))


def _teapot_scene(env: envmap.LatLongMap, level: int = 4) -> envmap.Scene:
    scene = envmap.Scene(env)
    scene.add_teapot(envmap.Mirror(), level=level, transform=np.diag([0.5, 0.5, 0.5, 1.0]))
    scene.add_sphere((1.6, 0.5, 0.0), 0.5, envmap.Glass(ior=envmap.IOR["glass"]))
    texture = np.linspace(0, 1, 8 * 8 * 3, dtype=np.float32).reshape(8, 8, 3)
    scene.add_plane(
        (6.0, 6.0),
        envmap.Phong(color=(0.7, 0.7, 0.7), specular=0.5, shininess=20, texture=texture),
        divisions=4,
        role="environment",
    )
    return scene


def _camera(width: int = 64, height: int = 48) -> envmap.Camera:
    return envmap.Camera.look_at((0.5, 2.0, 4.5), (0.3, 0.6, 0.0), (0, 1, 0), 45.0, width, height)


@pytest.mark.parametrize("mode", ["envmap", "fixed-function"])
def test_threads_one_and_two_are_bit_identical(env: envmap.LatLongMap, mode: str) -> None:
    scene = _teapot_scene(env)
    kwargs = {"mode": mode, "filter": "trilinear", "spp": 4, "aovs": AOVS}
    one = envmap.render(scene, _camera(), threads=1, **kwargs)
    two = envmap.render(scene, _camera(), threads=2, **kwargs)
    assert np.array_equal(one.image, two.image)
    for name in one.aovs:
        assert np.array_equal(one[name], two[name], equal_nan=True), name
    # Not trivially equal: the scene is varied.
    assert one.image.std() > 0.05


def test_aov_shapes_and_miss_values(env: envmap.LatLongMap) -> None:
    scene = _teapot_scene(env)
    result = envmap.render(scene, _camera(40, 30), aovs=AOVS)
    assert isinstance(result, envmap.RenderResult)
    shapes = {name: a.shape for name, a in result.aovs.items()}
    assert shapes == {
        "depth": (30, 40),
        "normal": (30, 40, 3),
        "position": (30, 40, 3),
        "object_id": (30, 40),
        "direction": (30, 40, 3),
        "uv": (30, 40, 2),
    }
    assert all(a.dtype == np.float32 for a in result.aovs.values())
    ids = result["object_id"]
    assert set(np.unique(ids)) <= {-1.0, 0.0, 1.0, 2.0} and {0.0, 2.0} <= set(np.unique(ids))
    miss = ids == -1
    assert miss.any()
    assert np.isinf(result["depth"][miss]).all() and np.isfinite(result["depth"][~miss]).all()
    # Hit positions lie at depth along the unit primary ray from the eye.
    eye = np.array(_camera().eye)
    dist = np.linalg.norm(result["position"] - eye, axis=-1)
    assert np.allclose(dist[~miss], result["depth"][~miss], rtol=1e-5, atol=1e-5)
    # Normals are unit and face the viewer.
    n = result["normal"][~miss]
    assert np.allclose(np.linalg.norm(n, axis=-1), 1, atol=1e-5)
    to_eye = eye - result["position"][~miss]
    assert (np.sum(n * to_eye, axis=-1) > -1e-4).mean() > 0.99
    # On a miss the looked-up direction is the primary one: unit, and the image is the map there.
    assert np.allclose(np.linalg.norm(result["direction"][miss], axis=-1), 1, atol=1e-5)
    looked_up = env.sample(result["direction"][miss], filter="bilinear")
    assert np.allclose(result.image[miss], looked_up, atol=1e-5)


def test_render_releases_the_gil_and_reports_progress(env: envmap.LatLongMap) -> None:
    scene = _teapot_scene(env, level=6)
    ticks = [0]
    stop = threading.Event()

    def count() -> None:
        while not stop.is_set():
            ticks[0] += 1

    fractions: list[float] = []
    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = ticks[0]
        envmap.render(scene, _camera(160, 120), spp=48, threads=1, progress=fractions.append)
        during = ticks[0] - before
    finally:
        stop.set()
        worker.join()
    # With the GIL held for the whole render the counter could not move (the render's own
    # 50 ms polls aside); released, a pure-Python loop counts hundreds of thousands a second.
    assert during > 10_000, during
    assert len(fractions) >= 2 and fractions[0] < 1.0, fractions  # one poll mid-render at least
    assert all(0 <= f <= 1 for f in fractions) and fractions == sorted(fractions), fractions
    assert fractions[-1] == 1.0


def test_progress_exception_cancels_the_render(env: envmap.LatLongMap) -> None:
    scene = _teapot_scene(env, level=6)

    def stop(fraction: float) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        envmap.render(scene, _camera(160, 120), spp=48, threads=1, progress=stop)


def test_spp_averages_the_stratified_samples(env: envmap.LatLongMap) -> None:
    # An Emissive half-plane edge: with 16 samples, edge pixels take intermediate values.
    scene = envmap.Scene(env)
    scene.add_box((-10, -10, -1), (0.013, 10, 0), envmap.Emissive(1.0))
    camera = envmap.Camera.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0), 30.0, 33, 9)
    black_env = envmap.LatLongMap(np.zeros((4, 8, 3), np.float32))
    scene.environment = black_env
    one = envmap.render(scene, camera, spp=1).image
    many = envmap.render(scene, camera, spp=16).image
    assert set(np.unique(one)) <= {0.0, 1.0}
    partial = np.unique(many[..., 0][(many[..., 0] > 0) & (many[..., 0] < 1)])
    assert partial.size >= 1 and np.all(np.isin(np.round(partial * 16, 4), np.arange(1, 16))), (
        partial
    )


def test_bad_input_is_a_clear_error(env: envmap.LatLongMap) -> None:
    err = envmap.InvalidInputError
    with pytest.raises(err, match="fov_y"):
        envmap.Camera.look_at((0, 0, 1), (0, 0, 0), (0, 1, 0), 180.0, 8, 8)
    with pytest.raises(err, match="width"):
        envmap.Camera.look_at((0, 0, 1), (0, 0, 0), (0, 1, 0), 45.0, 0, 8)
    with pytest.raises(err, match="up"):
        envmap.Camera.look_at((0, 0, 1), (0, 0, 0), (0, 0, 2), 45.0, 8, 8)
    with pytest.raises(err, match="eye"):
        envmap.Camera.look_at((0, np.nan, 1), (0, 0, 0), (0, 1, 0), 45.0, 8, 8)
    with pytest.raises(err, match="ior"):
        envmap.Glass(ior=0.0)
    with pytest.raises(err, match="ior"):
        envmap.Glass(ior=float("nan"))
    with pytest.raises(err, match='texenv "add"'):
        envmap.Phong(texenv="add")
    with pytest.raises(err, match='"reflection"'):
        envmap.Phong(texgen="cube")
    with pytest.raises(err, match="shape"):
        envmap.Phong(texture=np.zeros(5, np.float32))
    scene = envmap.Scene(env)
    with pytest.raises(err, match="no objects"):
        envmap.render(scene, _camera())
    with pytest.raises(err, match="radius"):
        scene.add_sphere((0, 0, 0), -1.0, envmap.Mirror())
    with pytest.raises(err, match='role "wall"'):
        scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror(), role="wall")
    with pytest.raises(err, match="4x4"):
        scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror(), transform=np.eye(3))
    with pytest.raises(err, match="similarity"):
        scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror(), transform=np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(err, match="material"):
        scene.add_sphere((0, 0, 0), 1.0, "mirror")
    with pytest.raises(err, match="index 7"):
        scene.add_mesh(np.zeros((3, 3)), [[0, 1, 7]], envmap.Mirror())
    with pytest.raises(err, match="environment"):
        envmap.Scene(42)  # (an H x W x 3 array is a lat-long map: test_environment_transform.py)
    with pytest.raises(err, match="environment"):
        envmap.Scene(np.zeros((4, 8)))
    assert len(scene) == 0
    scene.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    with pytest.raises(err, match=r'render mode "ray-trace".*"envmap", "fixed-function"'):
        envmap.render(scene, _camera(), mode="ray-trace")
    with pytest.raises(err, match="trilinear"):
        envmap.render(scene, _camera(), filter="box")
    with pytest.raises(err, match='AOV "albedo"'):
        envmap.render(scene, _camera(), aovs=["albedo"])
    with pytest.raises(err, match="spp"):
        envmap.render(scene, _camera(), spp=0)
    with pytest.raises(err, match="spp"):
        envmap.render(scene, _camera(), spp=2.5)
    with pytest.raises(err, match="threads"):
        envmap.render(scene, _camera(), threads=-1)


_CTRL_C_SCRIPT = """
import signal, sys, numpy as np, envmap
# A shell that runs commands in the background starts them with SIGINT ignored, and children
# inherit that: take Python's own handler back so SIGINT raises KeyboardInterrupt here.
signal.signal(signal.SIGINT, signal.default_int_handler)
scene = envmap.Scene(envmap.LatLongMap(np.ones((8, 16, 3), np.float32)))
scene.add_teapot(envmap.Mirror(), level=6)
camera = envmap.Camera.look_at((0, 2, 6), (0, 1, 0), (0, 1, 0), 40.0, 2048, 2048)
print("rendering", flush=True)
try:
    envmap.render(scene, camera, spp=256, threads=1)  # minutes if not interrupted
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""


def test_ctrl_c_stops_a_render_within_a_second() -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", _CTRL_C_SCRIPT],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=os.environ.copy(),
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "rendering", (
            proc.stderr.read() if proc.stderr else ""
        )
        time.sleep(0.3)  # well inside the render
        start = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
        elapsed = time.monotonic() - start
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()  # reaps the child and closes its pipes, whatever happened above
    assert proc.returncode == 3 and "interrupted" in out, (proc.returncode, out, err)
    # A tile of 256 pixels x 256 samples is the longest uninterruptible piece (~0.1 s here);
    # the poll is every 50 ms. One second is the promise; allow slack for a loaded machine.
    print(f"stopped {elapsed:.3f} s after SIGINT")
    assert elapsed < 1.5, f"took {elapsed:.2f} s to stop"


@pytest.mark.parametrize("mode", ["envmap", "fixed-function"])
def test_environment_geometry_is_seen_but_never_occludes_lookups(
    env: envmap.LatLongMap, mode: str
) -> None:
    # A wall behind the camera fills the mirror sphere's reflection; neither mode traces
    # secondary rays, so the sphere still reflects the map at infinity, exactly as without it.
    camera = envmap.Camera.look_at((0, 0, 3), (0, 0, 0), (0, 1, 0), 40.0, 48, 48)
    alone = envmap.Scene(env)
    alone.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    walled = envmap.Scene(env)
    walled.add_sphere((0, 0, 0), 1.0, envmap.Mirror())
    walled.add_box((-5, -5, 4), (5, 5, 5), envmap.Emissive((1.0, 0.0, 0.0)), role="environment")
    walled.add_box((1.6, -5, -5), (2.0, 5, 5), envmap.Emissive((0.0, 1.0, 0.0)), role="environment")
    a = envmap.render(alone, camera, mode=mode, aovs=["object_id"])
    b = envmap.render(walled, camera, mode=mode, aovs=["object_id"])
    sphere = a["object_id"] == 0
    assert np.array_equal(sphere, b["object_id"] == 0) and sphere.mean() > 0.2
    assert np.array_equal(a.image[sphere], b.image[sphere])
    # The side wall is in view and shaded as what it is.
    wall = b["object_id"] == 2
    assert wall.any() and np.all(b.image[wall] == (0.0, 1.0, 0.0))


def test_a_scene_cannot_change_under_a_running_render(env: envmap.LatLongMap) -> None:
    scene = _teapot_scene(env, level=6)
    running, release = threading.Event(), threading.Event()
    errors: list[BaseException] = []

    def progress(fraction: float) -> None:
        running.set()
        if release.is_set():
            raise RuntimeError("done")

    def run() -> None:
        try:
            envmap.render(scene, _camera(400, 300), spp=64, threads=1, progress=progress)
        except RuntimeError as error:
            errors.append(error)

    worker = threading.Thread(target=run)
    worker.start()
    try:
        assert running.wait(timeout=30)
        with pytest.raises(envmap.EnvmapError, match="being rendered"):
            scene.add_sphere((3, 0, 0), 1.0, envmap.Mirror())
        with pytest.raises(envmap.EnvmapError, match="being rendered"):
            scene.light = envmap.Light()
    finally:
        release.set()
        worker.join()
    assert len(scene) == 3 and [str(e) for e in errors] == ["done"]
    scene.add_sphere((3, 0, 0), 1.0, envmap.Mirror())  # free again afterwards


def test_options_class_and_keywords_agree(env: envmap.LatLongMap) -> None:
    scene = _teapot_scene(env, level=2)
    options = envmap.RenderOptions(mode="raytrace", spp=2, aovs=["depth"], threads=1)
    assert (options.mode, options.spp, options.aovs, options.threads) == (
        "raytrace",
        2,
        ["depth"],
        1,
    )
    by_class = envmap.render(scene, _camera(24, 16), options)
    by_keywords = envmap.render(
        scene, _camera(24, 16), mode="raytrace", spp=2, aovs="depth", threads=1
    )
    assert np.array_equal(by_class.image, by_keywords.image)
    assert np.array_equal(by_class["depth"], by_keywords["depth"])
    # Keywords override the options' fields; the options object is not changed.
    over = envmap.render(scene, _camera(24, 16), options, mode="envmap", aovs=())
    assert over.aovs == {} and options.mode == "raytrace"
    with pytest.raises(envmap.InvalidInputError, match=r"spp: expected an integer, got 2\.5"):
        options.spp = 2.5  # type: ignore[assignment]
    with pytest.raises(
        envmap.InvalidInputError, match=r"options: expected an envmap\.RenderOptions"
    ):
        envmap.render(scene, _camera(), ["envmap"])  # type: ignore[arg-type]
    # A mapping of the fields (a scene file's options) is taken as those keywords.
    as_mapping = envmap.render(scene, _camera(), {"mode": "raytrace", "spp": 2}, aovs=["depth"])
    as_keywords = envmap.render(scene, _camera(), mode="raytrace", spp=2, aovs=["depth"])
    assert np.array_equal(as_mapping.image, as_keywords.image)
    assert np.array_equal(as_mapping["depth"], as_keywords["depth"])
    with pytest.raises(TypeError, match="unexpected keyword argument 'samples'"):
        envmap.render(scene, _camera(), samples=4)
    assert "raytrace" in repr(options) and "depth" in repr(options)


def test_render_result_is_its_image_to_numpy(env: envmap.LatLongMap) -> None:
    result = envmap.render(_teapot_scene(env, level=2), _camera(24, 16), aovs=["normal"])
    assert isinstance(result, envmap.RenderResult)
    assert np.asarray(result) is result.image
    assert np.asarray(result, dtype=np.float64).dtype == np.float64
    assert repr(result).startswith("RenderResult(image=24x16x3, range=[")
    assert repr(result).endswith("], aovs=['normal'])")
    assert envmap.render(_teapot_scene(env, level=2), _camera(8, 8)).aovs == {}
