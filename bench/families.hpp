// Benchmark registration shared by the raypack and baseline families: skipped
// entries, the cached agreement check, and how rays per second are reported.
#pragma once

#include <benchmark/benchmark.h>

#include <functional>
#include <string>

#include "image_check.hpp"
#include "raypack/raypack.hpp"

namespace raypack::bench {

void register_raypack_families();
void register_baseline_families();
/// Each render stage timed per ray (families_profile.cpp).
void register_profile_families();
/// Incoherent and camera ray streams, raypack and Embree (families_streams.cpp).
void register_stream_families();
/// Framebuffer writes alone, in the renderer's tile order and in row order (families_floor.cpp).
void register_floor_families();

/// An entry that appears in the output as skipped with `why` (never dropped silently).
void register_skipped(const std::string& name, const std::string& why);

/// Runs `check` once per key (benchmarks are re-entered for every repetition)
/// and returns its verdict; a failed verdict must abort the benchmark.
const CheckResult& checked(const std::string& key, const std::function<CheckResult()>& check);

/// Skips the benchmark with the check's message when it failed; true if it passed.
bool require(benchmark::State& state, const CheckResult& result);

/// Labels the result with what its check compared against (raypack brute force or BVH).
void label_reference(benchmark::State& state, Accel reference);

/// items/s = primary + shadow rays (or only primary), plus primary and shadow
/// rays per second as separate counters.
void report_frame(benchmark::State& state, const FrameStats& frame, bool with_shadows);

/// Milliseconds; one-thread runs are timed by the thread's CPU time (robust
/// when other work shares the machine), all-core runs by wall-clock time.
benchmark::internal::Benchmark* timing(benchmark::internal::Benchmark* b, unsigned threads);
/// The scene-build families (raypack's and Embree's): manual time in ms.
/// Each run of a build benchmark (each repetition) builds its scene once
/// untimed before its timed builds: the first build in a process takes fresh
/// memory from the kernel and varies most, and with the suite's short
/// minimum time a large scene is timed by a single build.
benchmark::internal::Benchmark* build_timing(benchmark::internal::Benchmark* b);

/// Brute-force tests per second guessed per path, one core, for deciding what
/// finishes in reasonable time (the guesses are low on purpose).
inline constexpr double kScalarTestsPerSecond = 0.3e9;
inline constexpr double kAvx2TestsPerSecond = 1.5e9;
inline constexpr double kAvx512TestsPerSecond = 2.5e9;
inline constexpr double kTextbookTestsPerSecond = 0.3e9;

/// Seconds for one brute-force frame (primary plus shadow rays) of `scene` on `threads` threads.
double brute_force_frame_seconds(const std::string& scene, double tests_per_second, unsigned threads);
/// True if raypack's reference image of `scene` can be made by brute force
/// (best ISA, all cores) within a few of the suite's frame limits; it is made once.
bool reference_brute_force_ok(const std::string& scene);
/// Marks `name` as needing the BVH when `what` (brute force, `seconds` long)
/// takes longer than `limit_factor` times the suite's frame limit.
bool too_slow(const std::string& name, double seconds, double limit_factor = 1.0,
              const char* what = "a brute-force frame");

}  // namespace raypack::bench
