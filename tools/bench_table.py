#!/usr/bin/env python3
"""Prints raypack_bench's JSON as tables: rays per second per path, its ratio
to raypack's scalar path, to the textbook design and to Embree's best API, one
thread and all cores; then the issue's targets, measured. Standard library only.

usage: tools/bench_table.py RESULTS.json
"""
import json
import os
import sys
from collections import defaultdict

# Names are family/impl/variant/scene/threads:N[/real_time][/iterations:N] (bench/suite.hpp).
FAMILY_TITLES = {
    "render": "whole render, 1024x768: primary + shadow rays",
    "shade": "primary rays + Lambert shading, no shadow rays",
    "intersect": "nearest hit of the camera rays (ray streams)",
    "occlude": "any hit of the shadow rays (ray streams)",
}
FAMILY_ORDER = ["render", "shade", "intersect", "occlude"]


def scene_key(scene):
    """random by sphere count, then points, default, and the zoo's shapes (each by sphere count)."""
    if scene == "default":
        return (2, "", 0)
    kind, _, n = scene.rpartition("-")
    rank = {"random": 0, "points": 1}.get(kind, 3)
    return (rank, kind if rank == 3 else "", int(n) if n.isdigit() else 0)


def sphere_count(scene):
    _, _, n = scene.rpartition("-")
    return int(n) if n.isdigit() else None


def run_entries(data):
    """The entries that stand for each run: its median when the run was repeated, else its
    iteration; failed entries are kept (they carry the reason)."""
    benchmarks = data.get("benchmarks", [])
    has_median = any(b.get("aggregate_name") == "median" for b in benchmarks)
    for b in benchmarks:
        if b.get("error_occurred"):
            yield b
        elif b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                yield b
        elif not has_median:
            yield b


def load(path):
    """Returns (context, results, skipped): results[(family, scene, threads)][path] = entry."""
    with open(path) as f:
        data = json.load(f)
    results = defaultdict(dict)
    skipped = []
    for b in run_entries(data):
        parts = b.get("run_name", b["name"]).split("/")
        if len(parts) < 5 or not parts[4].startswith("threads:"):
            continue
        family, impl, variant, scene = parts[:4]
        if family in ("profile", "floor"):  # not rays per second: print_profile and floor_rows read them
            continue
        threads = int(parts[4].split(":")[1])
        name = "/".join(parts[:5])
        if b.get("error_occurred"):
            if name not in [s[0] for s in skipped]:
                skipped.append((name, b.get("error_message", "")))
            continue
        results[(family, scene, threads)][impl + " " + variant] = b
    return data.get("context", {}), results, skipped


def rate(entry, counter="items_per_second"):
    return entry.get(counter) if entry else None


def fmt(v, digits=1):
    return "-" if v is None else f"{v:.{digits}f}"


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def embree_best(group, counter="items_per_second"):
    best = None
    for p, e in group.items():
        if p.startswith("embree ") and (best is None or e[counter] > best[1]):
            best = (p, e[counter])
    return best


def scalar_of(path, group):
    """raypack's scalar path with the same method and accel (stable brute force for the baselines)."""
    if path.startswith("raypack "):
        _, method, accel = path.split()[1].split(".")
        return group.get(f"raypack scalar.{method}.{accel}")
    return group.get("raypack scalar.stable.brute")


def table_keys(results):
    """The (family, scene, threads) groups in print order, build excluded (it has its own table)."""
    keys = sorted(results, key=lambda k: (FAMILY_ORDER.index(k[0]) if k[0] in FAMILY_ORDER else 9,
                                          scene_key(k[1]), k[2]))
    return [k for k in keys if k[0] != "build"]


def table_rows(results, key):
    """One group's table: (headers, rows of formatted cells, the Embree API that was best or None).
    The cells are what both the text table and the Markdown results print."""
    family, scene, threads = key
    group = results[key]
    best = embree_best(group)
    textbook = group.get("textbook scalar")
    one = results.get((family, scene, 1), {})
    headers = ["path", "Mrays/s", "primary", "x scalar", "x textbk", "x embree"]
    if family == "intersect":
        headers.append("Gtests/s")
    if threads > 1:
        headers.append("vs 1 thread")
    rows = []
    for path in sorted(group, key=lambda p: (p.split()[0] != "raypack", p)):
        e = group[path]
        r = rate(e)
        prim = e.get("primary_rays_per_s")
        row = [path, fmt(r / 1e6), fmt(prim / 1e6 if prim else None),
               fmt(ratio(r, rate(scalar_of(path, group))), 2),
               fmt(ratio(r, rate(textbook)), 2),
               fmt(ratio(r, best[1] if best else None), 2)]
        if family == "intersect":
            t = e.get("tests_per_s")
            row.append(fmt(t / 1e9 if t else None, 2))
        if threads > 1:
            row.append(fmt(ratio(r, rate(one.get(path))), 2))
        rows.append(row)
    return headers, rows, (best[0].split()[1] if best else None)


def print_tables(results, out=sys.stdout):
    for key in table_keys(results):
        family, scene, threads = key
        headers, rows, best = table_rows(results, key)
        print(f"\n== {family} / {scene} / threads {threads}: {FAMILY_TITLES.get(family, '')}", file=out)
        widths = [32] + [9] * 5 + [9 if h == "Gtests/s" else 12 for h in headers[6:]]
        print(" ".join([f"{headers[0]:{widths[0]}s}"] + [f"{h:>9s}" for h in headers[1:6]])
              + "".join(f"  {h}" for h in headers[6:]), file=out)
        for row in rows:
            print(" ".join([f"{row[0]:{widths[0]}s}"] + [f"{c:>{w}s}" for c, w in zip(row[1:], widths[1:])]),
                  file=out)
        if best:
            print(f"{'':32s} (embree best API here: {best})", file=out)


def build_rows(results):
    """The build table: (headers, rows of formatted cells); "x embree" > 1 means raypack builds faster."""
    keys = sorted((k for k in results if k[0] == "build"), key=lambda k: (scene_key(k[1]), k[2]))
    headers = ["scene", "threads", "raypack ms", "embree ms", "x embree", "B/sphere"]
    rows = []
    for _, scene, threads in keys:
        g = results[("build", scene, threads)]
        r, e = g.get("raypack bvh"), g.get("embree bvh")
        rt = r.get("real_time") if r else None
        et = e.get("real_time") if e else None
        rows.append([scene, str(threads), fmt(rt), fmt(et), fmt(ratio(et, rt), 2),
                     fmt(r.get("bytes_per_sphere") if r else None)])
    return headers, rows


def floor_rows(path):
    """The floor family (bench/families_floor.cpp): (headers, rows). Google Benchmark divides a
    threaded run's time by every thread's iterations, so a frame (each thread writing its share
    at once) takes the reported time times the threads."""
    with open(path) as f:
        data = json.load(f)
    frames = {}
    for b in run_entries(data):
        name = b.get("run_name", b["name"])
        if not name.startswith("floor/") or b.get("error_occurred"):
            continue
        parts = name.split("/")
        threads = int(next(p for p in parts if p.startswith("threads:")).split(":")[1])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        frames[(parts[2], parts[3], threads)] = (b["real_time"] * scale * threads, b.get("image_bytes"))
    headers = ["order", "image", "threads", "ms a frame", "GB/s", "vs 1 thread", "x row-order"]
    rows = []
    for order, image, threads in sorted(frames, key=lambda k: (k[0] != "tile-order", k[1], k[2])):
        ms, image_bytes = frames[(order, image, threads)]
        one = frames.get((order, image, 1))
        row_order = frames.get(("row-order", image, threads))
        rows.append([order, image, str(threads), fmt(ms, 3),
                     fmt(image_bytes / (ms * 1e6) if image_bytes else None),
                     fmt(ratio(one[0], ms) if one and threads > 1 else None, 2),
                     fmt(ratio(row_order[0], ms) if row_order else None, 2)])
    return headers, rows


def print_floor(path, out=sys.stdout):
    """The framebuffer-write floor under a render: tile order against row order, one thread and all cores."""
    headers, rows = floor_rows(path)
    if not rows:
        return
    print("\n== floor: a 1024x768 RGB float framebuffer written alone (no render)", file=out)
    print(" ".join(f"{h:>12s}" for h in headers), file=out)
    for row in rows:
        print(" ".join(f"{c:>12s}" for c in row), file=out)


def print_build(results, out=sys.stdout):
    """Scene build (spheres in, BVH built): raypack against Embree, bytes per sphere."""
    headers, rows = build_rows(results)
    if not rows:
        return
    print("\n== build: add spheres + commit (raypack) / fill buffer + rtcCommitScene (Embree), wall time", file=out)
    print(f"{headers[0]:16s} {headers[1]:>7s} {headers[2]:>11s} {headers[3]:>10s} {headers[4]:>9s} {headers[5]:>9s}",
          file=out)
    for row in rows:
        print(f"{row[0]:16s} {row[1]:>7s} {row[2]:>11s} {row[3]:>10s} {row[4]:>9s} {row[5]:>9s}", file=out)


def best_raypack(group, accels=("brute", "bvh")):
    """The widest raypack ISA that ran (what Isa::Auto picks), stable method,
    the faster of the given acceleration choices: (variant, entry) or None."""
    for isa in ("avx512", "avx2", "scalar"):
        found = [(f"{isa}.stable.{a}", group[f"raypack {isa}.stable.{a}"]) for a in accels
                 if f"raypack {isa}.stable.{a}" in group]
        if found:
            return max(found, key=lambda f: f[1]["items_per_second"])
    return None


def print_targets(results, out=sys.stdout):
    print("\n== targets (issues 4 and 18), one core unless said", file=out)

    def show(what, value, target, unit=""):
        verdict = "-" if value is None else ("met" if value >= target else "NOT met")
        print(f"  {what:76s} {fmt(value, 2):>8s}{unit}  target >= {target}{unit}  {verdict}", file=out)

    ints = results.get(("intersect", "random-256", 1), {})
    for isa, target in (("avx512", 10.0), ("avx2", 5.5)):
        e = ints.get(f"raypack {isa}.stable.brute")
        show(f"ray-sphere tests/s, 256 spheres, brute force, {isa} (G)", e["tests_per_s"] / 1e9 if e else None, target)
    for family, scene in (("intersect", "random-256"), ("render", "default")):
        g = results.get((family, scene, 1), {})
        for isa, target in (("avx2", 7.0), ("avx512", 12.0)):
            show(f"SIMD over scalar, {family} {scene}, brute force, {isa} (x)",
                 ratio(rate(g.get(f"raypack {isa}.stable.brute")), rate(g.get("raypack scalar.stable.brute"))),
                 target)
    # Issue 4's 1,000 Mrays/s a core was set without a cycle budget and is
    # withdrawn; issue 18's come from one (docs/profiling.md).
    g = results.get(("render", "default", 1), {})
    for isa, target in (("avx512", 400.0), ("avx2", 250.0)):
        e = g.get(f"raypack {isa}.stable.brute")
        show(f"default scene render, primary Mrays/s per core, {isa} brute force",
             e["primary_rays_per_s"] / 1e6 if e else None, target)
    for (family, scene, threads), group in sorted(results.items(), key=lambda kv: scene_key(kv[0][1])):
        n = sphere_count(scene) if scene != "default" else 0
        if family != "render" or threads != 1 or n is None or n > 512:
            continue
        got, best = best_raypack(group), embree_best(group)
        show(f"over Embree's best API, render {scene} ({got[0] if got else '-'} vs {best[0].split()[1] if best else '-'})",
             ratio(rate(got[1]) if got else None, best[1] if best else None), 5.0)
    for (family, scene, threads), group in sorted(results.items()):
        if family == "render" and scene == "default" and threads > 1:
            got = best_raypack(group)
            one = results.get((family, scene, 1), {}).get("raypack " + got[0]) if got else None
            show(f"all cores ({threads}) over one, render default ({got[0] if got else '-'}, wall time)",
                 ratio(rate(got[1]) if got else None, rate(one)), 1.9)


def print_profile(path, out=sys.stdout):
    """The profile family's stage table (tools/charts/profile_chart.py): ns and TSC ticks per
    ray per stage and SIMD over scalar per stage, for each profiled scene."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "charts"))
    import profile_chart  # noqa: E402  (standard library only until it draws)

    with open(path) as f:
        data = json.load(f)
    scenes = sorted({b.get("run_name", b["name"]).split("/")[3] for b in data.get("benchmarks", [])
                     if b.get("run_name", b["name"]).startswith("profile/") and not b.get("error_occurred")},
                    key=scene_key)
    for scene in scenes:
        profiles = profile_chart.from_bench(data, scene)
        if profiles:
            print(f"\n== render stage by stage (profile family), {scene}, one thread", file=out)
            print(profile_chart.markdown(profiles, "raypack_bench profile family, medians"), file=out)
        if scene == "default":
            for isa, target in (("avx512", 400.0), ("avx2", 250.0)):
                if isa in profiles:
                    got = 1e3 / profiles[isa]["total"][0]
                    verdict = "met" if got >= target else "NOT met"
                    print(f"  default scene, primary Mrays/s per core, {isa} (issue 18): {got:.1f}"
                          f"  target >= {target:.0f}  {verdict}", file=out)


STREAM_FAMILIES = [
    ("bounce", "diffuse bounce from each primary hit (nearest hit)"),
    ("ao", "ambient-occlusion ray of length 2 from each hit (any hit)"),
    ("random", "uniformly random rays through the scene box (nearest hit)"),
    ("camera-stream", "the camera rays through intersect with options (nearest hit)"),
]


def print_streams(results, out=sys.stdout):
    """Caller ray streams (bench/families_streams.cpp): raypack's best path
    against Embree's best API per family, size and thread count, and each
    path's all-core over one-thread ratio."""
    rows = []
    for family, title in STREAM_FAMILIES:
        keys = sorted((k for k in results if k[0] == family), key=lambda k: (scene_key(k[1]), k[2]))
        for _, scene, threads in keys:
            group = results[(family, scene, threads)]
            paths = [p for p in group if p.startswith("raypack ")]
            if not paths:
                continue
            best = max(paths, key=lambda p: rate(group[p]))
            emb = embree_best(group)
            one = results.get((family, scene, 1), {})
            emb_one = one.get(emb[0]) if emb else None
            rows.append((family, scene, threads, best.split()[1], rate(group[best]), emb,
                         ratio(rate(group[best]), rate(one.get(best))) if threads > 1 else None,
                         ratio(emb[1], rate(emb_one)) if emb and threads > 1 else None))
    if not rows:
        return
    print("\n== ray streams: raypack's best path over Embree's best API (Mrays/s)", file=out)
    for family, title in STREAM_FAMILIES:
        print(f"   {family}: {title}", file=out)
    print(f"{'family':14s} {'scene':15s} {'thr':>3s} {'raypack path':22s} {'raypack':>8s} {'embree':>8s} "
          f"{'api':>6s} {'x embree':>9s} {'rp x1thr':>9s} {'em x1thr':>9s}", file=out)
    for family, scene, threads, path, r, emb, scale, emb_scale in rows:
        print(f"{family:14s} {scene:15s} {threads:3d} {path:22s} {fmt(r / 1e6, 2):>8s} "
              f"{fmt(emb[1] / 1e6 if emb else None, 2):>8s} {emb[0].split()[1] if emb else '-':>6s} "
              f"{fmt(ratio(r, emb[1] if emb else None), 2):>9s} {fmt(scale, 2):>9s} {fmt(emb_scale, 2):>9s}",
              file=out)


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    context, results, skipped = load(argv[1])
    print(f"read {argv[1]}")
    print("machine: {} | {} | raypack {} | xsimd {} | embree {} | {} suite".format(
        context.get("cpu_model", "?"), f"{context.get('num_cpus', '?')} cpus", context.get("raypack_version", "?"),
        context.get("xsimd_version", "?"), context.get("embree_version", "?"), context.get("raypack_suite", "?")))
    print(f"harness: Google Benchmark library_build_type={context.get('library_build_type', '?')} "
          "(Debian's build of the harness; raypack and the baselines are Release)")
    print("Mrays/s counts primary + shadow rays (items/s); 'primary' counts primary rays only;"
          " one thread: thread CPU time, all cores: wall time")
    print_tables(results)
    print_build(results)
    print_floor(argv[1])
    print_streams(results)
    print_targets(results)
    print_profile(argv[1])
    if skipped:
        print("\n== skipped (not run, with the reason)")
        for name, why in skipped:
            print(f"  {name}: {why}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
