"""The built-in scenes of the `raypack` command, made through the Python API."""
import numpy as np

from ._raypack import Camera, Scene

# Scratchapixel's background colour, the command's default.
DEFAULT_BACKGROUND = (0.235294, 0.67451, 0.843137)


def default_scene(width=1024, height=768):
    """The command's `--scene default`: five grey spheres (albedo 0.18) and a
    coloured one on a ground sphere, one distant light. Returns a committed
    Scene and its Camera; renders equal `raypack render --scene default`."""
    centers = np.array(
        [
            [0.0, -1000.0, 0.0],  # ground
            [-2.2, 1.0, -0.5],
            [0.0, 1.0, 0.0],  # the coloured one
            [2.2, 1.0, -0.5],
            [-1.1, 0.4, 1.8],
            [1.2, 0.5, 2.0],
        ],
        dtype=np.float32,
    )
    radii = np.array([1000.0, 1.0, 1.0, 1.0, 0.4, 0.5], dtype=np.float32)
    albedo = np.full((6, 3), 0.18, dtype=np.float32)
    albedo[2] = (0.8, 0.25, 0.1)
    scene = Scene()
    scene.add_spheres(centers, radii, albedo)
    scene.add_distant_light((-1.0, -1.5, -1.0), intensity=8.0)
    scene.set_background(DEFAULT_BACKGROUND)
    scene.commit()
    camera = Camera((0.0, 2.2, 7.5), (0.0, 0.8, 0.0), vfov_deg=40.0, width=width, height=height)
    return scene, camera
