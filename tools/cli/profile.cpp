// `raypack profile`: where a render's time goes, stage by stage and ISA by
// ISA, with SIMD over scalar per stage (tools/profile/stage_profile.hpp).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../profile/stage_profile.hpp"
#include "render_args.hpp"
#include "commands.hpp"
#include "raypack/profile.hpp"

namespace raypack::tools {
namespace {

void profile_usage(FILE* out) {
  std::fprintf(out,
               "usage: raypack profile [SCENE.json] [--scene NAME] [options]\n"
               "\n"
               "Times every stage of a render per primary ray, in ns and TSC ticks, on each ISA,\n"
               "with SIMD over scalar per stage and for the whole render. Each stage is the\n"
               "difference of the medians of two renders: the one cut after it and the one cut\n"
               "before it (the production kernel, cut at compile time; see docs/profiling.md).\n"
               "\n"
               "  SCENE.json           a scene file, or\n"
               "  --scene NAME         a built-in scene: %s (default: default)\n"
               "  --isa I              all|scalar|avx2|avx512|auto (default all: scalar and every SIMD path the CPU has)\n"
               "  --method M           stable|naive|geometric|precise (default stable)\n"
               "  --shading S          lambert|facing (default lambert)\n"
               "  --no-shadows         no occlusion rays\n"
               "  --accel A            brute|bvh|auto (default auto)\n"
               "  --threads N          worker threads (default 1: time per core; counters need 1)\n"
               "  --rounds N           timed rounds, each rendering every cut once (default 15)\n"
               "  --width W, --height H  image size (default: the scene's)\n"
               "  --seed S             seed of random-N and points-N (default 1)\n"
               "  --json FILE          also write the profile as JSON\n",
               builtin_scene_names());
}

int bad(const std::string& message) {
  std::fprintf(stderr, "raypack profile: %s\n", message.c_str());
  return kExitBadInput;
}

/// "12.3x" or "-" when either side is too small to divide.
std::string ratio(double scalar, double simd) {
  if (!(simd > 1e-3) || !(scalar > 1e-3)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1fx", scalar / simd);
  return buf;
}

void print_table(const std::vector<StageProfile>& profiles) {
  const bool counters = !profiles.empty() && profiles[0].counters;
  std::printf("%-20s", "stage");
  for (const StageProfile& p : profiles)
    std::printf(counters ? " %27s" : " %17s", isa_name(p.isa));
  const bool have_scalar = !profiles.empty() && profiles[0].isa == Isa::Scalar;
  if (have_scalar)
    for (std::size_t i = 1; i < profiles.size(); ++i) std::printf(" %8s", isa_name(profiles[i].isa));
  std::printf("\n%-20s", "");
  for (std::size_t i = 0; i < profiles.size(); ++i)
    std::printf(counters ? " %8s %8s %5s %4s" : " %8s %8s", "ns/ray", "TSC/ray", "ins", "IPC");
  if (have_scalar)
    for (std::size_t i = 1; i < profiles.size(); ++i) std::printf(" %8s", "/scalar");
  std::printf("\n");
  auto row = [&](const char* name, auto cost_of) {
    std::printf("%-20s", name);
    for (const StageProfile& p : profiles) {
      const StageCost c = cost_of(p);
      std::printf(" %8.2f %8.1f", c.ns, c.tsc);
      if (counters) {
        const double ipc = c.cycles > 0.5 ? c.instructions / c.cycles : NAN;
        std::printf(" %5.0f %4.1f", c.instructions, ipc);
      }
    }
    if (have_scalar)
      for (std::size_t i = 1; i < profiles.size(); ++i)
        std::printf(" %8s", ratio(cost_of(profiles[0]).ns, cost_of(profiles[i]).ns).c_str());
    std::printf("\n");
  };
  for (int k = 0; k < kRenderStageCount; ++k)
    row(stage_name(RenderStage(k)), [k](const StageProfile& p) { return p.stage[k]; });
  row("whole render", [](const StageProfile& p) { return p.total; });
  std::printf("%-20s", "Mrays/s primary");
  for (const StageProfile& p : profiles)
    std::printf(counters ? " %27.1f" : " %17.1f", p.total.ns > 0 ? 1e3 / p.total.ns : 0.0);
  std::printf("\n%-20s", "TSC per 16 rays");
  for (const StageProfile& p : profiles) std::printf(counters ? " %27.0f" : " %17.0f", p.total.tsc * 16);
  std::printf("\n");
}

nlohmann::json stage_json(const StageCost& c, bool counters) {
  nlohmann::json j = {{"ns_per_ray", c.ns}, {"tsc_per_ray", c.tsc}};
  if (counters) {
    j["instructions_per_ray"] = c.instructions;
    j["ipc"] = c.cycles > 0.5 ? c.instructions / c.cycles : 0.0;
  }
  return j;
}

}  // namespace

int run_profile(const Args& args) {
  std::string json_path, isa_arg = "all", error;
  unsigned long rounds = 15;
  SceneChoice choice;
  RenderOptions options;
  options.threads = 1;
  for (ArgCursor cursor(args); cursor.next();) {
    const std::string& a = cursor.arg();
    if (a == "--help" || a == "-h") {
      profile_usage(stdout);
      return kExitOk;
    } else if (a == "--json") {
      if (!cursor.value(&json_path) || json_path.empty()) return bad("--json needs a file name");
    } else if (a == "--rounds") {
      if (!cursor.count(1, 1000, &rounds, &error)) return bad(error);
    } else if (a == "--isa") {
      Isa parsed;
      if (!cursor.value(&isa_arg) || (isa_arg != "all" && !parse_isa(isa_arg, &parsed)))
        return bad("--isa must be all, scalar, avx2, avx512 or auto, got '" + isa_arg + "'");
    } else if (!take_render_option(cursor, &choice, &options, &error)) {
      return bad(error);
    }
  }
  if (!scene_choice_clear(choice, &error)) return bad(error);

  std::vector<Isa> isas;
  if (isa_arg == "all") {
    for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
      if (isa_supported(isa)) isas.push_back(isa);
  } else {
    Isa isa = Isa::Auto;
    parse_isa(isa_arg, &isa);
    Isa chosen;
    if (Status s = resolve_isa(isa, &chosen); !s.ok()) return bad(s.message);
    isas.push_back(chosen);
  }

  SceneDesc desc;
  if (!load_chosen_scene(choice, &desc, &error)) return bad(error);
  Scene scene;
  if (Status s = build_scene(desc, &scene); !s.ok()) return bad(s.message);

  std::vector<StageProfile> profiles;
  for (Isa isa : isas) {
    options.isa = isa;
    StageProfile p;
    if (Status s = profile_stages(scene, desc.camera, options, unsigned(rounds), &p); !s.ok()) {
      std::fprintf(stderr, "raypack profile: %s\n", s.message.c_str());
      return s.code == StatusCode::InvalidArgument ? kExitBadInput : kExitFailure;
    }
    profiles.push_back(p);
  }

  const StageProfile& first = profiles.front();
  std::printf("profile: %s, %zu spheres, %zu lights, %ux%u, %s%s, %s, accel %s, %u thread%s, median of %lu rounds\n",
              desc.name.c_str(), scene.sphere_count(), scene.light_count(), desc.camera.width, desc.camera.height,
              method_name(options.method), options.shadows ? "" : " (no shadows)",
              options.shading == Shading::Facing ? "facing ratio" : "lambert", accel_name(options.accel), options.threads,
              options.threads == 1 ? "" : "s", rounds);
  std::printf("  primary %llu rays, shadow %llu rays; TSC %.3f GHz (TSC/ray = ns/ray x that rate)\n",
              (unsigned long long)first.primary_rays, (unsigned long long)first.shadow_rays, first.tsc_ghz);
  if (first.counters)
    std::printf("  counters: %s (ins = instructions per ray)\n", first.counters_note.c_str());
  else
    std::printf("  hardware counters: none (%s); instructions per ray and IPC left out\n",
                first.counters_note.c_str());
  std::printf("  each stage = median of the render cut after it - median of the render cut before it; timed by %s\n\n",
              first.cpu_time ? "the thread's CPU time (setup in tile culling)" : "wall time");
  print_table(profiles);

  if (!json_path.empty()) {
    nlohmann::json j;
    j["scene"] = desc.name;
    j["spheres"] = scene.sphere_count();
    j["lights"] = scene.light_count();
    j["width"] = desc.camera.width;
    j["height"] = desc.camera.height;
    j["method"] = method_name(options.method);
    j["accel"] = accel_name(options.accel);
    j["threads"] = options.threads;
    j["rounds"] = rounds;
    j["tsc_ghz"] = first.tsc_ghz;
    j["counters"] = first.counters;
    j["counters_note"] = first.counters_note;
    j["cpu"] = cpu_name();
    j["raypack_version"] = version();
    for (const StageProfile& p : profiles) {
      nlohmann::json& isa = j["isas"][isa_name(p.isa)];
      isa["primary_rays"] = p.primary_rays;
      isa["shadow_rays"] = p.shadow_rays;
      for (int k = 0; k < kRenderStageCount; ++k)
        isa["stages"][stage_key(RenderStage(k))] = stage_json(p.stage[k], p.counters);
      isa["total"] = stage_json(p.total, p.counters);
    }
    std::ofstream out(json_path);
    out << j.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "raypack profile: cannot write %s\n", json_path.c_str());
      return kExitFailure;
    }
    std::printf("\nwrote %s\n", json_path.c_str());
  }
  return kExitOk;
}

}  // namespace raypack::tools
