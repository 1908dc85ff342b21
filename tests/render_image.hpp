// The one way tests render an image: a float RGB buffer through the public
// API, failing the test if the render fails or ran on another path.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "raypack/raypack.hpp"

namespace raypack::testing {

/// Renders with the given path and options; the image has width*height*3 floats.
inline std::vector<float> render_image(const Scene& scene, const Camera& camera, const RenderOptions& options) {
  std::vector<float> rgb(std::size_t(camera.width) * camera.height * 3, -1.f);
  RenderStats stats;
  const Status s = render(scene, camera, options, rgb.data(), &stats);
  EXPECT_TRUE(s.ok()) << s.message;
  if (s.ok() && options.isa != Isa::Auto) {
    EXPECT_EQ(stats.isa, options.isa);
  }
  return rgb;
}

}  // namespace raypack::testing
