// The BVH build: the same tree, byte for byte, for any number of build
// threads, and within the memory bound of 64 bytes a sphere. The tree is read
// through Scene::data() (kernel/src/scene.hpp), the layout the kernels see.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "scene.hpp"
#include "scenes/scene_desc.hpp"
#include "test_support.hpp"

namespace raypack::testing {
namespace {

/// The scene built in one add_spheres call and committed on `threads` threads.
Scene committed(const tools::SceneDesc& desc, unsigned threads) {
  std::vector<float> soa[4];
  for (const Sphere& s : desc.spheres)
    soa[0].push_back(s.center[0]), soa[1].push_back(s.center[1]), soa[2].push_back(s.center[2]),
        soa[3].push_back(s.radius);
  Scene scene;
  EXPECT_TRUE(scene.add_spheres(desc.spheres.size(), soa[0].data(), soa[1].data(), soa[2].data(), soa[3].data()).ok());
  EXPECT_TRUE(scene.commit(threads).ok());
  return scene;
}

/// Whether two arrays hold the same bytes (floats compared as bits: -0 is not
/// +0, and a NaN equals itself).
template <class Array>
bool same_bytes(const Array& a, const Array& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

/// Every byte the kernels read: nodes, every leaf row (padding included),
/// the root box and the depth.
void expect_same_tree(const detail::Bvh& a, const detail::Bvh& b, const std::string& what) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size()) << what;
  ASSERT_EQ(a.spheres.count, b.spheres.count) << what;
  EXPECT_EQ(a.depth, b.depth) << what;
  EXPECT_TRUE(same_bytes(a.nodes, b.nodes)) << what << ": nodes";
  EXPECT_TRUE(same_bytes(a.spheres.id, b.spheres.id)) << what << ": id row";
  EXPECT_TRUE(same_bytes(a.spheres.cx, b.spheres.cx)) << what << ": cx row";
  EXPECT_TRUE(same_bytes(a.spheres.cy, b.spheres.cy)) << what << ": cy row";
  EXPECT_TRUE(same_bytes(a.spheres.cz, b.spheres.cz)) << what << ": cz row";
  EXPECT_TRUE(same_bytes(a.spheres.radius, b.spheres.radius)) << what << ": radius row";
  EXPECT_TRUE(same_bytes(a.spheres.radius2, b.spheres.radius2)) << what << ": radius2 row";
  EXPECT_EQ(std::memcmp(a.root_lo, b.root_lo, sizeof a.root_lo), 0) << what << ": root_lo";
  EXPECT_EQ(std::memcmp(a.root_hi, b.root_hi, sizeof a.root_hi), 0) << what << ": root_hi";
}

// expect_same_tree itself: a copy of a tree with one bit changed anywhere it
// compares is reported, each row on its own.
TEST(BvhBuild, SameTreeCheckSeesEveryRow) {
  tools::SceneDesc desc;
  ASSERT_TRUE(tools::builtin_scene("random-500", 3, &desc));
  const Scene scene = committed(desc, 1);
  const detail::Bvh& tree = *scene.data().bvh;
  EXPECT_NO_FATAL_FAILURE(expect_same_tree(tree, tree, "itself"));
  const auto flip = [](auto& array, std::size_t at) {
    unsigned char* byte = reinterpret_cast<unsigned char*>(array.data() + at);
    byte[0] ^= 1u;
  };
  const std::size_t last = tree.spheres.count - 1;
  using Change = void (*)(detail::Bvh&, std::size_t);
  const Change changes[] = {
      [](detail::Bvh& t, std::size_t) { t.nodes[0].hi_y[0] = std::nextafter(t.nodes[0].hi_y[0], 1e30f); },
      [](detail::Bvh& t, std::size_t k) { std::swap(t.spheres.id[0], t.spheres.id[k]); },
      [](detail::Bvh& t, std::size_t k) { t.spheres.cx[k] = -t.spheres.cx[k]; },
      [](detail::Bvh& t, std::size_t k) { t.spheres.cy[k] = std::nextafter(t.spheres.cy[k], 1e30f); },
      [](detail::Bvh& t, std::size_t k) { t.spheres.cz[k] = std::nextafter(t.spheres.cz[k], 1e30f); },
      [](detail::Bvh& t, std::size_t k) { t.spheres.radius[k] = std::nextafter(t.spheres.radius[k], 1e30f); },
      [](detail::Bvh& t, std::size_t k) { t.spheres.radius2[k] = std::nextafter(t.spheres.radius2[k], 1e30f); },
      [](detail::Bvh& t, std::size_t) { t.root_lo[2] = std::nextafter(t.root_lo[2], -1e30f); },
      [](detail::Bvh& t, std::size_t) { ++t.depth; },
  };
  for (const Change change : changes) {
    detail::Bvh other = tree;
    change(other, last);
    EXPECT_NONFATAL_FAILURE(expect_same_tree(tree, other, "changed"), "changed");
  }
  detail::Bvh padded = tree;  // the padding after the last sphere is read as a full-width load
  flip(padded.spheres.cx, tree.spheres.count);
  EXPECT_NONFATAL_FAILURE(expect_same_tree(tree, padded, "padding"), "padding");
}

TEST(BvhBuild, SameTreeForAnyThreadCount) {
  // 300,000 spheres: with several threads the top ranges are binned and
  // partitioned in blocks (kernel/src/bvh/build.cpp, kBlockedRange).
  for (std::size_t n : {1u, 9u, 70u, 5000u, 60000u, 300000u}) {
    tools::SceneDesc desc;
    ASSERT_TRUE(tools::builtin_scene("random-" + std::to_string(n), 3, &desc));
    const Scene one = committed(desc, 1);
    ASSERT_NE(one.data().bvh, nullptr);
    EXPECT_GT(one.data().bvh->nodes.size(), 0u);
    for (unsigned threads : {0u, 2u, 3u, 8u, 64u}) {
      const Scene many = committed(desc, threads);
      ASSERT_NE(many.data().bvh, nullptr);
      expect_same_tree(*one.data().bvh, *many.data().bvh,
                       desc.name + ", " + std::to_string(threads) + " threads against 1");
    }
  }
}

// A range a million million million times longer than it is thick: the
// SAH's areas must not underflow to 0 (every split would cost the same, and
// the tree would go 17 levels deep with one sphere a leaf; it is 6).
TEST(BvhBuild, ThinLineSceneKeepsItsSah) {
  const std::size_t n = 300000;
  std::vector<float> cx(n), cy(n, 0.f), cz(n, 0.f), radius(n, 1e-18f);
  for (std::size_t i = 0; i < n; ++i) cx[i] = -1e30f + 2e30f * float((i * 7919) % n) / float(n);
  Scene scene;
  ASSERT_TRUE(scene.add_spheres(n, cx.data(), cy.data(), cz.data(), radius.data()).ok());
  ASSERT_TRUE(scene.commit(1).ok());
  const detail::Bvh& bvh = *scene.data().bvh;
  EXPECT_LE(bvh.depth, 8u);
  EXPECT_EQ(bvh.spheres.count, n);
}

// Two spheres whose box is infinite (a centre at the largest float: the
// outward-rounded c + r is inf), so every split cost is NaN. No split is
// taken whose cost is not a number: the root holds them as one leaf of two.
TEST(BvhBuild, NoSplitWithoutAFiniteCost) {
  const float cx[2] = {3.4028235e38f, 0.f}, cy[2] = {0.f, 0.f}, cz[2] = {0.f, 0.f}, radius[2] = {1.f, 1.f};
  Scene scene;
  ASSERT_TRUE(scene.add_spheres(2, cx, cy, cz, radius).ok());
  ASSERT_TRUE(scene.commit(1).ok());
  const detail::Bvh& bvh = *scene.data().bvh;
  ASSERT_EQ(bvh.nodes.size(), 1u);
  ASSERT_EQ(bvh.nodes[0].count, 1u);
  const uint32_t ref = bvh.nodes[0].child[0];
  ASSERT_TRUE(detail::BvhRef::is_leaf(ref));
  EXPECT_EQ(detail::BvhRef::count(ref), 2u);
}

TEST(BvhBuild, EverySphereOnceInTheLeaves) {
  tools::SceneDesc desc;
  ASSERT_TRUE(tools::builtin_scene("random-20000", 5, &desc));
  const Scene scene = committed(desc, 0);
  const detail::Bvh& bvh = *scene.data().bvh;
  std::vector<int> seen(desc.spheres.size(), 0);
  ASSERT_EQ(bvh.spheres.count, desc.spheres.size());
  for (std::size_t j = 0; j < bvh.spheres.count; ++j) {
    const int32_t id = bvh.spheres.id[j];
    ASSERT_GE(id, 0);
    ASSERT_LT(std::size_t(id), seen.size());
    ++seen[std::size_t(id)];
    // The leaf rows hold that sphere's floats.
    EXPECT_EQ(bvh.spheres.cx[j], desc.spheres[std::size_t(id)].center[0]);
    EXPECT_EQ(bvh.spheres.radius[j], desc.spheres[std::size_t(id)].radius);
  }
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "sphere " << i;
  // Every leaf reference points inside the sphere array, every node reference inside the node array.
  for (const detail::BvhNode& node : bvh.nodes)
    for (uint32_t c = 0; c < node.count; ++c) {
      const uint32_t ref = node.child[c];
      if (detail::BvhRef::is_leaf(ref)) {
        EXPECT_LE(detail::BvhRef::first(ref) + detail::BvhRef::count(ref), bvh.spheres.count);
      } else {
        EXPECT_GT(ref, 0u);
        EXPECT_LT(ref, bvh.nodes.size());
      }
    }
}

TEST(BvhBuild, AtMost64BytesASphere) {
  tools::SceneDesc desc;
  ASSERT_TRUE(tools::builtin_scene("random-200000", 1, &desc));
  const Scene scene = committed(desc, 0);
  const double per_sphere = double(scene.accel_bytes()) / double(desc.spheres.size());
  EXPECT_GT(per_sphere, 32.0);  // at least the leaf copy of each sphere: the figure is real
  EXPECT_LE(per_sphere, 64.0);
}

}  // namespace
}  // namespace raypack::testing
