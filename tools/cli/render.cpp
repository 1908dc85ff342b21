// `raypack render`: a JSON or built-in scene to PNG/PFM, with rays per second.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include <unistd.h>

#include "../image/image_file.hpp"
#include "../scenes/scene_file.hpp"
#include "commands.hpp"
#include "raypack/raypack.hpp"

namespace raypack::tools {
namespace {

void render_usage(FILE* out) {
  std::fprintf(out,
               "usage: raypack render [SCENE.json] [--scene NAME] -o OUT.png|OUT.pfm [options]\n"
               "\n"
               "  SCENE.json           a scene file (see docs/command.md), or\n"
               "  --scene NAME         a built-in scene: %s (default: default)\n"
               "  -o, --output FILE    .png (sRGB 8-bit) or .pfm (linear float); omit with --no-output\n"
               "  --no-output          render and report speed only\n"
               "  --width W, --height H  image size (default: the scene's, 1024x768 for built-ins)\n"
               "  --isa I              scalar|avx2|avx512|auto (default auto; RAYPACK_ISA overrides auto)\n"
               "  --method M           stable|naive|geometric|precise (default stable)\n"
               "  --shading S          lambert|facing (default lambert)\n"
               "  --no-shadows         no occlusion rays\n"
               "  --accel A            brute|bvh|auto (default auto: BVH above a measured sphere count)\n"
               "  --threads N          worker threads (default 0: all cores)\n"
               "  --repeat N           render N times, report the median time (default 1)\n"
               "  --seed S             seed of random-N and points-N (default 1)\n",
               builtin_scene_names());
}

bool parse_uint(const std::string& s, unsigned long max, unsigned long* out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 10) return false;
  *out = std::strtoul(s.c_str(), nullptr, 10);
  return *out <= max;
}

int bad(const std::string& message) {
  std::fprintf(stderr, "raypack render: %s\n", message.c_str());
  return kExitBadInput;
}

}  // namespace

int run_render(const Args& args) {
  std::string scene_path, scene_name, output;
  bool no_output = false;
  unsigned long width = 0, height = 0, threads = 0, repeat = 1, seed = 1;
  RenderOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) return false;
      *out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      render_usage(stdout);
      return kExitOk;
    } else if (a == "-o" || a == "--output") {
      if (!value(&output)) return bad(a + " needs a file name");
    } else if (a == "--no-output") {
      no_output = true;
    } else if (a == "--scene") {
      if (!value(&scene_name)) return bad("--scene needs a name");
    } else if (a == "--width" || a == "--height" || a == "--threads" || a == "--repeat" || a == "--seed") {
      unsigned long* target = a == "--width" ? &width : a == "--height" ? &height : a == "--threads" ? &threads
                              : a == "--repeat" ? &repeat : &seed;
      const unsigned long max = a == "--threads" ? 1024 : a == "--repeat" ? 1000 : a == "--seed" ? 4294967295ul : 65536;
      const unsigned long min = a == "--threads" || a == "--seed" ? 0 : 1;
      if (!value(&v) || !parse_uint(v, max, target) || *target < min)
        return bad(a + " needs an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" + v + "'");
    } else if (a == "--isa") {
      if (!value(&v) || !parse_isa(v, &options.isa)) return bad("--isa must be scalar, avx2, avx512 or auto, got '" + v + "'");
    } else if (a == "--method") {
      if (!value(&v) || !parse_method(v, &options.method))
        return bad("--method must be stable, naive, geometric or precise, got '" + v + "'");
    } else if (a == "--shading") {
      if (!value(&v) || (v != "lambert" && v != "facing")) return bad("--shading must be lambert or facing, got '" + v + "'");
      options.shading = v == "facing" ? Shading::Facing : Shading::Lambert;
    } else if (a == "--accel") {
      if (!value(&v) || !parse_accel(v, &options.accel)) return bad("--accel must be brute, bvh or auto, got '" + v + "'");
    } else if (a == "--no-shadows") {
      options.shadows = false;
    } else if (!a.empty() && a[0] == '-') {
      return bad("unknown option '" + a + "' (see --help)");
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      return bad("more than one scene file given ('" + scene_path + "', '" + a + "')");
    }
  }
  if (!scene_path.empty() && !scene_name.empty()) return bad("give a scene file or --scene, not both");
  if (output.empty() && !no_output) return bad("no output file: give -o OUT.png (or --no-output)");
  if (!output.empty() && !supported_image_path(output)) return bad(output + ": unknown image type (use .png or .pfm)");
  options.threads = unsigned(threads);

  SceneDesc desc;
  std::string error;
  if (!scene_path.empty()) {
    if (!load_scene_file(scene_path, &desc, &error)) return bad(error);
  } else if (!builtin_scene(scene_name.empty() ? "default" : scene_name, seed, &desc)) {
    return bad("unknown scene '" + scene_name + "' (built-in: " + builtin_scene_names() + ")");
  }
  if (width) desc.camera.width = uint32_t(width);
  if (height) desc.camera.height = uint32_t(height);

  Scene scene;
  if (Status s = build_scene(desc, &scene); !s.ok()) return bad(s.message);
  std::vector<float> rgb;
  try {
    rgb.resize(std::size_t(desc.camera.width) * desc.camera.height * 3);
  } catch (const std::bad_alloc&) {
    return bad("out of memory for a " + std::to_string(desc.camera.width) + "x" + std::to_string(desc.camera.height) + " image");
  }
  std::vector<double> seconds;
  RenderStats stats;
  for (unsigned long r = 0; r < repeat; ++r) {
    if (Status s = render(scene, desc.camera, options, rgb.data(), &stats); !s.ok()) return bad(s.message);
    seconds.push_back(stats.seconds);
    if (repeat > 4 && isatty(2)) std::fprintf(stderr, "  render %lu/%lu\r", r + 1, repeat);
  }
  if (repeat > 4 && isatty(2)) std::fprintf(stderr, "%20s\r", "");
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  if (!output.empty() && !write_image(output, rgb.data(), desc.camera.width, desc.camera.height, &error)) {
    std::fprintf(stderr, "raypack render: %s\n", error.c_str());
    return kExitFailure;
  }
  const double total = double(stats.primary_rays + stats.shadow_rays);
  const unsigned threads_used = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  std::printf("%s: %zu spheres, %zu lights, %ux%u, %s/%s%s, %s, %u thread%s\n", desc.name.c_str(),
              scene.sphere_count(), scene.light_count(), desc.camera.width, desc.camera.height,
              isa_name(stats.isa), method_name(options.method), options.shadows ? "" : " (no shadows)",
              options.shading == Shading::Facing ? "facing ratio" : "lambert",
              threads_used, threads_used == 1 ? "" : "s");
  std::printf("  accel %s\n", accel_name(options.accel));
  std::printf("  time %.3f ms (median of %lu)  primary %llu rays  shadow %llu rays\n", median * 1e3, repeat,
              (unsigned long long)stats.primary_rays, (unsigned long long)stats.shadow_rays);
  std::printf("  %.1f Mrays/s primary, %.1f Mrays/s primary+shadow\n", stats.primary_rays / median * 1e-6,
              total / median * 1e-6);
  if (!output.empty()) std::printf("  wrote %s\n", output.c_str());
  return kExitOk;
}

}  // namespace raypack::tools
