// `raypack render`: a JSON or built-in scene to PNG/PFM, with rays per second.
#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include <unistd.h>

#include "../image/image_file.hpp"
#include "render_args.hpp"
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
               "  --accel A            brute|bvh|auto (default auto: BVH above a measured sphere count or for a view mostly of sky)\n"
               "  --threads N          worker threads (default 0: all cores)\n"
               "  --repeat N           render N times, report the median time (default 1)\n"
               "  --seed S             seed of random-N and points-N (default 1)\n",
               builtin_scene_names());
}

int bad(const std::string& message) {
  std::fprintf(stderr, "raypack render: %s\n", message.c_str());
  return kExitBadInput;
}

}  // namespace

int run_render(const Args& args) {
  std::string output, error;
  bool no_output = false;
  unsigned long repeat = 1;
  SceneChoice choice;
  RenderOptions options;
  for (ArgCursor cursor(args); cursor.next();) {
    const std::string& a = cursor.arg();
    std::string v;
    if (a == "--help" || a == "-h") {
      render_usage(stdout);
      return kExitOk;
    } else if (a == "-o" || a == "--output") {
      if (!cursor.value(&output)) return bad(a + " needs a file name");
    } else if (a == "--no-output") {
      no_output = true;
    } else if (a == "--repeat") {
      if (!cursor.count(1, 1000, &repeat, &error)) return bad(error);
    } else if (a == "--isa") {
      if (!cursor.value(&v) || !parse_isa(v, &options.isa))
        return bad("--isa must be scalar, avx2, avx512 or auto, got '" + v + "'");
    } else if (!take_render_option(cursor, &choice, &options, &error)) {
      return bad(error);
    }
  }
  if (!scene_choice_clear(choice, &error)) return bad(error);
  if (output.empty() && !no_output) return bad("no output file: give -o OUT.png (or --no-output)");
  if (!output.empty() && !supported_image_path(output)) return bad(output + ": unknown image type (use .png or .pfm)");

  SceneDesc desc;
  if (!load_chosen_scene(choice, &desc, &error)) return bad(error);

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
