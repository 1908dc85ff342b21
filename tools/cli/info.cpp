// `raypack info`: the CPU, which paths it can run, what auto picks, versions.
#include <cstdio>
#include <cstdlib>

#include "commands.hpp"
#include "../scenes/scene_file.hpp"
#include "raypack/raypack.hpp"

namespace raypack::tools {

namespace {

/// What Accel::Auto looks at in one scene, and what it picks.
int print_shape(const std::string& path, const std::string& name) {
  SceneDesc desc;
  std::string error;
  if (!path.empty()) {
    if (!load_scene_file(path, &desc, &error)) {
      std::fprintf(stderr, "raypack info: %s\n", error.c_str());
      return kExitBadInput;
    }
  } else if (!builtin_scene(name, 1, &desc)) {
    std::fprintf(stderr, "raypack info: unknown scene '%s' (built-in: %s)\n", name.c_str(), builtin_scene_names());
    return kExitBadInput;
  }
  Scene scene;
  SceneShape shape;
  if (Status s = build_scene(desc, &scene); !s.ok() || !(s = scene_shape(scene, Isa::Auto, &shape, &desc.camera)).ok()) {
    std::fprintf(stderr, "raypack info: %s\n", s.message.c_str());
    return kExitBadInput;
  }
  std::printf("scene %s: %zu spheres, %zu lights\n", desc.name.c_str(), shape.spheres, shape.lights);
  std::printf("  radii: typical %g, largest %g; huge (over 64x typical, tested on their own): %zu\n",
              shape.typical_radius, shape.largest_radius, shape.huge_spheres);
  std::printf("  box without the huge spheres: (%g, %g, %g) to (%g, %g, %g)\n", shape.box_lo[0], shape.box_lo[1],
              shape.box_lo[2], shape.box_hi[0], shape.box_hi[1], shape.box_hi[2]);
  std::printf("  shadow grids: %zu cells, %.1f spheres per non-empty cell, at most %zu\n", shape.grid_cells,
              shape.grid_mean_list, shape.grid_longest_list);
  std::printf("  the scene's view: brute force's tile culling keeps %.3g spheres a tile (auto: the BVH where the\n"
              "    spheres besides the huge outnumber that over 1000 to one: %.0f)\n",
              shape.listed_per_tile,
              shape.listed_per_tile > 0 ? double(shape.spheres - shape.huge_spheres) / shape.listed_per_tile : 0.0);
  std::printf("  accel auto: renders %s, ray streams %s, one-origin streams %s (%zu spheres besides the huge "
              "against %zu, %zu and %zu)\n",
              shape.render_uses_bvh ? "bvh" : "brute", shape.stream_uses_bvh ? "bvh" : "brute",
              shape.one_origin_stream_uses_bvh ? "bvh" : "brute", shape.spheres - shape.huge_spheres, bvh_crossover(),
              bvh_stream_crossover(), bvh_one_origin_stream_crossover());
  return kExitOk;
}

}  // namespace

int run_info(const Args& args) {
  std::string scene_path, scene_name;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: raypack info [SCENE.json | --scene NAME]\n\nPrints the CPU, the SIMD paths it supports, the path\n"
                  "auto-dispatch chooses (honouring RAYPACK_ISA), and the versions; with a scene,\n"
                  "also its shape (sizes, box, shadow-grid occupancy) and what Accel::Auto picks.\n");
      return kExitOk;
    }
    if (a == "--scene" && i + 1 < args.size()) {
      scene_name = args[++i];
    } else if (!a.empty() && a[0] != '-' && scene_path.empty()) {
      scene_path = a;
    } else {
      std::fprintf(stderr, "raypack info: unknown option '%s'\n", a.c_str());
      return kExitBadInput;
    }
  }
  std::printf("raypack %s (xsimd %s)\n", version(), xsimd_version());
  std::printf("cpu: %s\n", cpu_name().c_str());
  std::printf("paths:\n");
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
    std::printf("  %-7s %2u lanes  %s\n", isa_name(isa), isa_width(isa),
                isa_supported(isa) ? "supported" : "not supported by this CPU/OS");
  std::printf("best: %s\n", isa_name(best_isa()));
  const char* env = std::getenv("RAYPACK_ISA");
  Isa chosen;
  const Status s = resolve_isa(Isa::Auto, &chosen);
  if (!s.ok()) {
    std::printf("auto: error: %s\n", s.message.c_str());
    return kExitBadInput;
  }
  std::printf("auto: %s%s%s%s\n", isa_name(chosen), env ? " (RAYPACK_ISA=" : " (RAYPACK_ISA unset)",
              env ? env : "", env ? ")" : "");
  std::printf("accel auto: renders use the BVH above %zu spheres on this path (scalar: %zu), brute force up to it\n",
              bvh_crossover(), bvh_crossover(Isa::Scalar));
  std::printf("accel auto: ray streams use the BVH above %zu spheres on this path (scalar: %zu), streams from one "
              "origin above %zu (scalar: %zu)\n",
              bvh_stream_crossover(), bvh_stream_crossover(Isa::Scalar), bvh_one_origin_stream_crossover(),
              bvh_one_origin_stream_crossover(Isa::Scalar));
  std::printf("accel auto: huge spheres (radius over 64x the typical) do not count\n");
  if (!scene_path.empty() || !scene_name.empty()) return print_shape(scene_path, scene_name);
  return kExitOk;
}

}  // namespace raypack::tools
