#!/usr/bin/python3
"""Speed against accuracy charts for raypack's intersection methods.

Reads the JSON of `raypack accuracy --json FILE` and, optionally, Google
Benchmark JSON from raypack_bench (--bench FILE); without it, rays per second
are measured here with `raypack render --no-output --method M --isa I`.
Draws two PNGs: speed (Mrays/s) against error for each method and ISA, and
error against distance / radius for each method.

Needs Debian's python3-matplotlib: run with /usr/bin/python3.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

METHODS = ["stable", "naive", "geometric", "precise"]
ISAS = ["scalar", "avx2", "avx512"]
MARKERS = {"stable": "o", "naive": "s", "geometric": "^", "precise": "D"}
COLOURS = {"scalar": "tab:gray", "avx2": "tab:blue", "avx512": "tab:red"}
METHOD_COLOURS = {"stable": "tab:green", "naive": "tab:red", "geometric": "tab:orange", "precise": "tab:blue"}
FLOOR = 1e-3  # log axes cannot show zero: zeros are drawn here


def fail(message):
    print(f"accuracy_charts: {message}", file=sys.stderr)
    sys.exit(2)


def load_json(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {what} {path}: {e}")


def bench_rate(row):
    """Rays per second of one benchmark row: primary + shadow counters, else items_per_second."""
    per_s = [float(v) for k, v in row.items()
             if isinstance(v, (int, float)) and "rays" in k.lower() and re.search(r"(per_s|/s|per_second)$", k.lower())]
    if per_s:
        return sum(per_s)
    value = row.get("items_per_second")
    return float(value) if isinstance(value, (int, float)) else None


def bench_speeds(doc, pattern):
    """(method, isa) -> Mrays/s from Google Benchmark JSON; tolerant of names.

    A benchmark counts if its name has a method and an ISA among its tokens
    (split at / _ . : and spaces, e.g. "BM_Render/avx512/stable/default" or
    "render/raypack/avx2.stable/default/threads:1"). Only names matching
    `pattern` count when any do (default: one-thread renders of the default
    scene). Median aggregates are preferred over single runs; several matching
    benchmarks for one method and ISA are summarised by their median.
    """
    rows = doc.get("benchmarks", []) if isinstance(doc, dict) else []
    if any(r.get("aggregate_name") == "median" for r in rows):
        rows = [r for r in rows if r.get("aggregate_name") == "median"]
    else:
        rows = [r for r in rows if r.get("run_type", "iteration") == "iteration"]
    name = lambda r: str(r.get("run_name") or r.get("name", ""))
    preferred = [r for r in rows if re.search(pattern, name(r), re.IGNORECASE)]
    found = {}
    for r in preferred or rows:
        tokens = set(re.split(r"[/_.:\s]+", name(r).lower()))
        method = next((m for m in METHODS if m in tokens), None)
        isa = next((i for i in ISAS if i in tokens), None)
        rate = bench_rate(r)
        if method is None or isa is None or rate is None or rate <= 0:
            continue
        found.setdefault((method, isa), []).append(rate / 1e6)
    return {key: statistics.median(v) for key, v in found.items()}


def measured_speeds(raypack, methods, isas, repeat, scene):
    """(method, isa) -> Mrays/s (primary + shadow) from `raypack render`, one thread."""
    speeds = {}
    for isa in isas:
        for method in methods:
            cmd = [raypack, "render", "--scene", scene, "--no-output", "--method", method, "--isa", isa,
                   "--threads", "1", "--repeat", str(repeat)]
            print("  " + " ".join(cmd), file=sys.stderr)
            try:
                out = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            except (OSError, subprocess.TimeoutExpired) as e:
                fail(f"cannot run {raypack}: {e}")
            if out.returncode != 0:
                print(f"  skipped {method}/{isa}: {out.stderr.strip()}", file=sys.stderr)
                continue
            m = re.search(r"([0-9.]+) Mrays/s primary\+shadow", out.stdout)
            if m:
                speeds[(method, isa)] = float(m.group(1))
    return speeds


def summaries(acc, scope, directions="unit"):
    """Summaries of one scope and directions style (JSON before the styles existed: unit)."""
    return {(s["method"], s["isa"]): s for s in acc.get("summary", [])
            if s.get("scope") == scope and s.get("directions", "unit") == directions}


def speed_vs_error(acc, speeds, path, plt):
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    # Filled markers: unit directions (float length exactly 1); hollow: the
    # same rays with directions as callers give them (times 10^U(-3, 3)).
    panels = [(axes[0], "suite", lambda s: s["t_ulps"]["p99"], "t error, p99 over the suite (ulps)", 1e-2, True),
              (axes[1], "near_surface", lambda s: s["t_rel"]["max"], "t error, max relative, near-surface origins",
               1e-9, False)]
    for ax, scope, metric, label, floor, tell_wrong in panels:
        for directions, filled in (("unit", True), ("scaled", False)):
            table = summaries(acc, scope, directions)
            for (method, isa), speed in sorted(speeds.items()):
                s = table.get((method, isa))
                if s is None:
                    continue
                wrong = s["false_hits"] + s["false_misses"] + s["missed_near_hits"]
                x = max(metric(s), floor)
                colour = COLOURS.get(isa, "k")
                ax.scatter(x, speed, marker=MARKERS.get(method, "x"), s=70, color=colour if filled else "none",
                           edgecolors=colour if not filled else "k", zorder=3)
                note = f" ({wrong} misjudged)" if wrong and tell_wrong and isa == "avx512" else ""
                if filled or isa == "avx512":
                    ax.annotate(f"{method}/{isa}{'' if filled else ' as given'}{note}", (x, speed),
                                textcoords="offset points", xytext=(6, 4), fontsize=7)
        ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("Mrays/s (primary + shadow)")
    for isa, colour in COLOURS.items():
        axes[1].scatter([], [], color=colour, label=isa)
    for method, marker in MARKERS.items():
        axes[1].scatter([], [], marker=marker, color="w", edgecolors="k", label=method)
    axes[1].scatter([], [], marker="o", color="none", edgecolors="k", label="hollow: directions as given")
    axes[1].legend(loc="best", fontsize=8)
    fig.suptitle("raypack: speed against accuracy (" + acc.get("cpu", "") + ")", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def error_vs_distance(acc, path, plt, isa):
    rows = [r for r in acc.get("results", []) if r.get("isa") == isa and r.get("distance_ratio", 0) > 0
            and r.get("group") in ("far", "tangent")]
    if not rows:
        fail(f"no far/tangent results for ISA {isa} in the accuracy JSON")
    styles = sorted({r.get("directions", "unit") for r in rows}, key=lambda d: ("unit", "given", "scaled").index(d))
    shown = [d for d in ("unit", "scaled") if d in styles] or styles[:1]
    fig, axes = plt.subplots(1, len(shown) + 1, figsize=(6 * (len(shown) + 1), 5))
    titles = {"unit": "directions of float length exactly 1",
              "given": "directions as given (float rounding of unit vectors)",
              "scaled": "directions as given, lengths 10^U(-3, 3)"}
    for panel, directions in enumerate(shown):
        ax = axes[panel]
        for method in METHODS:
            for group, style in (("far", "-"), ("tangent", "--")):
                pts = sorted((r["distance_ratio"], r) for r in rows if r["method"] == method and r["group"] == group
                             and r.get("directions", "unit") == directions)
                if not pts:
                    continue
                x = [p[0] for p in pts]
                err = [max(p[1]["t_ulps"]["p99"], FLOOR) for p in pts]
                ax.plot(x, err, style, marker=MARKERS[method], color=METHOD_COLOURS[method],
                        label=f"{method} ({group})")
        ax.set_ylabel("t error, p99 (ulps)")
        ax.set_title(titles.get(directions, directions), fontsize=9)
    wrong_ax = axes[-1]
    for method in METHODS:
        for directions, style in zip(shown, ("-", ":")):
            pts = sorted((r["distance_ratio"], r) for r in rows if r["method"] == method and r["group"] == "far"
                         and r.get("directions", "unit") == directions)
            if not pts:
                continue
            wrong = [max((p[1]["false_hits"] + p[1]["false_misses"]) / max(1, p[1]["rays"] - p[1]["undecidable"]),
                         FLOOR / 10) for p in pts]
            wrong_ax.plot([p[0] for p in pts], wrong, style, marker=MARKERS[method], color=METHOD_COLOURS[method],
                          label=f"{method} (far, {directions})")
    far = sorted((r["distance_ratio"], r) for r in rows if r["method"] == rows[0]["method"] and r["group"] == "far"
                 and r.get("directions", "unit") == shown[0])
    wrong_ax.plot([p[0] for p in far], [max(p[1]["undecidable"] / p[1]["rays"], FLOOR / 10) for p in far], "-.",
                  color="k", label="undecidable by the inputs (far)")
    wrong_ax.set_ylabel("misjudged hit/miss, fraction of decidable rays")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("distance / radius")
        ax.axvline(4096, color="k", alpha=0.2)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"raypack: error against distance / radius ({isa}; zeros drawn at the floor)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("accuracy", help="JSON written by `raypack accuracy --json FILE`")
    p.add_argument("--bench", help="Google Benchmark JSON from raypack_bench (else measured with raypack render)")
    p.add_argument("--raypack", default="build/tools/raypack", help="the raypack command (default build/tools/raypack)")
    p.add_argument("--bench-filter", default=r"render.*default.*threads:1(/|$)",
                   help="regex choosing benchmarks when several fit (default: one-thread renders of 'default')")
    p.add_argument("--scene", default="default", help="built-in scene for measuring speed (default: default)")
    p.add_argument("--repeat", type=int, default=5, help="renders per measurement, median taken (default 5)")
    p.add_argument("--out-dir", default=".", help="where the PNGs go (default: here)")
    p.add_argument("--distance-isa", default=None, help="ISA for the distance chart (default: the best measured)")
    args = p.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib is missing: install python3-matplotlib and run with /usr/bin/python3")

    acc = load_json(args.accuracy, "accuracy JSON")
    if not acc.get("results"):
        fail(f"{args.accuracy} has no results (is it `raypack accuracy --json` output?)")
    measured = sorted({(r["method"], r["isa"]) for r in acc["results"]})
    if args.bench:
        speeds = bench_speeds(load_json(args.bench, "benchmark JSON"), args.bench_filter)
        if not speeds:
            fail(f"no benchmark in {args.bench} names both a method and an ISA (e.g. BM_Render/avx2/stable)")
    else:
        speeds = measured_speeds(args.raypack, sorted({m for m, _ in measured}), sorted({i for _, i in measured}),
                                 args.repeat, args.scene)
    if not speeds:
        fail("no speed figures")
    os.makedirs(args.out_dir, exist_ok=True)
    speed_png = os.path.join(args.out_dir, "accuracy_speed_vs_error.png")
    dist_png = os.path.join(args.out_dir, "accuracy_error_vs_distance.png")
    speed_vs_error(acc, speeds, speed_png, plt)
    isa = args.distance_isa or next((i for i in reversed(ISAS) if any(k[1] == i for k in measured)), "scalar")
    error_vs_distance(acc, dist_png, plt, isa)
    for (method, isa_name), speed in sorted(speeds.items()):
        print(f"{method:9s} {isa_name:7s} {speed:8.2f} Mrays/s")
    print(f"wrote {speed_png}\nwrote {dist_png}")


if __name__ == "__main__":
    main()
