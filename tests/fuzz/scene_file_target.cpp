// Fuzz target for the JSON scene loader (tools/scenes/scene_file.cpp): any
// bytes give either an error message or a scene that the library accepts and
// renders to finite pixels on every path.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "fuzz_targets.hpp"
#include "raypack/raypack.hpp"
#include "scenes/scene_file.hpp"

namespace raypack::fuzz {
namespace {

// Keep each input fast: the loader is the target, rendering only proves that
// what it accepted is usable.
constexpr std::size_t kMaxRenderedSpheres = 256;
constexpr uint32_t kMaxSide = 12;

}  // namespace

int scene_file_one_input(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tools::SceneDesc desc;
  std::string error;
  if (!tools::parse_scene_json(text, &desc, &error)) {
    RAYPACK_FUZZ_CHECK(!error.empty(), "rejected without a message");
    return 0;
  }
  // The loader promises to check every value before the kernel sees it, so
  // the library must accept whatever it returns.
  Scene scene;
  const Status built = tools::build_scene(desc, &scene);
  RAYPACK_FUZZ_CHECK(built.ok(), "loader accepted a scene the library rejects: %s", built.message.c_str());
  RAYPACK_FUZZ_CHECK(scene.sphere_count() == desc.spheres.size(), "sphere count changed");
  if (desc.spheres.size() > kMaxRenderedSpheres) return 0;

  Camera cam = desc.camera;
  cam.width = std::min(cam.width, kMaxSide);
  cam.height = std::min(cam.height, kMaxSide);
  std::vector<float> first;
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512}) {
    if (!isa_supported(isa)) continue;
    RenderOptions options;
    options.isa = isa;
    options.threads = 1;
    std::vector<float> rgb(std::size_t(cam.width) * cam.height * 3, -1.f);
    const Status s = render(scene, cam, options, rgb.data());
    if (!s.ok()) {
      // A camera the loader let through may still be degenerate (up parallel
      // to the view): that must be a clear error, the same on every path.
      RAYPACK_FUZZ_CHECK(s.code == StatusCode::InvalidArgument && !s.message.empty(), "render failed: %s",
                         s.message.c_str());
      RAYPACK_FUZZ_CHECK(rgb[0] == -1.f, "a failed render wrote pixels");
      continue;
    }
    for (float v : rgb) RAYPACK_FUZZ_CHECK(std::isfinite(v) && v >= 0.f, "pixel %g", double(v));
    if (first.empty())
      first = rgb;
    else
      for (std::size_t i = 0; i < rgb.size(); ++i)
        RAYPACK_FUZZ_CHECK(first[i] == rgb[i], "%s differs from scalar at %zu: %g vs %g", isa_name(isa), i,
                           double(rgb[i]), double(first[i]));
  }
  return 0;
}

}  // namespace raypack::fuzz
