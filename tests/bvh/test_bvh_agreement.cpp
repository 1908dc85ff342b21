// The BVH against brute force on random scenes: every method, every ISA,
// camera-like, scattered and parallel rays, and whole rendered images. A
// double-precision reference checks that the agreed hits are real hits.
#include <algorithm>
#include <cmath>

#include "auto_accel.hpp"
#include "bvh_rays.hpp"
#include "camera_frame.hpp"
#include "scene.hpp"
#include "scenes/zoo_scenes.hpp"

namespace raypack::testing {
namespace {

class BvhAgreement : public ::testing::TestWithParam<Isa> {};

void check_scene(const tools::SceneDesc& desc, Isa isa, uint64_t seed) {
  const Scene scene = scene_of(desc);
  const StreamRays camera = camera_like_rays(48, -2.f, 2.f, 7.f, seed);
  const StreamRays scattered = scattered_rays(600, -2.5f, 2.5f, seed + 1);
  const float light[3] = {-0.577f, -0.577f, -0.578f};
  const StreamRays parallel = parallel_rays(600, -2.5f, 2.5f, light, seed + 2);
  for (Method m : kMethods) {
    const std::size_t hits = expect_bvh_matches_brute(scene, isa, m, camera, desc.name + " camera rays") +
                             expect_bvh_matches_brute(scene, isa, m, scattered, desc.name + " scattered rays") +
                             expect_bvh_matches_brute(scene, isa, m, parallel, desc.name + " parallel rays");
    if (desc.spheres.size() >= 100) {
      EXPECT_GT(hits, 100u) << desc.name << ": the rays should hit something";
    }
  }
}

TEST_P(BvhAgreement, RandomScenes) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (std::size_t n : {1, 2, 9, 40, 300, 2500}) check_scene(tools::random_scene(n, 7 + n), GetParam(), 100 + n);
}

TEST_P(BvhAgreement, PointsScenes) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (std::size_t n : {17, 1000, 4000}) check_scene(tools::points_scene(n, 3 + n), GetParam(), 200 + n);
}

// Accel::Auto takes brute force up to the crossover `raypack info` prints
// (bvh_stream_crossover for ray streams, bvh_one_origin_stream_crossover for
// streams whose rays share one origin, bvh_crossover for renders) and the
// BVH above it: the scene view a call gets carries the tree exactly when the
// sphere count passes the crossover of its workload. On either side Auto's
// hits are brute force's and the BVH's, bit for bit.
TEST_P(BvhAgreement, AutoSwitchesToTheBvhJustAboveEachCrossover) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  const std::size_t stream = bvh_stream_crossover(isa), render = bvh_crossover(isa);
  const std::size_t one_origin = bvh_one_origin_stream_crossover(isa);
  ASSERT_LT(stream, render) << "renders cull per tile, so they cross later than streams";
  ASSERT_LT(one_origin, render) << "renders cull per tile, so they cross later than streams";
  for (std::size_t n : {stream, stream + 1, one_origin, one_origin + 1, render, render + 1}) {
    const Scene scene = scene_of(tools::random_scene(n, 11));
    const detail::SceneData& data = scene.data();
    ASSERT_NE(data.bvh, nullptr) << n << " spheres: a committed scene has its tree";
    EXPECT_EQ(detail::view_of(data, Accel::Auto, isa, detail::Workload::Stream).bvh != nullptr, n > stream)
        << n << " spheres, ray streams, crossover " << stream;
    EXPECT_EQ(detail::view_of(data, Accel::Auto, isa, detail::Workload::OneOriginStream).bvh != nullptr,
              n > one_origin)
        << n << " spheres, streams from one origin, crossover " << one_origin;
    EXPECT_EQ(detail::view_of(data, Accel::Auto, isa, detail::Workload::Render).bvh != nullptr, n > render)
        << n << " spheres, renders, crossover " << render;
    const StreamRays rays = camera_like_rays(16, -2.f, 2.f, 7.f, 5);
    StreamHits autos(rays.size());
    ASSERT_TRUE(intersect(scene, isa, Method::Stable, rays.size(), rays.view(), autos.view()).ok());
    std::size_t hits = 0;
    for (Accel forced : {Accel::Brute, Accel::Bvh}) {
      StreamHits other(rays.size());
      ASSERT_TRUE(intersect(scene, isa, Method::Stable, forced, rays.size(), rays.view(), other.view()).ok());
      for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(autos.sphere[i], other.sphere[i]) << n << " spheres, ray " << i;
        EXPECT_EQ(float_bits(autos.t[i]), float_bits(other.t[i])) << n << " spheres, ray " << i;
        hits += autos.sphere[i] >= 0;
      }
    }
    EXPECT_GT(hits, rays.size() / 4) << n << " spheres: the rays should hit something";
  }
}

// Below the count crossover, Auto renders a view that is mostly sky through
// the BVH: brute force would test every sphere against every tile to keep a
// few of them (auto_accel.hpp). The zoo's clusters at 484 spheres are such a
// view; the same spheres seen from close up, and random spheres, are not.
TEST(AutoAccel, RendersAViewMostlyOfSkyThroughTheBvh) {
  const tools::SceneDesc clusters = tools::clusters_scene(484, 1);
  const Scene scene = scene_of(clusters);
  Camera close = clusters.camera;
  const Sphere& first = clusters.spheres[0];
  for (int k = 0; k < 3; ++k) close.look_at[k] = first.center[k];
  for (int k = 0; k < 3; ++k) close.pos[k] = first.center[k] + (k == 2 ? 4.f * first.radius : 0.f);
  close.up[0] = 0.f, close.up[1] = 1.f, close.up[2] = 0.f;
  const tools::SceneDesc random = tools::random_scene(484, 3);
  const Scene random_scene = scene_of(random);
  for (Isa isa : {Isa::Avx2, Isa::Avx512}) {
    ASSERT_LT(clusters.spheres.size(), bvh_crossover(isa));
    detail::CameraFrame far, near, spread;
    ASSERT_TRUE(detail::make_camera_frame(clusters.camera, &far).ok());
    ASSERT_TRUE(detail::make_camera_frame(close, &near).ok());
    ASSERT_TRUE(detail::make_camera_frame(random.camera, &spread).ok());
    EXPECT_GT(484.0, detail::kCullRatio * detail::listed_per_tile(scene.data(), far));
    EXPECT_TRUE(detail::render_uses_bvh(Accel::Auto, scene.data(), far, isa)) << isa_name(isa);
    EXPECT_FALSE(detail::render_uses_bvh(Accel::Brute, scene.data(), far, isa)) << isa_name(isa);
    EXPECT_FALSE(detail::render_uses_bvh(Accel::Auto, scene.data(), near, isa)) << isa_name(isa) << " close up";
    EXPECT_FALSE(detail::render_uses_bvh(Accel::Auto, random_scene.data(), spread, isa)) << isa_name(isa);
    // The public shape reports the same.
    SceneShape shape;
    ASSERT_TRUE(scene_shape(scene, isa, &shape, &clusters.camera).ok());
    EXPECT_TRUE(shape.render_uses_bvh);
    EXPECT_GT(shape.listed_per_tile, 0.0);
    ASSERT_TRUE(scene_shape(scene, isa, &shape).ok());
    EXPECT_FALSE(shape.render_uses_bvh) << "without a view, the count alone";
  }
}

TEST_P(BvhAgreement, RenderedImagesAreIdentical) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (const tools::SceneDesc& desc : {tools::random_scene(500, 3), tools::points_scene(2000, 4), tools::default_scene()}) {
    const Scene scene = scene_of(desc);
    Camera cam = desc.camera;
    cam.width = 96, cam.height = 72;
    for (Method m : kMethods) {
      RenderOptions o;
      o.isa = GetParam();
      o.method = m;
      o.threads = 1;
      o.accel = Accel::Brute;
      const std::vector<float> brute = render_image(scene, cam, o);
      o.accel = Accel::Bvh;
      const std::vector<float> bvh = render_image(scene, cam, o);
      ASSERT_EQ(brute.size(), bvh.size());
      EXPECT_EQ(differing_floats(brute, bvh), 0u) << desc.name << " " << method_name(m) << ": image values differing";
    }
  }
}

/// The camera convention of raypack.hpp, in double: the unit direction
/// through continuous pixel coordinates (px, py).
struct CameraBasis {
  double fwd[3], right[3], up[3], half_w, half_h;
  uint32_t width, height;
  explicit CameraBasis(const Camera& cam) : width(cam.width), height(cam.height) {
    for (int k = 0; k < 3; ++k) fwd[k] = double(cam.look_at[k]) - cam.pos[k];
    const double fl = std::sqrt(fwd[0] * fwd[0] + fwd[1] * fwd[1] + fwd[2] * fwd[2]);
    for (double& v : fwd) v /= fl;
    const double world_up[3] = {0, 1, 0};
    right[0] = fwd[1] * world_up[2] - fwd[2] * world_up[1];
    right[1] = fwd[2] * world_up[0] - fwd[0] * world_up[2];
    right[2] = fwd[0] * world_up[1] - fwd[1] * world_up[0];
    const double rl = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    for (double& v : right) v /= rl;
    up[0] = right[1] * fwd[2] - right[2] * fwd[1];
    up[1] = right[2] * fwd[0] - right[0] * fwd[2];
    up[2] = right[0] * fwd[1] - right[1] * fwd[0];
    half_h = std::tan(double(cam.vfov_deg) * 3.14159265358979323846 / 360.0);
    half_w = half_h * width / height;
  }
  void direction(double px, double py, double (&d)[3]) const {
    const double a = -half_w + 2.0 * half_w * px / width, b = half_h - 2.0 * half_h * py / height;
    for (int k = 0; k < 3; ++k) d[k] = fwd[k] + right[k] * a + up[k] * b;
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& v : d) v /= len;
  }
};

/// Doubles in [lo, hi) from a 64-bit LCG: the tile tests' scenes, the same on every machine.
struct Uniform {
  uint64_t state;
  double operator()(double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * double(state >> 11) * 0x1p-53;
  }
};

/// What the tile tests compare: brute force over every sphere (`unculled`,
/// over 1,024 spheres, so no tile lists), culled brute force and the BVH's
/// tile scenes (`scene`), on one ISA with one method, shading and thread count.
struct CullImages {
  std::vector<float> every, brute, bvh;
};
RenderOptions cull_options(Isa isa, Method m, unsigned threads, Shading shading) {
  RenderOptions o;
  o.isa = isa;
  o.method = m;
  o.shading = shading;
  o.threads = threads;
  return o;
}
CullImages cull_images(const Scene& scene, const Scene& unculled, const Camera& cam, Isa isa, Method m,
                       unsigned threads, Shading shading = Shading::Lambert) {
  RenderOptions o = cull_options(isa, m, threads, shading);
  CullImages out;
  o.accel = Accel::Brute;
  out.every = render_image(unculled, cam, o);
  out.brute = render_image(scene, cam, o);
  o.accel = Accel::Bvh;
  out.bvh = render_image(scene, cam, o);
  EXPECT_EQ(out.every.size(), out.brute.size());
  EXPECT_EQ(out.every.size(), out.bvh.size());
  return out;
}

// Renders cull spheres per 16x16 tile with the tile's pyramid: brute force
// (kernel/src/tile_cull.hpp, up to 1,024 spheres) and the BVH (its tile
// scenes, bvh/tile_scene.hpp). A sphere only the edge rays of a tile graze
// must survive. Tiny spheres (0.2 to 1.5 pixels across) are centred within
// two pixels of the tile boundaries of a wide, tilted camera, with one sphere
// holding the camera and some behind it. The same scene with 400 more
// spheres far behind the camera and below everything (seen by no ray, in no
// shadow ray's way) has more than 1,024, so brute force tests every sphere
// in every camera packet: all four images must be the same bits, for every
// method. (The far spheres widen the scene, so naive's and geometric's
// larger margins overflow most BVH tile scenes there: for those methods the
// fourth image mostly checks the per-packet walk.)
TEST_P(BvhAgreement, TileCullingKeepsSpheresAtTileEdges) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  Camera cam;
  cam.pos[0] = 0.3f, cam.pos[1] = -0.2f, cam.pos[2] = 0.5f;
  cam.look_at[0] = 1.f, cam.look_at[1] = 0.4f, cam.look_at[2] = -3.f;
  cam.vfov_deg = 110.f;
  cam.width = 160, cam.height = 112;
  const CameraBasis basis(cam);
  const double pixel = 2.0 * basis.half_h / cam.height;  // angular size of a pixel at the centre, about
  tools::SceneDesc desc;
  desc.name = "tile edges";
  Uniform uniform{12345};
  for (int i = 0; i < 700; ++i) {
    // A point near a tile boundary: a boundary column or row (multiples of 16), jittered by up to 2 px.
    double px = uniform(0, cam.width), py = uniform(0, cam.height);
    if (i % 2 == 0) px = 16.0 * std::floor(uniform(0, cam.width / 16.0 + 1)) + uniform(-2, 2);
    else py = 16.0 * std::floor(uniform(0, cam.height / 16.0 + 1)) + uniform(-2, 2);
    double d[3];
    basis.direction(px, py, d);
    const double dist = uniform(1.0, 30.0);
    Sphere sp;
    for (int k = 0; k < 3; ++k) sp.center[k] = float(cam.pos[k] + d[k] * dist);
    sp.radius = float(dist * pixel * uniform(0.1, 0.75));
    desc.spheres.push_back(sp);
  }
  for (int i = 0; i < 20; ++i) {  // behind the camera
    Sphere sp;
    for (int k = 0; k < 3; ++k) sp.center[k] = float(cam.pos[k] - basis.fwd[k] * uniform(0.5, 5.0) + uniform(-1, 1));
    sp.radius = float(uniform(0.05, 0.4));
    desc.spheres.push_back(sp);
  }
  Sphere around;  // holds the camera: every ray leaves it
  for (int k = 0; k < 3; ++k) around.center[k] = cam.pos[k] + 0.01f;
  around.radius = 100.f;
  desc.spheres.push_back(around);
  DistantLight light;
  light.direction[0] = 0.3f, light.direction[1] = -1.f, light.direction[2] = -0.2f;
  desc.lights.push_back(light);
  const Scene scene = scene_of(desc);
  tools::SceneDesc more = desc;
  for (int i = 0; i < 400; ++i) {
    Sphere sp;
    for (int k = 0; k < 3; ++k) sp.center[k] = float(cam.pos[k] - basis.fwd[k] * 5000.0 + uniform(-50, 50));
    sp.center[1] = float(-5000.0 + uniform(-50, 50));
    sp.radius = 1.f;
    more.spheres.push_back(sp);
  }
  ASSERT_GT(more.spheres.size(), 1024u);  // kTileCullMax: brute force without the tile lists
  const Scene unculled = scene_of(more);
  for (Shading shading : {Shading::Facing, Shading::Lambert}) {
    for (Method m : kMethods) {
      const CullImages images = cull_images(scene, unculled, cam, GetParam(), m, 1, shading);
      RenderOptions o = cull_options(GetParam(), m, 1, shading);
      o.accel = Accel::Bvh;
      const std::vector<float> bvh_more = render_image(unculled, cam, o);
      const std::vector<float>& every = images.every;
      ASSERT_EQ(every.size(), bvh_more.size());
      EXPECT_EQ(differing_floats(images.brute, every), 0u) << method_name(m) << ": culled brute force against every sphere";
      EXPECT_EQ(differing_floats(images.bvh, every), 0u) << method_name(m) << ": BVH tile scenes against every sphere";
      EXPECT_EQ(differing_floats(bvh_more, every), 0u) << method_name(m) << ": BVH tile scenes (more spheres) against every sphere";
    }
  }
}

// The shadow casters of a brute-force tile (kernel/src/shadow/tile_casters.hpp):
// its occlusion rays towards the light test only the spheres the beam of the
// tile's lit points can reach. Each tile here (edge tiles too: the image is
// not a whole number of tiles) sees one receiver, a sphere so small that one
// pixel's ray (anywhere in the tile, so in any of its packets; in every
// fourth tile its last pixel) hits it, so the tile's beam is about that one
// ray; a caster lies beside that ray, across the light, the ray 1e-3 of its
// radius inside it. The culled image must be the bits of brute force over
// every sphere (the same scene plus 1,100 spheres out of sight, which no
// tile culls) and of the BVH, with that light alone and with two more; and
// with it alone most receivers must be in shadow, or the scene tests
// nothing. Leaving the last packet of a tile out of its beam, or shrinking
// the beam by 1e-3, fails it.
TEST_P(BvhAgreement, TileShadowCastersKeepGrazingBlockers) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  Camera cam;
  cam.pos[0] = 0.2f, cam.pos[1] = 3.f, cam.pos[2] = 6.f;
  cam.look_at[0] = 0.f, cam.look_at[1] = 0.f, cam.look_at[2] = 0.f;
  cam.vfov_deg = 60.f;
  cam.width = 170, cam.height = 120;
  const CameraBasis basis(cam);
  const double pixel = 2.0 * basis.half_h / cam.height;  // angular size of a pixel, about
  // Towards the light: up and to the side, so the receivers' faces the
  // camera sees are lit; across z, so a caster beside the ray along ±z has
  // the face of its box (the beam's test) 1e-3 of r from the ray, as its surface.
  double to_light[3] = {0.35, 0.94, 0.0};
  const double ll = std::sqrt(to_light[0] * to_light[0] + to_light[1] * to_light[1]);
  for (double& v : to_light) v /= ll;
  DistantLight light;
  for (int k = 0; k < 3; ++k) light.direction[k] = float(-to_light[k]);
  tools::SceneDesc desc;
  desc.name = "grazing casters";
  Uniform uniform{777};
  std::vector<std::size_t> receivers;  // their pixels
  for (uint32_t ty = 0; ty * 16 < cam.height; ++ty) {
    for (uint32_t tx = 0; tx * 16 < cam.width; ++tx) {
      // Every fourth tile's receiver in its last pixel, so in its last packet on every ISA.
      const uint32_t w = std::min(16u, cam.width - tx * 16), h = std::min(16u, cam.height - ty * 16);
      const bool last = (tx + ty) % 4 == 0;
      const uint32_t px = tx * 16 + (last ? w - 1 : uint32_t(uniform(0, w)) % w);
      const uint32_t py = ty * 16 + (last ? h - 1 : uint32_t(uniform(0, h)) % h);
      double d[3];
      basis.direction(px + 0.5, py + 0.5, d);
      const double dist = uniform(4.0, 8.0), rr = 0.1 * pixel * dist;
      Sphere receiver;
      for (int k = 0; k < 3; ++k) receiver.center[k] = float(cam.pos[k] + d[k] * dist);
      receiver.radius = float(rr);
      // The lit point the pixel's ray meets; the caster beside its shadow ray, along ±z.
      double p[3];
      for (int k = 0; k < 3; ++k) p[k] = cam.pos[k] + d[k] * (dist - rr);
      const double s = uniform(0.3, 1.0), r = uniform(0.01, 0.03), side = uniform(0, 1) < 0.5 ? -1.0 : 1.0;
      Sphere caster;
      for (int k = 0; k < 3; ++k) caster.center[k] = float(p[k] + s * to_light[k]);
      caster.center[2] = float(p[2] + side * r * (1.0 - 1e-3));
      caster.radius = float(r);
      desc.spheres.push_back(receiver);
      desc.spheres.push_back(caster);
      receivers.push_back(std::size_t(py) * cam.width + px);
    }
  }
  ASSERT_LE(desc.spheres.size(), 1024u);  // kTileCullMax: brute force lists every tile's spheres
  std::vector<Sphere> far;  // far below, out of every ray's way
  for (int i = 0; i < 1100; ++i) {
    Sphere sp;
    sp.center[0] = float(uniform(-50, 50)), sp.center[1] = float(-5000.0 + uniform(-50, 50)), sp.center[2] = float(uniform(-50, 50));
    sp.radius = 1.f;
    far.push_back(sp);
  }
  DistantLight second, third;  // two more, each with its own list of casters
  second.direction[0] = -0.4f, second.direction[1] = -1.f, second.direction[2] = 0.3f, second.intensity = 0.5f;
  third.direction[0] = 0.1f, third.direction[1] = -0.6f, third.direction[2] = -1.f, third.intensity = 0.25f;
  for (std::size_t lights : {1u, 3u}) {
    desc.lights = {light, second, third};
    desc.lights.resize(lights);
    tools::SceneDesc more = desc;
    more.spheres.insert(more.spheres.end(), far.begin(), far.end());
    const Scene scene = scene_of(desc), unculled = scene_of(more);
    for (Method m : kMethods) {
      const CullImages images = cull_images(scene, unculled, cam, GetParam(), m, 1);
      const std::vector<float>& every = images.every;
      EXPECT_EQ(differing_floats(images.brute, every), 0u) << method_name(m) << ", " << lights << " lights: tile casters against every sphere";
      EXPECT_EQ(differing_floats(images.bvh, every), 0u) << method_name(m) << ", " << lights << " lights: BVH against every sphere";
      if (lights != 1) continue;
      std::size_t shadowed = 0;
      for (std::size_t i : receivers) shadowed += every[3 * i] == 0.f && every[3 * i + 1] == 0.f && every[3 * i + 2] == 0.f;
      EXPECT_GT(shadowed, receivers.size() / 2) << method_name(m) << ": of " << receivers.size() << " receivers in shadow";
    }
  }
}

// The tile culling at extreme cameras: a field of view so narrow that a
// tile's corner rays are nearly (1e-6 degrees) or exactly (1e-14) the same
// doubles, and a 65,536-pixel row (the widest culled) seen over 170 degrees.
// Each scene is also rendered with 1,100 spheres out of sight added, which
// brute force tests without culling; the images must agree bit for bit.
TEST_P(BvhAgreement, TileCullingAtExtremeCameras) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  struct Case {
    float vfov;
    uint32_t width, height;
    float spread;  // how far off the axis the small spheres lie, per unit of distance
  };
  const Case cases[] = {{1e-14f, 48, 32, 1e-16f}, {1e-6f, 48, 32, 1e-8f}, {170.f, 65536, 2, 8.f}};
  for (const Case& c : cases) {
    // At the origin, looking along a diagonal: the corner rays' tiny
    // differences then sit on top of components near 1.
    Camera cam;
    const double fwd[3] = {0.6, 0.48, -0.64};  // unit
    for (int k = 0; k < 3; ++k) cam.look_at[k] = float(fwd[k] * 4.0);
    cam.vfov_deg = c.vfov;
    cam.width = c.width, cam.height = c.height;
    tools::SceneDesc desc;
    desc.name = "extreme camera";
    Uniform uniform{99};
    Sphere ahead;
    for (int k = 0; k < 3; ++k) ahead.center[k] = float(fwd[k] * 10.0);
    ahead.radius = float(std::max(10.0 * c.spread * 0.3, 1e-4));  // over the float rays' rounding
    desc.spheres.push_back(ahead);
    for (int i = 0; i < 300; ++i) {
      Sphere sp;
      const double dist = uniform(2.0, 20.0);
      const double off = dist * c.spread;
      for (int k = 0; k < 3; ++k) sp.center[k] = float(fwd[k] * dist + off * uniform(-1, 1));
      sp.radius = float(off * uniform(0.05, 0.3));
      desc.spheres.push_back(sp);
    }
    DistantLight light;
    light.direction[0] = 0.2f, light.direction[1] = -1.f, light.direction[2] = -0.3f;
    desc.lights.push_back(light);
    tools::SceneDesc more = desc;
    for (int i = 0; i < 1100; ++i) {
      Sphere sp;
      sp.center[0] = float(uniform(-50, 50)), sp.center[1] = float(-5000.0 + uniform(-50, 50));
      sp.center[2] = float(5000.0 + uniform(-50, 50));
      more.spheres.push_back(sp);
    }
    const Scene scene = scene_of(desc), unculled = scene_of(more);
    for (Method m : {Method::Stable, Method::Precise}) {
      const CullImages images = cull_images(scene, unculled, cam, GetParam(), m, 2);
      const std::vector<float>& every = images.every;
      const std::vector<float>& brute = images.brute;
      const std::vector<float>& bvh = images.bvh;
      std::size_t hits = 0;
      for (std::size_t i = 0; i < every.size(); ++i) hits += every[i] != desc.background[i % 3];
      EXPECT_GT(hits, 0u) << "vfov " << c.vfov << ": the spheres should be seen";
      EXPECT_EQ(differing_floats(brute, every), 0u) << "vfov " << c.vfov << " " << method_name(m) << ": culled brute force";
      EXPECT_EQ(differing_floats(bvh, every), 0u) << "vfov " << c.vfov << " " << method_name(m) << ": BVH tile scenes";
    }
  }
}

// Independent of the kernel: on rays the double reference finds clear of
// tangents and ties, the sphere the BVH reports is the reference's nearest.
TEST_P(BvhAgreement, HitsAreTheReferenceNearest) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const tools::SceneDesc desc = tools::random_scene(2000, 21);
  const Scene scene = scene_of(desc);
  const reference::RefScene ref = ref_scene_of(desc);
  const StreamRays rays = camera_like_rays(64, -2.f, 2.f, 7.f, 9);
  StreamHits hits(rays.size());
  ASSERT_TRUE(intersect(scene, GetParam(), Method::Stable, Accel::Bvh, rays.size(), rays.view(), hits.view()).ok());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay r = rays.ref(i);
    if (reference::ref_doubt(ref.spheres, r, 1e-4).any()) continue;
    const reference::RefHit h = reference::ref_nearest(ref.spheres, r);
    ++checked;
    EXPECT_EQ(hits.sphere[i], h.sphere) << "ray " << i;
    if (h.sphere >= 0) {
      const double len = std::sqrt(double(rays.dx[i]) * rays.dx[i] + double(rays.dy[i]) * rays.dy[i] +
                                   double(rays.dz[i]) * rays.dz[i]);
      EXPECT_NEAR(hits.t[i], h.t, 1e-4 * (h.t + len)) << "ray " << i;
    }
  }
  EXPECT_GT(checked, rays.size() / 2);
}

TEST(BvhApi, UnknownAccelIsRejected) {
  const Scene scene = scene_of(tools::random_scene(10, 1));
  const StreamRays rays = scattered_rays(4, -1.f, 1.f, 1);
  StreamHits hits(rays.size());
  const Status s = intersect(scene, Isa::Auto, Method::Stable, Accel(7), rays.size(), rays.view(), hits.view());
  EXPECT_EQ(s.code, StatusCode::InvalidArgument);
  EXPECT_NE(s.message.find("accel"), std::string::npos) << s.message;
  RenderOptions o;
  o.accel = Accel(-1);
  std::vector<float> rgb(16 * 3);
  Camera cam;
  cam.width = 4, cam.height = 4;
  EXPECT_EQ(render(scene, cam, o, rgb.data()).code, StatusCode::InvalidArgument);
}

TEST(BvhApi, AccelNamesRoundTrip) {
  for (Accel a : {Accel::Auto, Accel::Brute, Accel::Bvh}) {
    Accel parsed;
    ASSERT_TRUE(parse_accel(accel_name(a), &parsed));
    EXPECT_EQ(parsed, a);
  }
  Accel parsed;
  EXPECT_FALSE(parse_accel("kdtree", &parsed));
}

INSTANTIATE_TEST_SUITE_P(Isas, BvhAgreement, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
