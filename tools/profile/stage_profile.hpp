// Times a render stage by stage: the render cut after each stage
// (raypack/profile.hpp), every cut in turn, round after round, and each
// stage as the difference of two cuts' medians; instructions and cycles
// too where perf_event_open gives the CPU's counters. Used by
// `raypack profile` and the bench's profile family.
#pragma once

#include <cstdint>
#include <string>

#include "raypack/profile.hpp"

namespace raypack::tools {

/// Per primary ray. Counter fields are meaningful only when the profile's
/// `counters` is set.
struct StageCost {
  double ns = 0.0;            ///< time (the thread's CPU time on one thread, else wall)
  double tsc = 0.0;           ///< the same time in TSC ticks (ns x the measured TSC rate)
  double instructions = 0.0;  ///< retired instructions, user space
  double cycles = 0.0;        ///< core cycles, user space
};

struct StageProfile {
  Isa isa = Isa::Auto;  ///< the path that ran
  uint64_t primary_rays = 0, shadow_rays = 0;
  unsigned rounds = 0;
  double tsc_ghz = 0.0;
  /// stage[k] = median of the render cut after k minus median of the cut
  /// before it (noise can make a small stage slightly negative).
  StageCost stage[kRenderStageCount];
  StageCost total;  ///< the whole render (the median of the uncut render)
  bool cpu_time = false;  ///< timed by the calling thread's CPU time (one thread), else wall time
  bool counters = false;
  std::string counters_note;  ///< why there are no counters, or which
};

/// The calling thread's CPU time in ns.
double thread_cpu_ns();

/// TSC ticks per nanosecond, measured once against the steady clock.
double tsc_ghz();

/// Opens the calling thread's instruction and cycle counters; false (and
/// `why` says why) where the kernel or the machine gives none.
class HardwareCounters {
 public:
  HardwareCounters();
  ~HardwareCounters();
  HardwareCounters(const HardwareCounters&) = delete;
  HardwareCounters& operator=(const HardwareCounters&) = delete;
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  void read(uint64_t* instructions, uint64_t* cycles) const;

 private:
  int instructions_fd_ = -1, cycles_fd_ = -1;
  bool ok_ = false;
  std::string why_;
};

/// Profiles `rounds` rounds (after one untimed) of every cut render of the
/// scene with `options` (options.isa must be a concrete path or Auto).
/// On one thread each render is timed by the calling thread's CPU time,
/// setup included (it falls into the first stage, tile culling); counters
/// are read on the calling thread, so only then. More threads: wall time of
/// the tiles (RenderStats::seconds).
Status profile_stages(const Scene& scene, const Camera& camera, const RenderOptions& options, unsigned rounds,
                      StageProfile* out);

}  // namespace raypack::tools
