"""Thread counts change nothing but the time, and the GIL is released while tracing."""
import os
import threading
import time

import numpy as np
import pytest

import raypack
from conftest import make_scene, random_rays, random_spheres


def bits(hits):
    return {k: v.view(np.uint32) for k, v in hits.items()}


@pytest.mark.parametrize("spheres, accel", [(64, "brute"), (3000, "bvh")])
@pytest.mark.parametrize("shared_origin", [None, (0.5, 0.5, 6.0)])
def test_any_thread_count_gives_the_same_bits(spheres, accel, shared_origin):
    scene = make_scene(*random_spheres(spheres, seed=21))
    # Not a multiple of the 4096-ray chunks, so the last chunk is partial.
    origins, directions = random_rays(50001, seed=22, shared_origin=shared_origin)
    one = scene.intersect(origins, directions, accel=accel, threads=1)
    blocked = scene.occluded(origins, directions, None, 2.0, accel=accel, threads=1)
    # One call per ray slice gives the same bits too: the chunks are independent.
    half = scene.intersect(origins[:20000], directions[:20000], accel=accel, threads=1)
    assert np.array_equal(half["t"].view(np.uint32), one["t"][:20000].view(np.uint32))
    for threads in (2, 3, 7, 0):
        many = scene.intersect(origins, directions, accel=accel, threads=threads)
        for key, value in bits(one).items():
            assert np.array_equal(bits(many)[key], value), (key, threads)
        assert np.array_equal(scene.occluded(origins, directions, None, 2.0, accel=accel, threads=threads), blocked)


def timed(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


@pytest.fixture(scope="module")
def busy_scene():
    scene = make_scene(*random_spheres(4000, seed=23))
    origins, directions = random_rays(300000, seed=24)
    return scene, origins, directions


def test_python_runs_while_a_thread_traces(busy_scene):
    # A Python thread counting in a loop keeps counting while another thread
    # is inside intersect (the GIL is released), about as fast as while that
    # thread sleeps. With the GIL held it would stop for the whole call but
    # one switch interval. Counting, not timing: robust on a busy machine.
    scene, origins, directions = busy_scene
    count = [0]
    done = threading.Event()

    def counter():
        while not done.is_set():
            count[0] += 1

    def increments_per_second(fn):
        start, before = time.perf_counter(), count[0]
        fn()
        return (count[0] - before) / (time.perf_counter() - start)

    trace = lambda: scene.intersect(origins, directions, threads=1)  # noqa: E731
    trace()
    thread = threading.Thread(target=counter)
    thread.start()
    try:
        free = increments_per_second(lambda: time.sleep(0.3))
        while_tracing = min(increments_per_second(trace) for _ in range(3))
        while_occluded = increments_per_second(lambda: scene.occluded(origins, directions, threads=1))
        camera = raypack.Camera((0, 0, 7), (0, 0, 0), width=640, height=480)
        while_rendering = increments_per_second(lambda: scene.render(camera, threads=1))
        while_committing = increments_per_second(lambda: make_scene(*random_spheres(300000, seed=3)))
    finally:
        done.set()
        thread.join()
    for name, rate in [("intersect", while_tracing), ("occluded", while_occluded), ("render", while_rendering)]:
        assert rate > 0.2 * free, f"{name}: {rate:.0f} increments/s against {free:.0f} with the GIL free"
    assert while_committing > 0.05 * free, "commit releases the GIL while it builds the BVH"


def test_two_python_threads_trace_one_scene_at_once(busy_scene):
    # With the GIL released, two Python threads (threads=1 each) on two cores
    # take clearly less time together than one after the other.
    scene, origins, directions = busy_scene
    work = [lambda: scene.intersect(origins, directions, threads=1),
            lambda: scene.occluded(origins, directions, threads=1)]
    for w in work:
        w()  # warm up (pages, caches)

    def concurrent():
        threads = [threading.Thread(target=w) for w in work]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    def sequential():
        for w in work:
            w()

    # Both ways, interleaved, up to five times: the first ratio under 0.8 passes.
    ratios = []
    for _ in range(5):
        seq = timed(sequential)
        con = timed(concurrent)
        ratios.append(round(con / seq, 3))
        if con / seq < 0.8:
            return
    load = os.getloadavg()[0]
    if load > 1.5 * (os.cpu_count() or 1):
        # Other processes hold the cores: two threads cannot both run, so the
        # time says nothing; test_python_runs_while_a_thread_traces still holds.
        pytest.skip(f"machine busy (load {load:.1f} on {os.cpu_count()} cores); together/sequential: {ratios}")
    raise AssertionError(f"together / one after the other: {ratios}")


def test_releasing_a_scene_while_threads_trace_it():
    # release() waits for the calls tracing the scene; a call that starts
    # after it raises NotCommittedError. Either way nothing crashes.
    origins, directions = random_rays(200000, seed=25)
    for _ in range(3):
        scene = make_scene(*random_spheres(2000, seed=26))
        outcomes = []

        def trace():
            try:
                hits = scene.intersect(origins, directions, threads=1)
                outcomes.append(int((hits["sphere"] >= 0).sum()))
            except raypack.NotCommittedError as e:
                outcomes.append(str(e))

        threads = [threading.Thread(target=trace) for _ in range(3)]
        for t in threads:
            t.start()
        scene.release()
        for t in threads:
            t.join()
        assert len(outcomes) == 3
        counts = {o for o in outcomes if isinstance(o, int)}
        assert len(counts) <= 1 and all(o == "the scene has been released" for o in outcomes if isinstance(o, str))
        assert scene.released
