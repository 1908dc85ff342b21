"""Bad arguments and misuse as Python exceptions; nothing crashes the interpreter."""
import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import raypack
from conftest import make_scene, random_rays, random_spheres


@pytest.fixture(scope="module")
def scene():
    return make_scene(*random_spheres(8, seed=3))


def rays(m=5):
    return random_rays(m, seed=4)


def test_shape_errors_name_the_argument_and_the_shape(scene):
    o, d = rays()
    cases = [
        (lambda: scene.intersect(np.zeros((5, 2), np.float32), d), "origins: expected shape (M, 3), got (5, 2)"),
        (lambda: scene.intersect(o, np.zeros(15, np.float32)), "directions: expected shape (M, 3), got (15,)"),
        (lambda: scene.intersect(o, d[:4]), "directions: expected shape (5, 3) like origins, got (4, 3)"),
        (lambda: scene.intersect(o, d, np.zeros(4)), "tnear: expected a number or shape (5,), got (4,)"),
        (lambda: scene.occluded(o, d, None, np.zeros((5, 1))), "tfar: expected a number or shape (5,), got (5, 1)"),
        (lambda: scene.intersect(np.float32(1.0), d), "origins: expected shape (M, 3), got ()"),
        (lambda: scene.intersect(o.astype(np.complex64), d), "origins: expected real numbers, got dtype complex64"),
        (lambda: scene.intersect(o, d, isa="sse"), "isa: expected 'auto', 'scalar', 'avx2' or 'avx512', got 'sse'"),
        (lambda: scene.intersect(o, d, method="fast"), "method: expected 'stable', 'naive', 'geometric' or 'precise'"),
        (lambda: scene.intersect(o, d, accel="kd"), "accel: expected 'auto', 'brute' or 'bvh', got 'kd'"),
        (lambda: scene.intersect(o, d, threads=-1), "threads: expected 0 (every core)"),
        (lambda: raypack.Scene().add_spheres(np.zeros((3, 3)), np.ones(2)), "radii: expected shape (3,), got (2,)"),
        (lambda: raypack.Scene().add_spheres(np.zeros((3, 3)), np.ones(3), np.ones((3, 2))),
         "albedo: expected None, shape (3,) or (3, 3), got (3, 2)"),
        (lambda: raypack.Scene().add_spheres(np.zeros(3), np.ones(1)), "centers: expected shape (N, 3), got (3,)"),
        (lambda: raypack.Scene().add_distant_light((0, -1)), "direction: expected 3 numbers, got shape (2,)"),
        (lambda: raypack.Camera((0, 0, 0), (0, 0, -1), width=0), "width: expected an integer in [1, 4294967295], got 0"),
        (lambda: scene.render(raypack.Camera((0, 0, 5), (0, 0, 0)), shading="phong"),
         "shading: expected 'lambert' or 'facing', got 'phong'"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value).startswith(message), str(e.value)


def test_library_argument_errors_carry_its_message():
    s = raypack.Scene()
    with pytest.raises(ValueError, match=r"sphere 3: radius is -1 \(must be in \[1e-18, 1e18\]\)"):
        s.add_spheres(np.zeros((4, 3)), np.array([1, 1, 1, -1]))
    with pytest.raises(ValueError, match=r"sphere 1: cy is nan"):
        s.add_spheres(np.array([[0, 0, 0], [0, np.nan, 0]]), np.ones(2))
    assert s.sphere_count == 0, "a failed call adds nothing"
    with pytest.raises(ValueError, match="direction"):
        s.add_distant_light((0, 0, 0))
    with pytest.raises(ValueError, match="vfov"):
        s.commit()
        s.render(raypack.Camera((0, 0, 5), (0, 0, 0), vfov_deg=180.0))


def test_bad_rays_name_the_argument_and_the_ray_in_the_whole_stream(scene):
    # Past the first chunk (4096 rays), so the index is the caller's, not the chunk's.
    o, d = random_rays(10000, seed=5)
    for threads in (1, 2, 0):
        bad = o.copy()
        bad[5000, 1] = np.nan
        bad[9000, 0] = np.inf  # a later bad ray is not the one reported
        with pytest.raises(ValueError, match=r"^intersect: origins\[5000, 1\] is nan \(must be finite\)$"):
            scene.intersect(bad, d, threads=threads)
        zero = d.copy()
        zero[4200] = 0.0
        with pytest.raises(ValueError, match=r"^occluded: directions\[4200\] has length 0"):
            scene.occluded(o, zero, threads=threads)
        inf = d.copy()
        inf[7, 2] = -np.inf
        with pytest.raises(ValueError, match=r"directions\[7, 2\] is -inf"):
            scene.intersect(o, inf, threads=threads)
        tnear = np.zeros(10000, np.float32)
        tnear[8191] = np.nan
        with pytest.raises(ValueError, match=r"tnear\[8191\] is nan"):
            scene.intersect(o, d, tnear, threads=threads)
    with pytest.raises(ValueError, match="tfar: is nan"):
        scene.intersect(o, d, None, float("nan"))


def test_infinite_ranges_are_fine(scene):
    o, d = rays(100)
    assert np.array_equal(scene.intersect(o, d, -np.inf, np.inf)["t"], scene.intersect(o, d)["t"])
    assert np.all(scene.intersect(o, d, np.inf)["sphere"] == -1)


def test_not_committed_and_changed_after_commit_are_runtime_errors():
    o, d = rays()
    s = raypack.Scene()
    s.add_spheres(np.zeros((1, 3)), np.ones(1))
    for call in (lambda: s.intersect(o, d), lambda: s.occluded(o, d),
                 lambda: s.intersect(o[:0], d[:0]),
                 lambda: s.render(raypack.Camera((0, 0, 5), (0, 0, 0), width=8, height=8))):
        with pytest.raises(RuntimeError, match="not committed"):
            call()
    s.commit()
    for call in (lambda: s.add_spheres(np.zeros((1, 3)), np.ones(1)), lambda: s.add_distant_light((0, -1, 0)),
                 lambda: s.set_background((0, 0, 0)), lambda: s.commit()):
        with pytest.raises(raypack.NotCommittedError, match="committed"):
            call()
    assert issubclass(raypack.NotCommittedError, RuntimeError)


def test_a_released_scene_raises_and_does_not_crash():
    o, d = rays()
    with make_scene(*random_spheres(8, seed=3)) as s:
        s.intersect(o, d)
    assert s.released and "released" in repr(s)
    for call in (lambda: s.intersect(o, d), lambda: s.occluded(o, d), lambda: s.commit(),
                 lambda: s.add_spheres(np.zeros((1, 3)), np.ones(1)),
                 lambda: s.render(raypack.Camera((0, 0, 5), (0, 0, 0), width=8, height=8))):
        with pytest.raises(RuntimeError, match="released"):
            call()
    s.release()  # twice is fine
    assert s.sphere_count == 0 and not s.committed


def test_isa_queries():
    assert raypack.best_isa() in ("scalar", "avx2", "avx512")
    assert raypack.isa_supported("scalar") and raypack.isa_supported("auto")
    assert raypack.isa_supported(raypack.best_isa())
    with pytest.raises(ValueError, match="isa: expected"):
        raypack.isa_supported("neon")


def run_python(code, *prefix):
    env = dict(os.environ)
    env.pop("RAYPACK_ISA", None)
    return subprocess.run([*prefix, sys.executable, "-c", textwrap.dedent(code)], env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.skipif(shutil.which("qemu-x86_64") is None, reason="needs qemu-user")
def test_an_isa_the_cpu_lacks_is_a_runtime_error():
    # Under an emulated Haswell (AVX2, no AVX-512) asking for AVX-512 is UnsupportedIsaError.
    code = """
        import numpy as np, raypack
        assert raypack.best_isa() == "avx2", raypack.best_isa()
        assert not raypack.isa_supported("avx512")
        s = raypack.Scene(); s.add_spheres(np.zeros((1, 3)), np.ones(1)); s.commit()
        o = np.array([[0, 0, 5]], np.float32); d = np.array([[0, 0, -1]], np.float32)
        assert s.intersect(o, d, isa="avx2")["sphere"][0] == 0
        for call in (lambda: s.intersect(o, d, isa="avx512"),
                     lambda: s.render(raypack.Camera((0, 0, 5), (0, 0, 0), width=4, height=4), isa="avx512")):
            try:
                call()
            except raypack.UnsupportedIsaError as e:
                assert isinstance(e, RuntimeError) and "avx512" in str(e), str(e)
            else:
                raise AssertionError("no error")
        print("ok")
    """
    result = run_python(code, shutil.which("qemu-x86_64"), "-cpu", "Haswell")
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr[-2000:]


def test_out_of_memory_is_a_memory_error():
    # Under an address-space limit a little above what the process maps, a
    # big scene's commit runs out of memory; the scene is then still usable.
    code = """
        import resource, numpy as np, raypack
        n = 2_000_000
        rng = np.random.default_rng(1)
        s = raypack.Scene()
        s.add_spheres(rng.uniform(-100, 100, (n, 3)).astype(np.float32), np.full(n, 0.1, np.float32))
        spans = [line.split()[0].split("-") for line in open("/proc/self/maps")]
        mapped = sum(int(hi, 16) - int(lo, 16) for lo, hi in spans)
        resource.setrlimit(resource.RLIMIT_AS, (mapped + (16 << 20), resource.RLIM_INFINITY))
        try:
            s.commit(threads=1)
        except MemoryError as e:
            print("MemoryError:", e)
        else:
            print("committed")
        resource.setrlimit(resource.RLIMIT_AS, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
    """
    result = run_python(code)
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.startswith("MemoryError: commit: out of memory"), result.stdout + result.stderr[-2000:]
