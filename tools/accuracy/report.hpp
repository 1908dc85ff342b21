// The accuracy harness's output: per-case table and per-method summary on the
// terminal, everything as JSON.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "measure.hpp"

namespace raypack::accuracy {

/// Totals over a set of case results, samples pooled.
struct Summary {
  Method method = Method::Stable;
  Isa isa = Isa::Scalar;
  std::string scope;  ///< "suite" (all but near-surface cases), "near_surface", "all"
  Directions directions = Directions::Unit;
  std::size_t cases = 0, rays = 0, undecidable = 0, false_hits = 0, false_misses = 0, missed_near_hits = 0;
  double worst_misclassified_bands = 0.0;
  Spread t_ulps, t_rel, t_cond, normal_rad, normal_cond;
  std::size_t shadow_rays = 0, self_intersections = 0, origin_inside = 0, false_occlusions = 0,
              missed_occlusions = 0, gaps_swallowed = 0;
};

/// One summary per method, ISA, directions style and scope.
std::vector<Summary> summarise(const std::vector<CaseResult>& results);

void print_table(FILE* out, const std::vector<CaseResult>& results, const std::vector<Summary>& summaries);

/// Writes the JSON report; false with `error` set if the file cannot be written.
bool write_json(const std::string& path, const std::vector<AccuracyCase>& cases,
                const std::vector<CaseResult>& results, const std::vector<Summary>& summaries,
                std::size_t rays_per_case, uint64_t seed, std::string* error);

}  // namespace raypack::accuracy
