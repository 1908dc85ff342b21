// Image agreement with stated tolerances, and the deliberate perturbation
// that proves a wrong image is caught.
#include "image_check.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace raypack::bench {

std::size_t Image::hit_count() const {
  std::size_t n = 0;
  for (uint8_t h : hit) n += h != 0;
  return n;
}

CheckResult compare_images(const Image& ref, const Image& img) {
  std::ostringstream m;
  if (ref.width != img.width || ref.height != img.height || ref.rgb.size() != img.rgb.size()) {
    m << "image is " << img.width << "x" << img.height << ", reference " << ref.width << "x" << ref.height;
    return {false, m.str()};
  }
  const std::size_t pixels = std::size_t(ref.width) * ref.height;
  if (!ref.hit.empty() && !img.hit.empty()) {
    const double ref_hits = double(ref.hit_count()), img_hits = double(img.hit_count());
    const double allowed = std::fmax(1.0, kMaxHitFraction * double(pixels));
    if (std::fabs(ref_hits - img_hits) > allowed) {
      m << "hit count " << img_hits << " vs reference " << ref_hits << " (allowed difference " << allowed << ")";
      return {false, m.str()};
    }
    m << "hits " << img_hits << "/" << ref_hits << "; ";
  }
  std::size_t differing = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < pixels; ++i) {
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      const float r = ref.rgb[i * 3 + c], v = img.rgb[i * 3 + c];
      const float d = std::fabs(r - v);
      // A NaN in either image fails the pixel (!(d <= tol) is true for NaN).
      if (!(d <= kAbsTolerance + kRelTolerance * std::fabs(r))) differs = true;
      if (d > worst || std::isnan(d)) worst = std::isnan(d) ? INFINITY : d;
    }
    differing += differs;
  }
  const double fraction = double(differing) / double(pixels);
  m << differing << " of " << pixels << " pixels differ (" << fraction * 100.0 << "%, allowed "
    << kMaxDifferingFraction * 100.0 << "%), worst channel difference " << worst;
  return {fraction <= kMaxDifferingFraction, m.str()};
}

CheckResult compare_flags(const std::vector<uint8_t>& ref, const std::vector<uint8_t>& flags) {
  std::ostringstream m;
  if (ref.size() != flags.size()) {
    m << flags.size() << " results for " << ref.size() << " rays";
    return {false, m.str()};
  }
  std::size_t disagree = 0, set = 0, ref_set = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    disagree += (ref[i] != 0) != (flags[i] != 0);
    set += flags[i] != 0;
    ref_set += ref[i] != 0;
  }
  const double allowed = std::fmax(1.0, kMaxHitFraction * double(ref.size()));
  m << set << " of " << ref.size() << " rays hit (reference " << ref_set << "), " << disagree
    << " disagree (allowed " << allowed << ")";
  return {double(disagree) <= allowed, m.str()};
}

namespace {

std::string perturb_spec() {
  const char* v = std::getenv("RAYPACK_BENCH_PERTURB");
  return v != nullptr ? v : "";
}

}  // namespace

bool perturb_pixels(const std::string& path) { return perturb_spec() == path || perturb_spec() == path + ":block"; }
bool perturb_hits(const std::string& path) { return perturb_spec() == path + ":hits"; }

void apply_pixel_perturbation(const std::string& path, Image* image) {
  if (!perturb_pixels(path)) return;
  if (perturb_spec() == path + ":block") {
    // A 64x64 block, 0.52% of a 1024x768 image: just over the allowed 0.2%.
    for (uint32_t y = 0; y < 64 && y < image->height; ++y)
      for (uint32_t x = 0; x < 64 && x < image->width; ++x)
        for (int c = 0; c < 3; ++c) image->rgb[(std::size_t(y) * image->width + x) * 3 + c] += 0.05f;
    return;
  }
  for (float& v : image->rgb) v = v * 1.05f + 1e-2f;
}

}  // namespace raypack::bench
