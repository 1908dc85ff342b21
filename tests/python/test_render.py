"""Scene.render: the C API's images bit for bit, on every path and thread count."""
import ctypes
import os
import subprocess

import numpy as np
import pytest

import raypack
from conftest import isa_params, make_scene, random_spheres


def c_library():
    """The libraypack.so the module is linked against (the build tree's), or None."""
    import raypack._raypack  # noqa: F401  (loads the library)

    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            if "libraypack.so" in os.path.basename(path):
                return ctypes.CDLL(path)
    return None


class RPcamera(ctypes.Structure):
    _fields_ = [("pos", ctypes.c_float * 3), ("look_at", ctypes.c_float * 3), ("up", ctypes.c_float * 3),
                ("vfov_deg", ctypes.c_float), ("width", ctypes.c_uint32), ("height", ctypes.c_uint32)]


ISA_CODES = {"auto": 0, "scalar": 1, "avx2": 2, "avx512": 3}
METHOD_CODES = {"stable": 0, "naive": 1, "geometric": 2, "precise": 3}


def c_render(lib, centers, radii, albedo, lights, background, camera, isa, method, shadows, threads):
    """The same scene and image through the C API (raypack.h), with ctypes."""
    fp = ctypes.POINTER(ctypes.c_float)
    lib.rp_scene_new.restype = ctypes.c_void_p
    scene = ctypes.c_void_p(lib.rp_scene_new())
    try:
        cols = [np.ascontiguousarray(centers[:, k], np.float32) for k in range(3)]
        r = np.ascontiguousarray(radii, np.float32)
        alb = [np.ascontiguousarray(albedo[:, k], np.float32) for k in range(3)]
        ptr = lambda a: a.ctypes.data_as(fp)  # noqa: E731
        assert lib.rp_scene_add_spheres(scene, ctypes.c_size_t(len(r)), *map(ptr, cols), ptr(r), *map(ptr, alb)) == 0
        for direction, color, intensity in lights:
            args = [ctypes.c_float(v) for v in (*direction, *color, intensity)]
            assert lib.rp_scene_add_distant_light(scene, *args) == 0
        assert lib.rp_scene_set_background(scene, *[ctypes.c_float(v) for v in background]) == 0
        assert lib.rp_scene_commit(scene) == 0
        cam = RPcamera((ctypes.c_float * 3)(*camera.pos), (ctypes.c_float * 3)(*camera.look_at),
                       (ctypes.c_float * 3)(*camera.up), camera.vfov_deg, camera.width, camera.height)
        image = np.empty((camera.height, camera.width, 3), np.float32)
        status = lib.rp_render(scene, ctypes.byref(cam), ISA_CODES[isa], METHOD_CODES[method], int(shadows),
                               threads, ptr(image))
        assert status == 0, lib.rp_last_error()
        return image
    finally:
        lib.rp_scene_release(scene)


LIGHTS = (((-1.0, -1.5, -1.0), (1.0, 0.9, 0.8), 6.0), ((1.0, -0.5, 0.2), (0.2, 0.3, 1.0), 2.0))
BACKGROUND = (0.2, 0.3, 0.4)


@pytest.fixture(scope="module")
def lib():
    library = c_library()
    if library is None:
        pytest.skip("the module is linked statically (an installed package); the build tree's links libraypack.so")
    return library


@pytest.mark.parametrize("isa", isa_params())
@pytest.mark.parametrize("method", ["stable", "naive", "precise"])
@pytest.mark.parametrize("spheres", [40, 2000])
def test_render_equals_the_c_api_bit_for_bit(lib, isa, method, spheres):
    centers, radii, albedo = random_spheres(spheres, seed=31)
    radii = radii * np.float32(0.4 if spheres > 100 else 1.0)
    scene = make_scene(centers, radii, albedo, LIGHTS)
    camera = raypack.Camera((0.5, 1.0, 7.0), (0.0, 0.0, 0.0), vfov_deg=45.0, width=141, height=67)
    for shadows in (True, False):
        image = scene.render(camera, isa=isa, method=method, shadows=shadows, threads=1)
        assert image.shape == (67, 141, 3) and image.dtype == np.float32
        expected = c_render(lib, centers, radii, albedo, LIGHTS, (0.2, 0.3, 0.4), camera, isa, method, shadows, 1)
        assert np.array_equal(image.view(np.uint32), expected.view(np.uint32))


def test_renders_are_the_same_for_any_thread_count_and_path():
    scene, camera = raypack.default_scene(160, 120)
    one = scene.render(camera, threads=1, isa="scalar")
    for isa in ("scalar", "avx2", "avx512"):
        if not raypack.isa_supported(isa):
            continue
        for threads in (1, 2, 3, 0):
            for accel in ("brute", "bvh"):
                image = scene.render(camera, isa=isa, threads=threads, accel=accel)
                assert np.array_equal(image.view(np.uint32), one.view(np.uint32)), (isa, threads, accel)
    facing = scene.render(camera, shading="facing")
    assert facing.min() >= 0.0 and not np.array_equal(facing, one)


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), "<f4" if scale < 0 else ">f4").reshape(height, width, 3)
    return data[::-1]  # PFM rows go bottom to top


@pytest.mark.skipif("RAYPACK_CLI" not in os.environ, reason="RAYPACK_CLI (the raypack command) not set")
def test_default_scene_equals_the_command(tmp_path):
    out = tmp_path / "default.pfm"
    subprocess.run([os.environ["RAYPACK_CLI"], "render", "--scene", "default", "--width", "200", "--height", "150",
                    "-o", str(out)], check=True, capture_output=True)
    scene, camera = raypack.default_scene(200, 150)
    image = scene.render(camera)
    assert np.array_equal(image.view(np.uint32), read_pfm(out).view(np.uint32))


def test_write_png_encodes_srgb(tmp_path):
    import zlib

    image = np.linspace(0.0, 1.2, 4 * 5 * 3, dtype=np.float32).reshape(4, 5, 3)
    image[0, 0, 0] = np.nan
    raypack.write_png(tmp_path / "ramp.png", image)
    data = (tmp_path / "ramp.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    idat = data.index(b"IDAT")
    length = int.from_bytes(data[idat - 4:idat], "big")
    rows = np.frombuffer(zlib.decompress(data[idat + 4:idat + 4 + length]), np.uint8).reshape(4, 1 + 15)
    pixels = rows[:, 1:].reshape(4, 5, 3)
    # The sRGB curve in double, rounded half up, from the clamped linear value.
    v = np.clip(np.nan_to_num(image.astype(np.float64)), 0.0, 1.0)
    srgb = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
    assert np.abs(pixels.astype(int) - np.floor(srgb * 255 + 0.5)).max() <= 1
    assert pixels[0, 0, 0] == 0 and pixels[-1, -1, -1] == 255
