// Fuzz target for the C API (raypack.h): the input is a script of calls with
// random scenes, random ray streams and random argument mistakes. Every call
// must return a status; errors must leave outputs untouched and a message;
// successes must give in-range, consistent results, the same on every path.
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz_check.hpp"
#include "fuzz_targets.hpp"
#include "raypack/raypack.h"
#include "raypack/raypack.hpp"  // kMinRadius, kMaxRadius: the C layer forwards to the C++ checks

namespace raypack::fuzz {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kSentinel = -12345.f;
constexpr int kMaxOps = 48;
constexpr std::size_t kMaxBatch = 24;  // spheres per add, rays per trace
constexpr std::size_t kMaxSpheres = 512;
// Inputs below this magnitude keep |o - c|² and r² normal floats; only for
// them are cross-path bits and unit normals demanded (see the report of the
// hardening suite: far origins and denormal radii are known to differ).
constexpr float kModerate = 1e15f;
constexpr float kModerateMinRadius = 1e-15f;

const float kSpecial[] = {0.f, -0.f, 1.f, -1.f, 0.5f, 2.f, 3.f, -5.f, 10.f, 1e-45f, -1e-40f, 1e-38f,
                          1e-20f, 1e-10f, 1e10f, 1e19f, 1e20f, 1e30f, 3e38f, FLT_MAX, -FLT_MAX, kInf,
                          -kInf, std::numeric_limits<float>::quiet_NaN(), 0.25f, 7.f, -2.f, 100.f};

/// Consumes the input byte by byte; past the end everything reads as zero.
struct Script {
  const uint8_t* data;
  std::size_t size, pos = 0;
  bool done() const { return pos >= size; }
  uint8_t byte() { return pos < size ? data[pos++] : 0; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | byte();
    return v;
  }
  /// Mostly special values and small numbers, sometimes raw bits.
  float value() {
    const uint8_t b = byte();
    if (b < 112) return kSpecial[b % (sizeof kSpecial / sizeof kSpecial[0])];
    if (b < 224) return float(int(byte()) - 128) / 16.f;
    const uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  bool chance(int in256) { return byte() < in256; }
};

bool moderate(float v) { return std::fabs(v) <= kModerate; }

/// What the script has put into the current scene, to predict statuses.
struct Model {
  RPscene scene = nullptr;
  bool committed = false;
  std::vector<float> cx, cy, cz, r;
  bool all_moderate = true;
  bool negative_background = false;  ///< the API accepts any finite background
};

void expect_error(RPstatus s, const char* what) {
  RAYPACK_FUZZ_CHECK(s != RP_OK, "%s: a mistake was accepted", what);
  RAYPACK_FUZZ_CHECK(rp_last_error()[0] != '\0', "%s: error without a message", what);
  RAYPACK_FUZZ_CHECK(std::strcmp(rp_status_message(s), "unknown status") != 0, "%s: status %d", what, int(s));
}

void add_spheres(Script& in, Model& m) {
  const std::size_t n = in.byte() % kMaxBatch;
  std::vector<float> a[7];
  bool valid = true, mod = true;
  const bool with_albedo = in.chance(128);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) a[k].push_back(in.value());
    for (int k = 4; k < 7; ++k) a[k].push_back(with_albedo ? std::fabs(in.value()) : 0.f);
    for (int k = 0; k < 3; ++k) valid = valid && std::isfinite(a[k][i]), mod = mod && moderate(a[k][i]);
    valid = valid && a[3][i] >= raypack::kMinRadius && a[3][i] <= raypack::kMaxRadius;
    mod = mod && moderate(a[3][i]) && a[3][i] >= kModerateMinRadius;
    if (with_albedo)
      for (int k = 4; k < 7; ++k) valid = valid && std::isfinite(a[k][i]);
  }
  const float* p[7];
  for (int k = 0; k < 7; ++k) p[k] = with_albedo ? a[k].data() : nullptr;
  for (int k = 0; k < 4; ++k) p[k] = a[k].data();
  const int mistake = in.byte() % 16;  // 0-3: one centre/radius array NULL; 4: NULL scene
  if (mistake < 4 && n > 0) p[mistake] = nullptr;
  if (m.cx.size() + n > kMaxSpheres) return;
  const RPscene target = mistake == 4 ? nullptr : m.scene;
  const RPstatus s = rp_scene_add_spheres(target, n, p[0], p[1], p[2], p[3], p[4], p[5], p[6]);
  if (target == nullptr || (mistake < 4 && n > 0) || (!valid && !m.committed)) {
    expect_error(s, "rp_scene_add_spheres");
    return;
  }
  if (m.committed) {
    RAYPACK_FUZZ_CHECK(s == RP_ERROR_COMMITTED, "add after commit gave %d", int(s));
    return;
  }
  RAYPACK_FUZZ_CHECK(s == RP_OK, "valid spheres rejected: %s", rp_last_error());
  for (std::size_t i = 0; i < n; ++i)
    m.cx.push_back(a[0][i]), m.cy.push_back(a[1][i]), m.cz.push_back(a[2][i]), m.r.push_back(a[3][i]);
  m.all_moderate = m.all_moderate && mod;
}

void add_light(Script& in, Model& m) {
  float v[7];
  for (float& x : v) x = in.value();
  const RPstatus s = rp_scene_add_distant_light(m.scene, v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
  bool valid = true;
  for (int k = 0; k < 7; ++k) valid = valid && std::isfinite(v[k]);
  const double len2 = double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2];
  valid = valid && len2 > 0 && v[3] >= 0 && v[4] >= 0 && v[5] >= 0 && v[6] >= 0;
  if (m.committed)
    RAYPACK_FUZZ_CHECK(s == RP_ERROR_COMMITTED, "light after commit gave %d", int(s));
  else if (valid)
    RAYPACK_FUZZ_CHECK(s == RP_OK, "valid light rejected: %s", rp_last_error());
  else
    expect_error(s, "rp_scene_add_distant_light");
}

struct Stream {
  std::vector<float> a[8];
  bool valid = true, mod = true;
  RPrays view() const {
    return {a[0].data(), a[1].data(), a[2].data(), a[3].data(), a[4].data(), a[5].data(), a[6].data(), a[7].data()};
  }
};

Stream make_rays(Script& in, std::size_t n) {
  Stream st;
  // Non-null arrays even for n == 0: the API rejects a NULL array whatever the count.
  for (std::vector<float>& a : st.a) a.reserve(n + 1);
  const bool hostile = in.chance(96);
  for (std::size_t i = 0; i < n; ++i) {
    float v[8];
    for (int k = 0; k < 8; ++k) v[k] = hostile ? in.value() : float(int(in.byte()) - 128) / 8.f;
    if (!hostile) v[6] = in.chance(200) ? 0.f : v[6], v[7] = in.chance(200) ? kInf : v[7];
    for (int k = 0; k < 8; ++k) st.a[k].push_back(v[k]);
    for (int k = 0; k < 6; ++k) st.valid = st.valid && std::isfinite(v[k]), st.mod = st.mod && moderate(v[k]);
    st.valid = st.valid && !std::isnan(v[6]) && !std::isnan(v[7]);
    const double len2 = double(v[3]) * v[3] + double(v[4]) * v[4] + double(v[5]) * v[5];
    st.valid = st.valid && len2 >= 1e-36 && len2 <= 1e36;
    st.mod = st.mod && len2 >= 1e-20 && len2 <= 1e20;
  }
  return st;
}

/// Picks an ISA or method value: usually valid, sometimes far outside the enum.
int pick_enum(Script& in, int valid_count) {
  const uint8_t b = in.byte();
  if (b < 240) return b % valid_count;
  return int(in.u32());
}

void trace(Script& in, Model& m) {
  const std::size_t n = in.byte() % kMaxBatch;
  Stream st = make_rays(in, n);
  const int isa = pick_enum(in, 4), method = pick_enum(in, 4);
  const int mistake = in.byte() % 24;  // 0-7: a ray array NULL; 8: hits.t; 9: one normal; 10: NULL rays
  RPrays rays = st.view();
  const float** slot[] = {&rays.org_x, &rays.org_y, &rays.org_z, &rays.dir_x,
                          &rays.dir_y, &rays.dir_z, &rays.tnear, &rays.tfar};
  if (mistake < 8) *slot[mistake] = nullptr;
  std::vector<float> t(n + 1, kSentinel), nx(n + 1, kSentinel), ny(n + 1, kSentinel), nz(n + 1, kSentinel);
  std::vector<int32_t> id(n + 1, -7);
  std::vector<uint8_t> occ(n + 1, 0xAB);
  RPhits hits{t.data(), id.data(), nx.data(), ny.data(), nz.data()};
  if (mistake == 8) hits.t = nullptr;
  if (mistake == 9) hits.ng_y = nullptr;
  const bool bad_enum = isa < 0 || isa > 3 || method < 0 || method > 3;
  const bool ok_expected = m.committed && !bad_enum && mistake > 10 && st.valid &&
                           rp_isa_supported(RPisa(isa));
  const RPstatus s = rp_intersect(m.scene, RPisa(isa), RPmethod(method), n, mistake == 10 ? nullptr : &rays, &hits);
  const RPstatus so = rp_occluded(m.scene, RPisa(isa), RPmethod(method), n, mistake == 10 ? nullptr : &rays,
                                  mistake == 8 ? nullptr : occ.data());
  RAYPACK_FUZZ_CHECK(t[n] == kSentinel && id[n] == -7 && occ[n] == 0xAB, "wrote past count %zu", n);
  if (!ok_expected) {
    // Every mistake is reported, even with n == 0 (a NULL array is a caller
    // bug whether or not anything would be read). rp_occluded takes no hits,
    // so a missing normal array (mistake 9) is no mistake for it.
    expect_error(s, "rp_intersect");
    if (mistake != 9) expect_error(so, "rp_occluded");
    for (std::size_t i = 0; i < n; ++i) {
      RAYPACK_FUZZ_CHECK(t[i] == kSentinel && id[i] == -7, "a failed rp_intersect wrote ray %zu", i);
      if (mistake != 9) RAYPACK_FUZZ_CHECK(occ[i] == 0xAB, "a failed rp_occluded wrote ray %zu", i);
    }
    return;
  }
  RAYPACK_FUZZ_CHECK(s == RP_OK && so == RP_OK, "valid trace rejected: %s", rp_last_error());
  for (std::size_t i = 0; i < n; ++i) {
    RAYPACK_FUZZ_CHECK(id[i] >= -1 && id[i] < int32_t(m.cx.size()), "ray %zu: sphere %d", i, id[i]);
    RAYPACK_FUZZ_CHECK(occ[i] == (id[i] >= 0 ? 1 : 0), "ray %zu: occluded %d but sphere %d", i, occ[i], id[i]);
    if (id[i] < 0) {
      RAYPACK_FUZZ_CHECK(t[i] == kInf && nx[i] == 0.f && ny[i] == 0.f && nz[i] == 0.f, "ray %zu: miss t %g", i,
                         double(t[i]));
      continue;
    }
    const float tn = st.a[6][i], tf = st.a[7][i];
    const double slack = 1e-6 * std::fabs(double(t[i]));
    RAYPACK_FUZZ_CHECK(t[i] >= tn - slack && t[i] <= tf + slack, "ray %zu: t %g outside [%g, %g]", i, double(t[i]),
                       double(tn), double(tf));
    const std::size_t k = std::size_t(id[i]);
    if (st.mod && m.all_moderate && std::fabs(m.r[k]) >= kModerateMinRadius) {
      const double n2 = double(nx[i]) * nx[i] + double(ny[i]) * ny[i] + double(nz[i]) * nz[i];
      RAYPACK_FUZZ_CHECK(std::fabs(n2 - 1.0) < 1e-3, "ray %zu: normal length² %g", i, n2);
    }
  }
  // The same stream on every other path: the same bits (moderate inputs).
  if (!(st.mod && m.all_moderate)) return;
  for (int other = 1; other <= 3; ++other) {
    if (!rp_isa_supported(RPisa(other)) || other == isa) continue;
    std::vector<float> t2(n + 1), nx2(n + 1), ny2(n + 1), nz2(n + 1);
    std::vector<int32_t> id2(n + 1);
    RPhits h2{t2.data(), id2.data(), nx2.data(), ny2.data(), nz2.data()};
    RAYPACK_FUZZ_CHECK(rp_intersect(m.scene, RPisa(other), RPmethod(method), n, &rays, &h2) == RP_OK, "%s",
                       rp_last_error());
    for (std::size_t i = 0; i < n; ++i)
      RAYPACK_FUZZ_CHECK(id2[i] == id[i] && std::memcmp(&t2[i], &t[i], 4) == 0 && std::memcmp(&nx2[i], &nx[i], 4) == 0 &&
                             std::memcmp(&ny2[i], &ny[i], 4) == 0 && std::memcmp(&nz2[i], &nz[i], 4) == 0,
                         "ray %zu: isa %d gives sphere %d t %a, isa %d sphere %d t %a", i, isa, id[i], double(t[i]),
                         other, id2[i], double(t2[i]));
  }
}

void render(Script& in, Model& m) {
  RPcamera cam;
  const bool hostile = in.chance(80);
  for (int k = 0; k < 3; ++k) {
    cam.pos[k] = hostile ? in.value() : float(int(in.byte()) - 128) / 8.f;
    cam.look_at[k] = hostile ? in.value() : float(int(in.byte()) - 128) / 8.f;
    cam.up[k] = hostile ? in.value() : float(int(in.byte()) - 128) / 8.f;
  }
  cam.vfov_deg = hostile ? in.value() : float(in.byte()) * 0.7f;
  cam.width = in.chance(8) ? in.u32() : in.byte() % 9;
  cam.height = in.chance(8) ? in.u32() : in.byte() % 9;
  const int isa = pick_enum(in, 4), method = pick_enum(in, 4);
  const int threads = in.chance(16) ? int(in.u32()) : int(in.byte() % 5);
  const int shadows = in.byte() & 1;
  const bool null_camera = in.chance(8), null_rgb = in.chance(8);
  // Outputs are only allocated for small images; a larger one must be refused
  // before any pixel is written, which the NULL output proves here.
  const bool small = cam.width <= 8 && cam.height <= 8;
  std::vector<float> rgb(small ? std::size_t(cam.width) * cam.height * 3 + 1 : 1, kSentinel);
  if (!small && !null_rgb) return;  // a real huge render: not the fuzzer's business
  const RPstatus s = rp_render(m.scene, null_camera ? nullptr : &cam, RPisa(isa), RPmethod(method), shadows,
                               threads, null_rgb ? nullptr : rgb.data());
  RAYPACK_FUZZ_CHECK(rgb.back() == kSentinel, "render wrote past the image");
  if (s != RP_OK) {
    RAYPACK_FUZZ_CHECK(rp_last_error()[0] != '\0', "render error without a message");
    for (float v : rgb) RAYPACK_FUZZ_CHECK(v == kSentinel, "a failed render wrote pixels");
    return;
  }
  RAYPACK_FUZZ_CHECK(m.committed && !null_camera && !null_rgb && threads >= 0, "render accepted a mistake");
  for (std::size_t i = 0; i + 1 < rgb.size(); ++i)
    RAYPACK_FUZZ_CHECK(std::isfinite(rgb[i]) && (rgb[i] >= 0.f || m.negative_background), "pixel %zu is %g", i,
                       double(rgb[i]));
}

void commit(Model& m) {
  const RPstatus s = rp_scene_commit(m.scene);
  if (m.committed) {
    RAYPACK_FUZZ_CHECK(s == RP_ERROR_COMMITTED, "second commit gave %d", int(s));
  } else {
    RAYPACK_FUZZ_CHECK(s == RP_OK, "commit failed: %s", rp_last_error());
    m.committed = true;
  }
}

void null_scene_calls() {
  float f = 0;
  int32_t i = 0;
  uint8_t o = 0;
  RPrays rays{&f, &f, &f, &f, &f, &f, &f, &f};
  RPhits hits{&f, &i, nullptr, nullptr, nullptr};
  RPcamera cam{};
  expect_error(rp_scene_add_spheres(nullptr, 1, &f, &f, &f, &f, nullptr, nullptr, nullptr), "add NULL scene");
  expect_error(rp_scene_add_distant_light(nullptr, 0, -1, 0, 1, 1, 1, 1), "light NULL scene");
  expect_error(rp_scene_set_background(nullptr, 0, 0, 0), "background NULL scene");
  expect_error(rp_scene_commit(nullptr), "commit NULL scene");
  expect_error(rp_intersect(nullptr, RP_ISA_AUTO, RP_METHOD_STABLE, 1, &rays, &hits), "intersect NULL scene");
  expect_error(rp_occluded(nullptr, RP_ISA_AUTO, RP_METHOD_STABLE, 1, &rays, &o), "occluded NULL scene");
  expect_error(rp_render(nullptr, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, 1, 0, &f), "render NULL scene");
  rp_scene_release(nullptr);
}

}  // namespace

int c_api_one_input(const uint8_t* data, std::size_t size) {
  Script in{data, size};
  Model m;
  m.scene = rp_scene_new();
  RAYPACK_FUZZ_CHECK(m.scene != nullptr, "rp_scene_new failed");
  for (int op = 0; op < kMaxOps && !in.done(); ++op) {
    switch (in.byte() % 11) {
      case 0: case 1: add_spheres(in, m); break;
      case 2: add_light(in, m); break;
      case 3: {
        const float r = in.value(), g = in.value(), b = in.value();
        const RPstatus s = rp_scene_set_background(m.scene, r, g, b);
        const bool valid = std::isfinite(r) && std::isfinite(g) && std::isfinite(b);
        if (valid && !m.committed && (r < 0 || g < 0 || b < 0)) m.negative_background = true;
        if (m.committed) RAYPACK_FUZZ_CHECK(s == RP_ERROR_COMMITTED, "background after commit gave %d", int(s));
        else if (valid) RAYPACK_FUZZ_CHECK(s == RP_OK, "valid background rejected");
        else expect_error(s, "rp_scene_set_background");
        break;
      }
      case 4: commit(m); break;
      case 5: case 6: case 7: trace(in, m); break;
      case 8: render(in, m); break;
      case 9:
        rp_scene_release(m.scene);
        m = Model{};
        m.scene = rp_scene_new();
        RAYPACK_FUZZ_CHECK(m.scene != nullptr, "rp_scene_new failed");
        break;
      default: {
        null_scene_calls();
        const int v = int(in.u32());
        RAYPACK_FUZZ_CHECK(rp_status_message(RPstatus(v)) != nullptr, "no status message");
        RAYPACK_FUZZ_CHECK(rp_isa_supported(RPisa(v)) == 0 || (v >= 0 && v <= 3), "isa %d supported", v);
        RAYPACK_FUZZ_CHECK(rp_version() != nullptr && rp_version()[0] != '\0', "no version");
        break;
      }
    }
  }
  rp_scene_release(m.scene);
  return 0;
}

}  // namespace raypack::fuzz
