// The stage profiler (stage_profile.hpp): cut renders timed in rotation,
// medians, differences; the TSC rate; the hardware counters.
#include "stage_profile.hpp"

#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <x86intrin.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <vector>

namespace raypack::tools {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int open_counter(uint64_t config, std::string* why) {
  perf_event_attr attr;
  std::memset(&attr, 0, sizeof attr);
  attr.type = PERF_TYPE_HARDWARE;
  attr.size = sizeof attr;
  attr.config = config;
  attr.exclude_kernel = 1;
  attr.exclude_hv = 1;
  // This thread only (pid 0), on any CPU; counting starts at once.
  const long fd = syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0);
  if (fd < 0) *why = std::string("perf_event_open: ") + std::strerror(errno);
  return int(fd);
}

}  // namespace

double thread_cpu_ns() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
}

double tsc_ghz() {
  static const double rate = [] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const uint64_t c0 = __rdtsc();
    while (clock::now() - t0 < std::chrono::milliseconds(20)) {
    }
    const auto t1 = clock::now();
    const uint64_t c1 = __rdtsc();
    return double(c1 - c0) / double(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
  }();
  return rate;
}

HardwareCounters::HardwareCounters() {
  instructions_fd_ = open_counter(PERF_COUNT_HW_INSTRUCTIONS, &why_);
  if (instructions_fd_ >= 0) cycles_fd_ = open_counter(PERF_COUNT_HW_CPU_CYCLES, &why_);
  ok_ = instructions_fd_ >= 0 && cycles_fd_ >= 0;
  if (ok_) {
    // A counter that opens but never counts (some virtual machines) is none.
    uint64_t instructions = 0, cycles = 0;
    volatile double sink = 0.0;
    for (int i = 0; i < 100000; ++i) sink = sink + 1.0;
    read(&instructions, &cycles);
    if (instructions == 0 || cycles == 0) {
      ok_ = false;
      why_ = "perf_event_open: the counters read zero";
    }
  }
}

HardwareCounters::~HardwareCounters() {
  if (instructions_fd_ >= 0) close(instructions_fd_);
  if (cycles_fd_ >= 0) close(cycles_fd_);
}

void HardwareCounters::read(uint64_t* instructions, uint64_t* cycles) const {
  *instructions = *cycles = 0;
  if (instructions_fd_ >= 0 && ::read(instructions_fd_, instructions, sizeof *instructions) != sizeof *instructions)
    *instructions = 0;
  if (cycles_fd_ >= 0 && ::read(cycles_fd_, cycles, sizeof *cycles) != sizeof *cycles) *cycles = 0;
}

Status profile_stages(const Scene& scene, const Camera& camera, const RenderOptions& options, unsigned rounds,
                      StageProfile* out) {
  if (rounds == 0) return {StatusCode::InvalidArgument, "profile: rounds must be > 0"};
  std::vector<float> rgb;
  try {
    rgb.resize(std::size_t(camera.width) * camera.height * 3);
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, "profile: out of memory for the image"};
  }
  const HardwareCounters counters;
  // One thread renders on the calling thread (run_workers), so its CPU time
  // is the render's, robust when other work shares the machine; more threads
  // are timed by the wall clock.
  const bool one_thread = options.threads == 1;
  const bool count = counters.ok() && one_thread;
  constexpr int kCuts = kRenderStageCount;
  std::vector<double> ns[kCuts], instructions[kCuts], cycles[kCuts];
  RenderStats stats;
  // One untimed round, then `rounds` rounds; round r starts at cut r mod 8,
  // so a slow spell of the machine falls on every cut alike.
  for (unsigned r = 0; r <= rounds; ++r) {
    for (int j = 0; j < kCuts; ++j) {
      const int cut = int((r + unsigned(j)) % unsigned(kCuts));
      uint64_t i0 = 0, c0 = 0, i1 = 0, c1 = 0;
      if (count) counters.read(&i0, &c0);
      const double cpu0 = thread_cpu_ns();
      if (Status s = render_through(scene, camera, options, RenderStage(cut), rgb.data(), &stats); !s.ok()) return s;
      const double cpu1 = thread_cpu_ns();
      if (count) counters.read(&i1, &c1);
      if (r == 0) continue;
      ns[cut].push_back(one_thread ? cpu1 - cpu0 : stats.seconds * 1e9);
      instructions[cut].push_back(double(i1 - i0));
      cycles[cut].push_back(double(c1 - c0));
      if (cut == kCuts - 1) out->shadow_rays = stats.shadow_rays;
    }
  }
  out->isa = stats.isa;
  out->primary_rays = stats.primary_rays;
  out->rounds = rounds;
  out->tsc_ghz = tsc_ghz();
  out->counters = count;
  out->cpu_time = one_thread;
  out->counters_note = count ? "user-space instructions and core cycles (perf_event_open)"
                       : !counters.ok() ? counters.why()
                                        : "counters are read on one thread only (use --threads 1)";
  const double rays = double(std::max<uint64_t>(1, stats.primary_rays));
  StageCost previous;
  for (int k = 0; k < kCuts; ++k) {
    StageCost cut;
    cut.ns = median(ns[k]) / rays;
    cut.tsc = cut.ns * out->tsc_ghz;
    cut.instructions = median(instructions[k]) / rays;
    cut.cycles = median(cycles[k]) / rays;
    out->stage[k] = {cut.ns - previous.ns, cut.tsc - previous.tsc, cut.instructions - previous.instructions,
                     cut.cycles - previous.cycles};
    previous = cut;
  }
  out->total = previous;
  return {};
}

}  // namespace raypack::tools
