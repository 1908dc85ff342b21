// The short and full suites: which scenes, methods and thread counts run.
#include "suite.hpp"

namespace raypack::bench {
namespace {

SuiteConfig g_suite = make_suite(SuiteSize::Short);

}  // namespace

SuiteConfig make_suite(SuiteSize size) {
  SuiteConfig c;
  c.size = size;
  c.thread_counts = {1};
  if (all_cores() > 1) c.thread_counts.push_back(all_cores());
  if (size == SuiteSize::Short) {
    c.render_scenes = {"random-1", "random-64", "points-512", "default"};
    c.method_scenes = {"default"};
    c.stream_scenes = {"random-256"};
    c.build_scenes = {"random-65536", "random-1048576"};
    c.zoo_scenes = {"rtiow-1024", "rtiow-bare-1024", "planet-1024"};
    c.max_frame_seconds = 3.0;
  } else {
    // 65,536 spheres and more run through the BVH (raypack's and Embree's);
    // brute force is O(spheres) and is marked "needs BVH" where it does not fit.
    // Ten million spheres (render only): the build alone takes seconds, so
    // only the full suite runs it.
    c.render_scenes = {"random-1",       "random-8",        "random-64",  "random-256",
                       "random-512",     "random-4096",     "random-65536", "random-1048576",
                       "random-10000000", "points-512",     "default"};
    c.method_scenes = {"random-64", "random-256", "points-512", "default"};
    c.stream_scenes = {"random-1",   "random-8",    "random-64",   "random-256",
                       "random-512", "random-4096", "random-65536"};
    c.build_scenes = {"random-4096", "random-65536", "random-1048576"};
    // Each shape of the zoo from 500 spheres to a million; rtiow's sizes are
    // squares (its grid's side is the root), 484 being the book's own scene.
    for (const char* shape : {"rtiow-", "rtiow-bare-", "planet-", "clusters-", "line-", "overlap-", "radii-"})
      for (const char* n : {"484", "6400", "57600", "1000000"}) c.zoo_scenes.push_back(std::string(shape) + n);
    c.max_frame_seconds = 12.0;
  }
  return c;
}

const SuiteConfig& suite() { return g_suite; }
void set_suite(const SuiteConfig& config) { g_suite = config; }

unsigned all_cores() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : n;
}

std::string bench_name(const std::string& family, const std::string& impl, const std::string& variant,
                       const std::string& scene, unsigned threads) {
  return family + "/" + impl + "/" + variant + "/" + scene + "/threads:" + std::to_string(threads);
}

double estimated_seconds(double rays, double spheres, double tests_per_second) {
  return rays * spheres / tests_per_second;
}

}  // namespace raypack::bench
