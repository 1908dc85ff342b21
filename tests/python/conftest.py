"""Shared scenes and rays for the Python tests (deterministic generators)."""
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))

import raypack  # noqa: E402

ISAS = ["scalar", "avx2", "avx512"]


def isa_params():
    """One pytest parameter per path; a path the CPU lacks is skipped, not passed."""
    return [
        pytest.param(isa, marks=pytest.mark.skipif(not raypack.isa_supported(isa), reason=f"CPU lacks {isa}"))
        for isa in ISAS
    ]


def random_spheres(count, seed):
    rng = np.random.default_rng(seed)
    centers = rng.uniform(-2.0, 2.0, size=(count, 3)).astype(np.float32)
    radii = rng.uniform(0.05, 0.4, size=count).astype(np.float32)
    albedo = rng.uniform(0.05, 0.9, size=(count, 3)).astype(np.float32)
    return centers, radii, albedo


def make_scene(centers, radii, albedo=None, lights=(((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0), 6.0),)):
    scene = raypack.Scene()
    scene.add_spheres(centers, radii, albedo)
    for direction, color, intensity in lights:
        scene.add_distant_light(direction, color, intensity)
    scene.set_background((0.2, 0.3, 0.4))
    scene.commit()
    return scene


def random_rays(count, seed, shared_origin=None):
    """Rays from outside and inside the spheres' box, aimed around it."""
    rng = np.random.default_rng(seed)
    if shared_origin is None:
        origins = rng.uniform(-4.0, 4.0, size=(count, 3)).astype(np.float32)
    else:
        origins = np.tile(np.asarray(shared_origin, np.float32), (count, 1))
    targets = rng.uniform(-2.0, 2.0, size=(count, 3)).astype(np.float32)
    directions = (targets - origins) * rng.uniform(0.3, 3.0, size=(count, 1)).astype(np.float32)
    directions[np.all(directions == 0, axis=1)] = (0.0, 0.0, 1.0)
    return origins, directions.astype(np.float32)


@pytest.fixture(scope="session")
def spheres64():
    return random_spheres(64, seed=7)


@pytest.fixture(scope="session")
def scene64(spheres64):
    return make_scene(*spheres64)
