#!/usr/bin/python3
"""Draws a render's stage profile (where its time goes, per ISA) and prints it
as Markdown tables: the stage costs per ray and per 16 rays, and SIMD over
scalar per stage.

Reads either raypack_bench's JSON (the profile family: profile/raypack/<isa>...
entries with <stage>_ns and <stage>_tsc counters) or `raypack profile --json`.

  profile_stages.png  left: each ISA's render as a bar stacked by stage, its
                      share of the time (TSC ticks per 16 rays written on it);
                      right: SIMD over scalar per stage and for the whole render

usage: tools/charts/profile_chart.py RESULTS.json [OUTPUT_DIR] [--scene NAME] [--commit HASH] [--no-chart]
       (OUTPUT_DIR defaults to the directory of RESULTS.json; scene default: default)

With the SIMD paths it also prints the cycle budget of 16 rays: each stage's
TSC ticks per 16 rays against the share of the target rate (TARGETS: 400
primary Mrays/s a core on AVX-512, 250 on AVX2) the stage would get if every
stage shrank alike.
"""
import json
import os
import sys

STAGES = [
    ("tile_culling", "tile culling"),
    ("camera_rays", "camera rays"),
    ("nearest_hit", "nearest hit"),
    ("surface", "surface and normal"),
    ("shadow_casters", "shadow casters"),
    ("shading", "shading"),
    ("occlusion_rays", "occlusion rays"),
    ("store", "framebuffer store"),
]
ISAS = ["scalar", "avx2", "avx512"]
# Primary Mrays/s a core the renders are to reach (issue 18).
TARGETS = {"avx512": 400.0, "avx2": 250.0}


def from_bench(data, scene):
    """{isa: {"stages": {key: (ns, tsc)}, "total": (ns, tsc)}} from the profile family's medians."""
    entries = [b for b in data.get("benchmarks", []) if b.get("run_name", b["name"]).startswith("profile/")]
    has_median = any(b.get("aggregate_name") == "median" for b in entries)
    out = {}
    for b in entries:
        if b.get("error_occurred"):
            continue
        if has_median and b.get("aggregate_name") != "median":
            continue
        parts = b.get("run_name", b["name"]).split("/")
        if len(parts) < 4 or parts[3] != scene:
            continue
        isa = parts[2].split(".")[0]
        out[isa] = {
            "stages": {k: (b[k + "_ns"], b[k + "_tsc"]) for k, _ in STAGES},
            "total": (b["total_ns"], b["total_tsc"]),
        }
    return out


def from_profile(data):
    out = {}
    for isa, p in data.get("isas", {}).items():
        out[isa] = {
            "stages": {k: (p["stages"][k]["ns_per_ray"], p["stages"][k]["tsc_per_ray"]) for k, _ in STAGES},
            "total": (p["total"]["ns_per_ray"], p["total"]["tsc_per_ray"]),
        }
    return out


def ratio(scalar, simd):
    return scalar / simd if simd > 1e-3 and scalar > 1e-3 else None


def markdown(profiles, source):
    isas = [i for i in ISAS if i in profiles]
    lines = [f"Source: {source}", ""]
    head = "| stage | " + " | ".join(f"{i} ns/ray | {i} TSC/16 rays" for i in isas)
    simd = [i for i in isas if i != "scalar"] if "scalar" in profiles else []
    head += "".join(f" | {i}/scalar" for i in simd) + " |"
    lines += [head, "|" + "---|" * (1 + 2 * len(isas) + len(simd))]

    def row(name, cost):
        cells = [name]
        for i in isas:
            ns, tsc = cost(i)
            cells += [f"{ns:.2f}", f"{16 * tsc:.0f}"]
        for i in simd:
            r = ratio(cost("scalar")[0], cost(i)[0])
            cells.append(f"{r:.1f}x" if r is not None else "-")
        lines.append("| " + " | ".join(cells) + " |")

    for key, name in STAGES:
        row(name, lambda i, key=key: profiles[i]["stages"][key])
    row("**whole render**", lambda i: profiles[i]["total"])
    mrays = ", ".join(f"{i} {1e3 / profiles[i]['total'][0]:.0f}" for i in isas)
    lines += ["", f"Primary Mrays/s, one core: {mrays}."]
    return "\n".join(lines)


def budget(profiles, tsc_ghz):
    """Per stage: TSC ticks per 16 rays now, and that stage's share of the target's ticks."""
    isas = [i for i in ("avx512", "avx2") if i in profiles]
    if not isas:
        return ""
    lines = ["| stage | " + " | ".join(f"{i} TSC/16 rays now | {i} at {TARGETS[i]:.0f} Mrays/s" for i in isas) + " |",
             "|" + "---|" * (1 + 2 * len(isas))]
    targets = {i: 16.0 / (TARGETS[i] * 1e6) * tsc_ghz * 1e9 for i in isas}
    totals = {i: 16 * profiles[i]["total"][1] for i in isas}
    for key, name in STAGES + [("total", "**whole render**")]:
        cells = [name]
        for i in isas:
            now = 16 * (profiles[i]["total"][1] if key == "total" else profiles[i]["stages"][key][1])
            cells += [f"{now:.0f}", f"{now * targets[i] / totals[i]:.0f}"]
        lines.append("| " + " | ".join(cells) + " |")
    factors = ", ".join(f"{i} {totals[i] / targets[i]:.2f}x" for i in isas)
    lines += ["", f"TSC rate {tsc_ghz:.3f} GHz; the targets need every stage faster by {factors}."]
    return "\n".join(lines)


def chart(profiles, title, out_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    isas = [i for i in ISAS if i in profiles]
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1.25, 1]})
    colours = [f"C{k}" for k in range(len(STAGES))]
    for row, isa in enumerate(isas):
        costs = [max(0.0, profiles[isa]["stages"][k][1]) for k, _ in STAGES]
        total = sum(costs)
        start = 0.0
        for k, (key, name) in enumerate(STAGES):
            share = 100.0 * costs[k] / total if total > 0 else 0.0
            left.barh(row, share, left=start, color=colours[k], label=name if row == 0 else None)
            if share >= 6:
                left.text(start + share / 2, row, f"{16 * costs[k]:.0f}", ha="center", va="center", fontsize=8)
            start += share
        left.text(101, row, f"{16 * profiles[isa]['total'][1]:.0f} TSC / 16 rays", va="center", fontsize=9)
    left.set_yticks(range(len(isas)), isas)
    left.invert_yaxis()
    left.set_xlim(0, 135)
    left.set_xticks([0, 25, 50, 75, 100])
    left.set_xlabel("share of the render's time (%); numbers: TSC ticks per 16 rays")
    left.legend(loc="upper center", bbox_to_anchor=(0.45, -0.16), ncol=4, fontsize=8, frameon=False)
    left.set_title("where a render's time goes, per ISA")

    simd = [i for i in isas if i != "scalar"] if "scalar" in profiles else []
    names = [n for _, n in STAGES] + ["whole render"]
    width = 0.8 / max(1, len(simd))
    for j, isa in enumerate(simd):
        values = []
        for key, _ in STAGES:
            r = ratio(profiles["scalar"]["stages"][key][0], profiles[isa]["stages"][key][0])
            values.append(r if r is not None else 0.0)
        values.append(ratio(profiles["scalar"]["total"][0], profiles[isa]["total"][0]) or 0.0)
        xs = [k + (j - (len(simd) - 1) / 2) * width for k in range(len(names))]
        right.bar(xs, values, width, label=isa, color={"avx2": "C1", "avx512": "C2"}.get(isa))
    right.set_xticks(range(len(names)), names, rotation=35, ha="right", fontsize=8)
    right.set_ylabel("speed-up over scalar (x)")
    right.set_title("SIMD over scalar, per stage")
    right.grid(axis="y", alpha=0.3)
    if simd:
        right.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    print(f"wrote {out_path}", file=sys.stderr)


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    scene = "default"
    if "--scene" in argv:
        scene = argv[argv.index("--scene") + 1]
        args = [a for a in args if a != scene]
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    path = args[0]
    out_dir = args[1] if len(args) > 1 else os.path.dirname(os.path.abspath(path))
    with open(path) as f:
        data = json.load(f)
    commit = argv[argv.index("--commit") + 1] if "--commit" in argv else None
    if commit:
        args = [a for a in args if a != commit]
    if "benchmarks" in data:
        profiles = from_bench(data, scene)
        ctx = data.get("context", {})
        load = ctx.get("load_average")
        source = (f"raypack_bench profile family, scene {scene}, one thread, medians; "
                  f"{ctx.get('cpu_model', '?')}, raypack {ctx.get('raypack_version', '?')}, {ctx.get('date', '?')}"
                  + (f", load average {load}" if load else ""))
        tsc = next((b.get("tsc_ghz") for b in data["benchmarks"] if "tsc_ghz" in b), None)
    else:
        profiles = from_profile(data)
        scene = data.get("scene", scene)
        source = (f"raypack profile, scene {scene}, {data.get('threads')} thread(s), median of "
                  f"{data.get('rounds')} rounds; {data.get('cpu', '?')}, raypack {data.get('raypack_version', '?')}")
        tsc = data.get("tsc_ghz")
    if commit:
        source += f", commit {commit}"
    if not profiles:
        print(f"{path}: no profile entries for scene {scene}", file=sys.stderr)
        return 1
    print(markdown(profiles, source))
    if tsc:
        table = budget(profiles, tsc)
        if table:
            print("\nCycle budget of 16 rays (TSC ticks):\n")
            print(table)
    if "--no-chart" not in argv:
        chart(profiles, source, os.path.join(out_dir, "profile_stages.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
