// Determinism: the same image bit for bit on every run, whatever the thread
// count (and so the order tiles are taken in) and acceleration structure, with
// concurrent renders of one scene, and the same stream hits however a stream
// is cut into calls.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "hardening_support.hpp"
#include "scenes/scene_desc.hpp"

namespace raypack::testing {
namespace {

struct NamedScene {
  const char* name;
  tools::SceneDesc desc;
};

tools::SceneDesc builtin(const char* name, uint64_t seed, uint32_t width, uint32_t height) {
  tools::SceneDesc d;
  EXPECT_TRUE(tools::builtin_scene(name, seed, &d)) << name;
  d.camera.width = width, d.camera.height = height;
  return d;
}

// Sizes that are not multiples of the 16-pixel tile leave partial edge tiles.
std::vector<NamedScene> scenes() {
  std::vector<NamedScene> out;
  for (const char* name : {"default", "random-300", "points-400"}) out.push_back({name, builtin(name, 7, 141, 67)});
  // Several lights, one grazing: more shadow rays per pixel, more ways to differ.
  tools::SceneDesc lit = out[0].desc;
  for (int i = 0; i < 3; ++i) {
    DistantLight l;
    l.direction[0] = float(i) - 1.f, l.direction[1] = -0.2f * float(i + 1), l.direction[2] = 0.7f;
    l.color[1] = 0.5f;
    lit.lights.push_back(l);
  }
  out.push_back({"default-4-lights", lit});
  // Many spheres (BVH and tile culling on) and a dense cloud, at other sizes.
  out.push_back({"default-120x90", builtin("default", 1, 120, 90)});
  out.push_back({"random-4096", builtin("random-4096", 1, 40, 30)});
  out.push_back({"points-512", builtin("points-512", 1, 72, 54)});
  return out;
}

std::vector<float> image_of(const Scene& scene, const Camera& cam, Isa isa, unsigned threads,
                            Accel accel = Accel::Auto) {
  RenderOptions o;
  o.isa = isa, o.threads = threads, o.accel = accel;
  return render_image(scene, cam, o);
}

bool identical(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

class DeterminismTest : public ::testing::TestWithParam<Isa> {};

// Every pixel is computed by the same code whatever thread takes its tile, so
// the image is the same bits on every run, thread count and structure.
TEST_P(DeterminismTest, ImageDoesNotDependOnRunThreadCountOrAccel) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  for (const NamedScene& s : scenes()) {
    SCOPED_TRACE(s.name);
    Scene scene;
    ASSERT_TRUE(tools::build_scene(s.desc, &scene).ok());
    // One thread takes the tiles in row order; more threads take them in an
    // order the scheduler decides, different from run to run.
    const std::vector<float> reference = image_of(scene, s.desc.camera, isa, 1);
    for (int run = 0; run < 3; ++run)
      EXPECT_TRUE(identical(image_of(scene, s.desc.camera, isa, 1), reference)) << "run " << run;
    // Brute force and the BVH give the same image (raypack.hpp promises it).
    for (Accel accel : {Accel::Brute, Accel::Bvh})
      EXPECT_TRUE(identical(image_of(scene, s.desc.camera, isa, 2, accel), reference)) << accel_name(accel);
    for (unsigned threads : {2u, 3u, 5u, 7u, 64u})
      for (int run = 0; run < 2; ++run)
        EXPECT_TRUE(identical(image_of(scene, s.desc.camera, isa, threads), reference))
            << threads << " threads, run " << run;
  }
}

TEST_P(DeterminismTest, ConcurrentRendersOfOneSceneAgree) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  const NamedScene s = scenes()[1];
  Scene scene;
  ASSERT_TRUE(tools::build_scene(s.desc, &scene).ok());
  const std::vector<float> reference = image_of(scene, s.desc.camera, isa, 1);
  std::vector<std::vector<float>> images(4);
  std::vector<std::thread> callers;
  for (std::size_t c = 0; c < images.size(); ++c)
    callers.emplace_back([&, c] { images[c] = image_of(scene, s.desc.camera, isa, unsigned(c + 1)); });
  for (std::thread& t : callers) t.join();
  for (std::size_t c = 0; c < images.size(); ++c) EXPECT_TRUE(identical(images[c], reference)) << "caller " << c;
}

TEST_P(DeterminismTest, StreamHitsDoNotDependOnHowTheStreamIsCut) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  tools::SceneDesc d;
  ASSERT_TRUE(tools::builtin_scene("random-200", 3, &d));
  Scene scene;
  ASSERT_TRUE(tools::build_scene(d, &scene).ok());
  tools::SplitMix64 rng{42};
  Rays rays;
  for (int i = 0; i < 1000; ++i)
    rays.add(ray(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(10, 20), rng.uniform(-0.5f, 0.5f),
                 rng.uniform(-0.5f, 0.5f), -1, rng.uniform(0, 2), rng.uniform(15, 40)));
  for (Method m : kMethods) {
    const Traced whole = trace(scene, isa, m, rays);
    // Odd-sized pieces at unaligned offsets, traced last piece first.
    Traced pieces = whole;
    std::fill(pieces.t.begin(), pieces.t.end(), -1.f);
    std::fill(pieces.sphere.begin(), pieces.sphere.end(), -2);
    std::fill(pieces.occluded.begin(), pieces.occluded.end(), 0xAB);
    std::vector<std::pair<std::size_t, std::size_t>> cuts;
    for (std::size_t begin = 0, len = 1; begin < rays.size(); begin += len, len = len * 3 % 37 + 1)
      cuts.push_back({begin, std::min(len, rays.size() - begin)});
    for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) {
      const auto [begin, len] = *it;
      const RayStream v = rays.view();
      const RayStream part{v.org_x + begin, v.org_y + begin, v.org_z + begin, v.dir_x + begin,
                           v.dir_y + begin, v.dir_z + begin, v.tnear + begin, v.tfar + begin};
      const HitStream h{pieces.t.data() + begin, pieces.sphere.data() + begin, pieces.nx.data() + begin,
                        pieces.ny.data() + begin, pieces.nz.data() + begin};
      ASSERT_TRUE(intersect(scene, isa, m, len, part, h).ok());
      ASSERT_TRUE(occluded(scene, isa, m, len, part, pieces.occluded.data() + begin).ok());
    }
    EXPECT_TRUE(same_bits(whole, pieces)) << method_name(m);
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, DeterminismTest, ::testing::ValuesIn(kAllIsas),
                         IsaName());

}  // namespace
}  // namespace raypack::testing
