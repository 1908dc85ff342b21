// The C++ side of the Python binding's overhead benchmark (overhead.py):
// the same spheres and rays through raypack::intersect on SoA arrays, with
// the stream split into equal contiguous parts over std::threads.
//
//   raypack_stream_baseline RAYS_FILE THREADS REPEATS [HITS_FILE]
//
// RAYS_FILE: uint64 sphere count N, uint64 ray count M, then float32 arrays
// cx, cy, cz, radius (N each) and org_x, org_y, org_z, dir_x, dir_y, dir_z
// (M each). Prints one line of JSON: the wall seconds of each repeat and the
// CPU seconds of the process (all threads; on a shared machine the CPU time
// is the steadier measure of the work done). HITS_FILE
// receives the last repeat's t (M floats) and sphere (M int32) for checking.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <raypack/raypack.hpp>

namespace {

bool read_floats(std::FILE* f, std::vector<float>& v, std::size_t n) {
  v.resize(n);
  return std::fread(v.data(), sizeof(float), n, f) == n;
}

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "raypack_stream_baseline: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return fail("usage: raypack_stream_baseline RAYS_FILE THREADS REPEATS [HITS_FILE]");
  const unsigned threads_arg = unsigned(std::strtoul(argv[2], nullptr, 10));
  const unsigned threads = threads_arg != 0 ? threads_arg : std::max(1u, std::thread::hardware_concurrency());
  const int repeats = std::atoi(argv[3]);
  std::FILE* f = std::fopen(argv[1], "rb");
  if (f == nullptr) return fail(std::string("cannot open ") + argv[1]);
  uint64_t n = 0, m = 0;
  if (std::fread(&n, 8, 1, f) != 1 || std::fread(&m, 8, 1, f) != 1) return fail("short header");
  std::vector<float> sphere_cols[4], ray_cols[6];
  for (auto& c : sphere_cols)
    if (!read_floats(f, c, n)) return fail("short sphere data");
  for (auto& c : ray_cols)
    if (!read_floats(f, c, m)) return fail("short ray data");
  std::fclose(f);

  raypack::Scene scene;
  raypack::Status s = scene.add_spheres(n, sphere_cols[0].data(), sphere_cols[1].data(), sphere_cols[2].data(),
                                        sphere_cols[3].data());
  if (s.ok()) s = scene.commit();
  if (!s.ok()) return fail(s.message);

  const std::vector<float> tnear(m, 0.f), tfar(m, std::numeric_limits<float>::infinity());
  std::vector<float> t(m), nx(m), ny(m), nz(m);
  std::vector<int32_t> sphere(m);
  const raypack::RayStream rays{ray_cols[0].data(), ray_cols[1].data(), ray_cols[2].data(), ray_cols[3].data(),
                                ray_cols[4].data(), ray_cols[5].data(), tnear.data(), tfar.data()};

  // One part of the stream: every array offset by `begin`.
  auto trace = [&](std::size_t begin, std::size_t end) {
    const raypack::RayStream r{rays.org_x + begin, rays.org_y + begin, rays.org_z + begin, rays.dir_x + begin,
                               rays.dir_y + begin, rays.dir_z + begin, rays.tnear + begin, rays.tfar + begin};
    const raypack::HitStream h{t.data() + begin, sphere.data() + begin, nx.data() + begin, ny.data() + begin,
                               nz.data() + begin};
    const raypack::Status st = raypack::intersect(scene, raypack::Isa::Auto, raypack::Method::Stable,
                                                  raypack::Accel::Auto, end - begin, r, h);
    if (!st.ok()) std::fprintf(stderr, "raypack_stream_baseline: %s\n", st.message.c_str()), std::exit(1);
  };

  std::vector<double> wall, cpu;
  for (int rep = -1; rep < repeats; ++rep) {  // repeat -1 warms up
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    std::vector<std::thread> helpers;
    for (unsigned w = 1; w < threads; ++w) helpers.emplace_back(trace, m * w / threads, m * (w + 1) / threads);
    trace(0, m / threads);
    for (auto& h : helpers) h.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (rep >= 0) wall.push_back(seconds), cpu.push_back(cpu_seconds() - cpu_start);
  }
  std::printf("{\"threads\": %u, \"rays\": %llu", threads, static_cast<unsigned long long>(m));
  for (const auto& [name, v] : {std::pair{"seconds", &wall}, std::pair{"cpu_seconds", &cpu}}) {
    std::printf(", \"%s\": [", name);
    for (std::size_t i = 0; i < v->size(); ++i) std::printf("%s%.6f", i > 0 ? ", " : "", (*v)[i]);
    std::printf("]");
  }
  std::printf("}\n");

  if (argc > 4) {
    std::FILE* out = std::fopen(argv[4], "wb");
    if (out == nullptr) return fail(std::string("cannot write ") + argv[4]);
    std::fwrite(t.data(), sizeof(float), m, out);
    std::fwrite(sphere.data(), sizeof(int32_t), m, out);
    std::fclose(out);
  }
  return 0;
}
