#!/usr/bin/python3
"""Draws raypack_bench's JSON as PNG charts (matplotlib; Debian's /usr/bin/python3):

  rays_vs_spheres.png  rays per second against sphere count, log-log, one line
                       per path and baseline (whole render of random-N, one thread)
  rays_vs_spheres_streams.png  the same for caller ray streams: incoherent
                       bounce, ao and random rays and camera rays, beside Embree
  simd_speedup.png     raypack's SIMD speed-up over its scalar path, per ISA,
                       for every scene of the render and intersection families
  zoo_rays_vs_spheres.png  the scene zoo (mixed scales, uneven layouts): one
                       panel per shape, rays per second against sphere count,
                       raypack's brute force, BVH and Auto against Embree

usage: tools/charts/bench_charts.py RESULTS.json [OUTPUT_DIR]   (default: next to RESULTS.json)
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import bench_table  # noqa: E402  (the same JSON parsing as the table)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = {"raypack": "-", "textbook": ":", "embree": "--"}
# One colour per raypack ISA (brute force solid, BVH dash-dot) and per baseline.
COLOURS = {"scalar": "C0", "avx2": "C1", "avx512": "C2", "textbook": "C3", "rtc1": "C4", "rtc8": "C5", "rtc16": "C6"}


def line_style(path):
    impl, variant = path.split()
    if impl == "raypack":
        isa, _, accel = variant.split(".")
        return ("-." if accel == "bvh" else "-"), COLOURS.get(isa)
    return STYLES.get(impl, "-"), COLOURS.get(variant if impl == "embree" else impl)


def rays_vs_spheres(results, context, out_path, threads=1):
    lines = {}
    for (family, scene, t), group in results.items():
        n = bench_table.sphere_count(scene)
        if family != "render" or t != threads or not scene.startswith("random-") or n is None:
            continue
        for path, entry in group.items():
            if path.startswith("raypack ") and ".stable." not in path:
                continue
            lines.setdefault(path, []).append((n, entry["items_per_second"]))
    fig, ax = plt.subplots(figsize=(10, 5.5))
    for path in sorted(lines, key=lambda p: (p.split()[0] != "raypack", p)):
        pts = sorted(lines[path])
        style, colour = line_style(path)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=colour, marker="o",
                label=path.replace(".stable.", " "))
    # Auto: what Accel::Auto picks at each size (brute force up to the
    # crossover the benchmark context records for the ISA, the BVH above it),
    # drawn from the same points as a wide translucent line, and the auto
    # ISA's crossover marked.
    crossover = context.get("bvh_crossover")
    if crossover is not None:
        crossover = int(crossover)
        for isa in ("scalar", "avx2", "avx512"):
            isa_crossover = int(context.get(f"bvh_crossover_{isa}", crossover))
            brute = dict(lines.get(f"raypack {isa}.stable.brute", []))
            bvh = dict(lines.get(f"raypack {isa}.stable.bvh", []))
            pts = sorted((n, brute[n] if n <= isa_crossover else bvh[n])
                         for n in set(brute) | set(bvh) if (brute if n <= isa_crossover else bvh).get(n))
            if len(pts) > 1:
                _, colour = line_style(f"raypack {isa}.stable.brute")
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colour, linewidth=6, alpha=0.25,
                        label=f"raypack {isa} auto")
        ax.axvline(crossover, color="grey", linestyle=":", linewidth=1)
        ax.annotate(f"auto: BVH above {crossover} (scalar: {context.get('bvh_crossover_scalar', crossover)})",
                    (crossover, 0.02), xycoords=("data", "axes fraction"),
                    rotation=90, fontsize=8, color="grey", ha="right", va="bottom")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("spheres (random-N scene)")
    ax.set_ylabel("rays per second (primary + shadow)")
    ax.set_title(f"Whole render, 1024x768, {threads} thread(s)\n{context.get('cpu_model', '')}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)
    return sum(len(v) for v in lines.values())


def stream_panels(results, context, out_path, threads=1):
    """Rays per second against sphere count for the caller ray streams
    (bounce, ao, random, camera-stream): one panel each, raypack's paths and
    Embree's APIs on the same rays."""
    families = [f for f, _ in bench_table.STREAM_FAMILIES]
    fig, axes = plt.subplots(1, len(families), figsize=(4.2 * len(families), 4.5), sharey=True)
    points = 0
    for ax, family in zip(axes, families):
        lines = {}
        for (fam, scene, t), group in results.items():
            n = bench_table.sphere_count(scene)
            if fam != family or t != threads or n is None:
                continue
            for path, entry in group.items():
                lines.setdefault(path, []).append((n, entry["items_per_second"]))
        for path in sorted(lines, key=lambda p: (p.split()[0] != "raypack", p)):
            pts = sorted(lines[path])
            points += len(pts)
            impl, variant = path.split()
            colour = COLOURS.get(variant.split(".")[0] if impl == "raypack" else variant)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], STYLES.get(impl, "-"), color=colour, marker="o",
                    label=path.replace(".stable.auto", ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("spheres (random-N scene)")
        ax.set_title(family, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("rays per second")
    axes[-1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.suptitle(f"Caller ray streams (incoherent and camera), {threads} thread(s)\n"
                 f"{context.get('cpu_model', '')}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)
    return points


def simd_speedup(results, context, out_path, threads=1):
    bars = []  # (label, isa, speed-up)
    keys = sorted((k for k in results if k[2] == threads and k[0] in ("render", "intersect")),
                  key=lambda k: (k[0], bench_table.scene_key(k[1])))
    for family, scene, _ in keys:
        group = results[(family, scene, threads)]
        scalar = group.get("raypack scalar.stable.brute")
        if not scalar:
            continue
        for isa in ("avx2", "avx512"):
            e = group.get(f"raypack {isa}.stable.brute")
            if e:
                bars.append((f"{family}\n{scene}", isa, e["items_per_second"] / scalar["items_per_second"]))
    labels = list(dict.fromkeys(b[0] for b in bars))
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(labels) + 2), 5))
    width = 0.38
    for k, (isa, target) in enumerate((("avx2", 7), ("avx512", 12))):
        xs = [labels.index(b[0]) + (k - 0.5) * width for b in bars if b[1] == isa]
        ys = [b[2] for b in bars if b[1] == isa]
        ax.bar(xs, ys, width, label=f"{isa} (target {target}x)")
        ax.axhline(target, color=f"C{k}", linestyle=":", linewidth=1)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("speed-up over raypack scalar (stable method, brute force)")
    ax.set_title(f"SIMD speed-up, {threads} thread(s)\n{context.get('cpu_model', '')}", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)
    return len(bars)


ZOO_SHAPES = ("rtiow", "rtiow-bare", "planet", "clusters", "line", "overlap", "radii")


def zoo_panels(results, context, out_path, threads=1):
    panels = {}  # shape -> path -> [(n, rays/s)]
    for (family, scene, t), group in results.items():
        kind, _, digits = scene.rpartition("-")
        if family != "render" or t != threads or kind not in ZOO_SHAPES or not digits.isdigit():
            continue
        for path, entry in group.items():
            if path.startswith("raypack ") and ".stable." not in path:
                continue
            panels.setdefault(kind, {}).setdefault(path, []).append((int(digits), entry["items_per_second"]))
    shapes = [k for k in ZOO_SHAPES if k in panels]
    if not shapes:
        return 0
    cols = 2 if len(shapes) > 1 else 1
    rows = (len(shapes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 3.6 * rows), squeeze=False)
    for ax, shape in zip([a for row in axes for a in row], shapes):
        for path in sorted(panels[shape], key=lambda p: (p.split()[0] != "raypack", p)):
            pts = sorted(panels[shape][path])
            impl, variant = path.split()
            if impl == "raypack":
                isa, _, accel = variant.split(".")
                style = {"brute": "-", "bvh": "-.", "auto": "-"}[accel]
                width = 5 if accel == "auto" else 1.5
                alpha = 0.35 if accel == "auto" else 1.0
                ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=COLOURS.get(isa), marker="o",
                        linewidth=width, alpha=alpha, label=f"raypack {isa} {accel}")
            else:
                st, colour = line_style(path)
                ax.plot([p[0] for p in pts], [p[1] for p in pts], st, color=colour, marker="o", label=path)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{shape}-N", fontsize=10)
        ax.set_xlabel("spheres")
        ax.set_ylabel("rays/s (primary + shadow)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
    for ax in [a for row in axes for a in row][len(shapes):]:
        ax.axis("off")
    fig.suptitle(f"Scene zoo, whole render, {threads} thread(s)\n{context.get('cpu_model', '')}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_path, dpi=100)
    plt.close(fig)
    return sum(len(v) for p in panels.values() for v in p.values())


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    src = argv[1]
    out_dir = argv[2] if len(argv) == 3 else os.path.dirname(os.path.abspath(src))
    os.makedirs(out_dir, exist_ok=True)
    print(f"bench_charts: reading {src}")
    context, results, skipped = bench_table.load(src)
    print(f"bench_charts: {sum(len(g) for g in results.values())} results, {len(skipped)} skipped entries")
    a = os.path.join(out_dir, "rays_vs_spheres.png")
    n = rays_vs_spheres(results, context, a)
    print(f"bench_charts: wrote {a} ({n} points)")
    c = os.path.join(out_dir, "rays_vs_spheres_streams.png")
    n = stream_panels(results, context, c)
    print(f"bench_charts: wrote {c} ({n} points)")
    b = os.path.join(out_dir, "simd_speedup.png")
    n = simd_speedup(results, context, b)
    print(f"bench_charts: wrote {b} ({n} bars)")
    c = os.path.join(out_dir, "zoo_rays_vs_spheres.png")
    n = zoo_panels(results, context, c)
    print(f"bench_charts: wrote {c} ({n} points)" if n else "bench_charts: no zoo results, no zoo chart")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
