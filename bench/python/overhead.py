#!/usr/bin/env python3
"""Rays per second through the Python binding against the C++ API, on the
same scene and the same rays (the binding's overhead).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/overhead.py \\
        --baseline build/python/raypack_stream_baseline [--rounds 5] [--json out.json]

For each scene, stream size and thread count, the C++ side
(stream_baseline.cpp: raypack::intersect on SoA arrays, the stream split
into equal parts over std::threads, outputs allocated once) and the Python
side (Scene.intersect on (M, 3) arrays, a new result dict each call) run
interleaved, `rounds` times `repeats` calls each; the table gives medians
of the wall time and of the process's CPU time (all threads), the steadier
measure of the work on a shared machine.
Both sides return t, sphere and normals, and their hits are checked equal.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import raypack


def random_spheres(count, seed):
    """Like `raypack render --scene random-N`: spheres in [-2, 2]^3, radii
    shrinking with the count so the view stays about equally full."""
    rng = np.random.default_rng(seed)
    scale = np.sqrt(64.0 / count)
    centers = rng.uniform(-2.0, 2.0, (count, 3)).astype(np.float32)
    radii = np.minimum(rng.uniform(0.1, 0.4, count) * scale, 0.4).astype(np.float32)
    return centers, radii


def default_spheres():
    centers = np.array([[0, -1000, 0], [-2.2, 1, -0.5], [0, 1, 0], [2.2, 1, -0.5], [-1.1, 0.4, 1.8],
                        [1.2, 0.5, 2.0]], np.float32)
    return centers, np.array([1000, 1, 1, 1, 0.4, 0.5], np.float32)


def rays(count, seed, low, high):
    """Incoherent rays: origins in a box around the scene, aimed at points in it."""
    rng = np.random.default_rng(seed)
    origins = rng.uniform(np.array(low) - 3.0, np.array(high) + 3.0, (count, 3)).astype(np.float32)
    targets = rng.uniform(low, high, (count, 3)).astype(np.float32)
    directions = targets - origins
    directions[np.all(directions == 0, axis=1)] = (0, 0, 1)
    return np.ascontiguousarray(origins), np.ascontiguousarray(directions)


def write_rays_file(path, centers, radii, origins, directions):
    with open(path, "wb") as f:
        f.write(np.array([len(radii), len(origins)], "<u8").tobytes())
        for a in (centers[:, 0], centers[:, 1], centers[:, 2], radii):
            f.write(np.ascontiguousarray(a, "<f4").tobytes())
        for a in (origins, directions):
            for k in range(3):
                f.write(np.ascontiguousarray(a[:, k], "<f4").tobytes())


def cpp_seconds(baseline, path, threads, repeats, hits_path=None):
    cmd = [baseline, path, str(threads), str(repeats)] + ([hits_path] if hits_path else [])
    out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return out["seconds"], out["cpu_seconds"]


def python_seconds(scene, origins, directions, threads, repeats):
    scene.intersect(origins, directions, threads=threads)  # warm up
    wall, cpu = [], []
    for _ in range(repeats):
        start, cpu_start = time.perf_counter(), time.process_time()
        scene.intersect(origins, directions, threads=threads)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - cpu_start)
    return wall, cpu


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--baseline", required=True, help="the raypack_stream_baseline executable")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--sizes", default="100000,1000000")
    p.add_argument("--threads", default=f"1,{os.cpu_count()}")
    p.add_argument("--scenes", default="random-4096,default")
    p.add_argument("--json", help="write the rows here as JSON")
    args = p.parse_args()

    scenes = [("random-4096", *random_spheres(4096, seed=1), (-2, -2, -2), (2, 2, 2)),
              ("default", *default_spheres(), (-3, 0, -1.5), (3, 2, 2.5))]
    scenes = [s for s in scenes if s[0] in args.scenes.split(",")]
    rows = []
    print(f"raypack {raypack.__version__}, {raypack.best_isa()}, {os.cpu_count()} cores; "
          f"medians of {args.rounds} x {args.repeats} calls, C++ and Python interleaved")
    print(f"{'scene':12} {'rays':>8} {'thr':>3} {'layout':8} {'C++ Mrays/s':>12} {'Python Mrays/s':>15} "
          f"{'overhead':>9} {'C++ Mrays/cpu-s':>16} {'Python Mrays/cpu-s':>19} {'CPU overhead':>13}")
    with tempfile.TemporaryDirectory() as tmp:
        for name, centers, radii, low, high in scenes:
            scene = raypack.Scene()
            scene.add_spheres(centers, radii)
            scene.commit()
            for size in map(int, args.sizes.split(",")):
                origins, directions = rays(size, seed=2, low=low, high=high)
                path = os.path.join(tmp, "rays.bin")
                write_rays_file(path, centers, radii, origins, directions)
                layouts = {"C (AoS)": (origins, directions),
                           "F (SoA)": (np.asfortranarray(origins), np.asfortranarray(directions))}
                # The same hits on both sides.
                hits_path = os.path.join(tmp, "hits.bin")
                cpp_seconds(args.baseline, path, 1, 0, hits_path)
                raw = np.fromfile(hits_path, np.uint8)
                mine = scene.intersect(origins, directions)
                assert np.array_equal(raw[:4 * size].view(np.float32).view(np.uint32), mine["t"].view(np.uint32))
                assert np.array_equal(raw[4 * size:].view(np.int32), mine["sphere"])
                for threads in map(int, args.threads.split(",")):
                    cpp, cpp_cpu = [], []
                    py = {k: ([], []) for k in layouts}
                    for _ in range(args.rounds):
                        wall, cpu = cpp_seconds(args.baseline, path, threads, args.repeats)
                        cpp += wall
                        cpp_cpu += cpu
                        for layout, (o, d) in layouts.items():
                            wall, cpu = python_seconds(scene, o, d, threads, args.repeats)
                            py[layout][0].extend(wall)
                            py[layout][1].extend(cpu)
                    c, c_cpu = statistics.median(cpp), statistics.median(cpp_cpu)
                    for layout, (wall, cpu) in py.items():
                        m, m_cpu = statistics.median(wall), statistics.median(cpu)
                        row = {"scene": name, "rays": size, "threads": threads, "layout": layout,
                               "cpp_mrays_s": size / c / 1e6, "python_mrays_s": size / m / 1e6,
                               "overhead": m / c - 1.0,
                               "cpp_mrays_cpu_s": size / c_cpu / 1e6, "python_mrays_cpu_s": size / m_cpu / 1e6,
                               "cpu_overhead": m_cpu / c_cpu - 1.0}
                        rows.append(row)
                        print(f"{name:12} {size:8} {threads:3} {layout:8} {row['cpp_mrays_s']:12.1f} "
                              f"{row['python_mrays_s']:15.1f} {100 * row['overhead']:8.1f}% "
                              f"{row['cpp_mrays_cpu_s']:16.1f} {row['python_mrays_cpu_s']:19.1f} "
                              f"{100 * row['cpu_overhead']:12.1f}%", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"version": raypack.__version__, "isa": raypack.best_isa(), "cores": os.cpu_count(),
                       "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
