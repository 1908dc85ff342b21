"""Scene.intersect and Scene.occluded against the float64 reference, and the
layouts, dtypes and ranges the arguments may come in."""
import numpy as np
import pytest

import raypack
from conftest import isa_params, make_scene, random_rays, random_spheres
from reference import length_scale, nearest_hits

# t within this many float32 ulps (2^-24) of the ray's length scale, times
# 1 + the hit's condition (r / sqrt(disc / a), large near a tangent).
T_ULPS = 8
NORMAL_TOLERANCE = 1e-4


def check_against_reference(hits, centers, radii, origins, directions, tnear=0.0, tfar=np.inf):
    t_ref, sphere_ref, normal_ref, ambiguous, condition = nearest_hits(centers, radii, origins, directions, tnear, tfar)
    assert ambiguous.mean() < 0.01, "the scene should leave few rays to judgement"
    judged = ~ambiguous
    assert np.array_equal(hits["sphere"][judged], sphere_ref[judged])
    hit = judged & (sphere_ref >= 0)
    miss = judged & (sphere_ref < 0)
    assert hit.sum() > 0.2 * len(origins) and miss.sum() > 0.05 * len(origins), "the rays should hit and miss"
    scale = length_scale(centers, radii, origins, directions, sphere_ref)
    t_error = np.abs(hits["t"][hit].astype(np.float64) - t_ref[hit]) / (scale[hit] * (1.0 + condition[hit]))
    assert t_error.max() <= T_ULPS * 2.0**-24, f"worst t error {t_error.max() / 2.0**-24:.1f} ulps"
    assert np.all(np.isposinf(hits["t"][miss]))
    assert np.all(np.isnan(hits["normal"][miss]))
    assert np.abs(hits["normal"][hit] - normal_ref[hit]).max() <= NORMAL_TOLERANCE
    # Every result, judged or not, is a consistent record.
    h = hits["sphere"] >= 0
    assert np.all(np.isfinite(hits["t"][h])) and np.all(np.isposinf(hits["t"][~h]))
    assert np.allclose(np.linalg.norm(hits["normal"][h], axis=1), 1.0, atol=1e-5)


@pytest.mark.parametrize("isa", isa_params())
@pytest.mark.parametrize("accel", ["brute", "bvh"])
def test_intersect_matches_reference(scene64, spheres64, isa, accel):
    centers, radii, _ = spheres64
    origins, directions = random_rays(20000, seed=11)
    hits = scene64.intersect(origins, directions, isa=isa, accel=accel)
    assert hits["t"].dtype == np.float32 and hits["t"].shape == (20000,)
    assert hits["sphere"].dtype == np.int32 and hits["sphere"].shape == (20000,)
    assert hits["normal"].dtype == np.float32 and hits["normal"].shape == (20000, 3)
    check_against_reference(hits, centers, radii, origins, directions)


@pytest.mark.parametrize("isa", isa_params())
def test_rays_from_one_point_match_reference(scene64, spheres64, isa):
    # One shared origin takes the library's camera-ray path for streams.
    centers, radii, _ = spheres64
    origins, directions = random_rays(20000, seed=12, shared_origin=(0.3, 3.5, 6.0))
    check_against_reference(scene64.intersect(origins, directions, isa=isa), centers, radii, origins, directions)


@pytest.mark.parametrize("isa", isa_params())
def test_t_ranges_scalar_and_per_ray(scene64, spheres64, isa):
    centers, radii, _ = spheres64
    origins, directions = random_rays(20000, seed=13)
    rng = np.random.default_rng(5)
    tnear = rng.uniform(0.0, 0.5, 20000).astype(np.float32)
    tfar = (tnear + rng.uniform(0.1, 2.0, 20000)).astype(np.float32)
    hits = scene64.intersect(origins, directions, tnear, tfar, isa=isa)
    check_against_reference(hits, centers, radii, origins, directions, tnear, tfar)
    hits = scene64.intersect(origins, directions, 0.25, 1.5, isa=isa)
    check_against_reference(hits, centers, radii, origins, directions, 0.25, 1.5)


@pytest.mark.parametrize("isa", isa_params())
def test_occluded_agrees_with_reference(scene64, spheres64, isa):
    centers, radii, _ = spheres64
    origins, directions = random_rays(20000, seed=14)
    tfar = np.random.default_rng(6).uniform(0.1, 1.5, 20000).astype(np.float32)
    blocked = scene64.occluded(origins, directions, None, tfar, isa=isa)
    assert blocked.dtype == np.bool_ and blocked.shape == (20000,)
    _, sphere_ref, _, ambiguous, _ = nearest_hits(centers, radii, origins, directions, 0.0, tfar)
    judged = ~ambiguous
    assert np.array_equal(blocked[judged], sphere_ref[judged] >= 0)
    # And it agrees with intersect on every ray.
    assert np.array_equal(blocked, scene64.intersect(origins, directions, None, tfar, isa=isa)["sphere"] >= 0)


def test_every_layout_and_dtype_gives_the_same_bits(scene64):
    origins, directions = random_rays(10000, seed=15)
    expected = scene64.intersect(origins, directions)
    wide = np.zeros((10000, 7), np.float32)
    wide[:, 2:5] = origins
    variants = [
        (np.asfortranarray(origins), np.asfortranarray(directions)),  # SoA columns, read directly
        (np.ascontiguousarray(origins.T).T, np.ascontiguousarray(directions.T).T),  # transposed SoA
        (wide[:, 2:5], directions),  # rows with a stride of 7 floats
        (np.repeat(origins, 2, axis=0)[::2], np.repeat(directions, 2, axis=0)[::2]),  # every other row
        (origins.astype(np.float64), directions.astype(np.float64)),  # converted once
        (origins.tolist(), directions.tolist()),
        (origins.astype(">f4"), directions),  # big-endian floats are converted
    ]
    for o, d in variants:
        hits = scene64.intersect(o, d)
        for key in ("t", "sphere", "normal"):
            assert np.array_equal(hits[key].view(np.uint32), expected[key].view(np.uint32)), key
    tnear = np.zeros(20000, np.float32)[::2]
    assert np.array_equal(scene64.intersect(origins, directions, tnear)["t"], expected["t"])


def test_integer_arrays_are_converted(scene64):
    origins = np.array([[0, 0, 10], [0, 0, 10]])
    directions = np.array([[0, 0, -1], [0, 1, 0]])
    f = scene64.intersect(origins.astype(np.float32), directions.astype(np.float32))
    i = scene64.intersect(origins, directions)
    assert np.array_equal(f["t"], i["t"]) and np.array_equal(f["sphere"], i["sphere"])


def test_empty_stream_and_empty_scene():
    scene = make_scene(*random_spheres(4, seed=1))
    hits = scene.intersect(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32))
    assert hits["t"].shape == (0,) and hits["sphere"].shape == (0,) and hits["normal"].shape == (0, 3)
    assert scene.occluded(np.zeros((0, 3)), np.zeros((0, 3))).shape == (0,)
    empty = raypack.Scene()
    empty.commit()
    origins, directions = random_rays(100, seed=2)
    hits = empty.intersect(origins, directions)
    assert np.all(hits["sphere"] == -1) and np.all(np.isposinf(hits["t"])) and np.all(np.isnan(hits["normal"]))
    assert not empty.occluded(origins, directions).any()
