// Table and JSON of the accuracy harness.
#include "report.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <tuple>
#include <nlohmann/json.hpp>

namespace raypack::accuracy {
namespace {

using nlohmann::json;

void add(Summary* s, const CaseResult& r, std::vector<std::vector<double>>* pools) {
  ++s->cases;
  s->rays += r.rays, s->undecidable += r.undecidable;
  s->false_hits += r.false_hits, s->false_misses += r.false_misses, s->missed_near_hits += r.missed_near_hits;
  s->worst_misclassified_bands = std::max(s->worst_misclassified_bands, r.worst_misclassified_bands);
  s->shadow_rays += r.shadow_rays, s->self_intersections += r.self_intersections;
  s->origin_inside += r.origin_inside, s->false_occlusions += r.false_occlusions;
  s->missed_occlusions += r.missed_occlusions, s->gaps_swallowed += r.gaps_swallowed;
  const std::vector<double>* samples[5] = {&r.t_ulps, &r.t_rel, &r.t_cond, &r.normal_rad, &r.normal_cond};
  for (int k = 0; k < 5; ++k) (*pools)[k].insert((*pools)[k].end(), samples[k]->begin(), samples[k]->end());
}

json spread_json(const Spread& s) { return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}}; }

json counts_json(std::size_t rays, std::size_t undecidable, std::size_t false_hits, std::size_t false_misses,
                 std::size_t missed_near, double bands) {
  return {{"rays", rays},           {"undecidable", undecidable},
          {"false_hits", false_hits}, {"false_misses", false_misses},
          {"missed_near_hits", missed_near}, {"worst_misclassified_bands", bands}};
}

json shadow_json(std::size_t rays, std::size_t self, std::size_t inside, std::size_t false_occ,
                 std::size_t missed, std::size_t gaps) {
  return {{"rays", rays},
          {"self_intersections", self},
          {"self_intersection_rate", rays ? double(self) / double(rays) : 0.0},
          {"origin_inside", inside},
          {"false_occlusions", false_occ},
          {"missed_occlusions", missed},
          {"gaps_swallowed", gaps}};
}

}  // namespace

std::vector<Summary> summarise(const std::vector<CaseResult>& results) {
  std::map<std::tuple<int, int, int, std::string>, std::pair<Summary, std::vector<std::vector<double>>>> groups;
  for (const CaseResult& r : results) {
    for (const char* scope : {"all", r.near_surface ? "near_surface" : "suite"}) {
      auto& g = groups[{int(r.method), int(r.isa), int(r.directions), scope}];
      g.first.method = r.method, g.first.isa = r.isa, g.first.scope = scope, g.first.directions = r.directions;
      g.second.resize(5);
      add(&g.first, r, &g.second);
    }
  }
  std::vector<Summary> out;
  for (auto& [key, g] : groups) {
    g.first.t_ulps = spread_of(g.second[0]);
    g.first.t_rel = spread_of(g.second[1]);
    g.first.t_cond = spread_of(g.second[2]);
    g.first.normal_rad = spread_of(g.second[3]);
    g.first.normal_cond = spread_of(g.second[4]);
    out.push_back(g.first);
  }
  return out;
}

void print_table(FILE* out, const std::vector<CaseResult>& results, const std::vector<Summary>& summaries) {
  // Per case and method: the worst over the ISAs measured (they should agree bit for bit).
  std::fprintf(out, "%-34s %-9s %6s %5s %5s %5s %6s %9s %9s %9s %7s %8s %6s %5s %5s %5s  %s\n", "case", "method",
               "undec", "fhit", "fmiss", "mnear", "bands", "t_ulp_med", "t_ulp_p99", "t_ulp_max", "tc_max", "norm_max",
               "shadow", "self", "s_err", "gaps", "isas");
  for (std::size_t i = 0; i < results.size();) {
    std::size_t j = i;
    CaseResult w = results[i];
    Spread ulp = spread_of(w.t_ulps), norm = spread_of(w.normal_rad), cond = spread_of(w.t_cond);
    bool same = true;
    std::size_t shadow_errors = 0;
    std::string isas;
    for (; j < results.size() && results[j].case_name == w.case_name && results[j].method == w.method; ++j) {
      const CaseResult& r = results[j];
      isas += std::string(isas.empty() ? "" : ",") + isa_name(r.isa);
      same = same && r.answer_hash == w.answer_hash;
      const Spread u = spread_of(r.t_ulps), n = spread_of(r.normal_rad);
      cond.max = std::max(cond.max, spread_of(r.t_cond).max);
      ulp = {std::max(ulp.median, u.median), std::max(ulp.p99, u.p99), std::max(ulp.max, u.max)};
      norm.max = std::max(norm.max, n.max);
      w.false_hits = std::max(w.false_hits, r.false_hits), w.false_misses = std::max(w.false_misses, r.false_misses);
      w.missed_near_hits = std::max(w.missed_near_hits, r.missed_near_hits);
      w.self_intersections = std::max(w.self_intersections, r.self_intersections);
      shadow_errors = std::max(shadow_errors, r.false_occlusions + r.missed_occlusions);
      w.gaps_swallowed = std::max(w.gaps_swallowed, r.gaps_swallowed);
      w.worst_misclassified_bands = std::max(w.worst_misclassified_bands, r.worst_misclassified_bands);
    }
    std::fprintf(out, "%-34s %-9s %6zu %5zu %5zu %5zu %6.3g %9.3g %9.3g %9.3g %7.3g %8.2g %6zu %5zu %5zu %5zu  %s%s\n",
                 w.case_name.c_str(), method_name(w.method), w.undecidable, w.false_hits, w.false_misses,
                 w.missed_near_hits, w.worst_misclassified_bands, ulp.median, ulp.p99, ulp.max, cond.max, norm.max,
                 w.shadow_rays, w.self_intersections, shadow_errors, w.gaps_swallowed,
                 isas.c_str(), same ? " (bit-identical)" : " (DIFFER)");
    i = j;
  }
  std::fprintf(out, "\nsummary (suite: all cases but the near-surface ones; near_surface: origins near a surface;\n"
                   "dirs: unit = float length exactly 1, given = float rounding of the unit vector, scaled =\n"
                   "that times 10^U(-3, 3))\n");
  std::fprintf(out, "%-9s %-7s %-6s %-12s %7s %6s %5s %5s %5s %9s %9s %9s %9s %7s %7s %9s %7s %6s %5s %5s %5s\n", "method",
               "isa", "dirs", "scope", "rays", "undec", "fhit", "fmiss", "mnear", "t_ulp_med", "t_ulp_p99", "t_ulp_max",
               "t_rel_max", "tc_p99", "tc_max", "norm_p99", "nc_max", "shadow", "self", "s_err", "gaps");
  for (const Summary& s : summaries) {
    if (s.scope == "all") continue;
    std::fprintf(out, "%-9s %-7s %-6s %-12s %7zu %6zu %5zu %5zu %5zu %9.3g %9.3g %9.3g %9.2e %7.3g %7.3g %9.2e %7.3g %6zu %5zu %5zu %5zu\n",
                 method_name(s.method), isa_name(s.isa), directions_name(s.directions), s.scope.c_str(), s.rays, s.undecidable, s.false_hits,
                 s.false_misses, s.missed_near_hits, s.t_ulps.median, s.t_ulps.p99, s.t_ulps.max, s.t_rel.max,
                 s.t_cond.p99, s.t_cond.max, s.normal_rad.p99, s.normal_cond.max, s.shadow_rays, s.self_intersections, s.false_occlusions + s.missed_occlusions,
                 s.gaps_swallowed);
  }
  std::fprintf(out,
               "\nundec: rays within the band the float inputs cannot decide (not judged); fhit/fmiss: false\n"
               "hits/misses outside it; mnear: a farther surface reported in place of a nearer one; bands: worst\n"
               "misclassified ray's distance from the silhouette in band widths; t_ulp: |t - t_ref| in ulps of\n"
               "t_ref; tc: t error over (ulp/2 + the t change half-ulp input moves cause), ~1 for a backward-\n"
               "stable method; norm: normal angle error (rad); nc: the same for the normal; shadow: occlusion rays; self: blocked by their own sphere;\n"
               "s_err: false or missed occlusions; gaps: blocker at the exact hit point skipped.\n");
}

bool write_json(const std::string& path, const std::vector<AccuracyCase>& cases,
                const std::vector<CaseResult>& results, const std::vector<Summary>& summaries,
                std::size_t rays_per_case, uint64_t seed, std::string* error) {
  json doc;
  doc["tool"] = "raypack accuracy";
  doc["version"] = version();
  doc["cpu"] = cpu_name();
  doc["rays_per_case"] = rays_per_case;
  doc["seed"] = seed;
  doc["band"] =
      "a ray is undecidable when, for some sphere, | |perp| - r | <= 1/2 sum_i |perp_i|/|perp| (ulp(o_i) + "
      "ulp(c_i) + |t_foot| ulp(d_i)) + 1/2 ulp(r), or two hits are closer in t than their bands";
  json jc = json::array();
  for (const AccuracyCase& c : cases) {
    json spheres = json::array();
    for (const RefSphere& s : c.spheres)
      spheres.push_back({{"center", {s.center[0], s.center[1], s.center[2]}}, {"radius", s.radius}});
    jc.push_back({{"name", c.name}, {"group", c.group}, {"directions", directions_name(c.directions)},
                  {"distance_ratio", c.distance_ratio},
                  {"near_surface", c.near_surface}, {"spheres", spheres}, {"rays", c.rays.size()},
                  {"light_direction", {c.light_direction[0], c.light_direction[1], c.light_direction[2]}}});
  }
  doc["cases"] = jc;
  json jr = json::array();
  for (const CaseResult& r : results) {
    json e = counts_json(r.rays, r.undecidable, r.false_hits, r.false_misses, r.missed_near_hits,
                         r.worst_misclassified_bands);
    e["case"] = r.case_name, e["group"] = r.group, e["distance_ratio"] = r.distance_ratio;
    e["directions"] = directions_name(r.directions);
    e["near_surface"] = r.near_surface;
    e["method"] = method_name(r.method), e["isa"] = isa_name(r.isa);
    e["reference_hits"] = r.reference_hits;
    e["t_ulps"] = spread_json(spread_of(r.t_ulps));
    e["t_rel"] = spread_json(spread_of(r.t_rel));
    e["t_cond"] = spread_json(spread_of(r.t_cond));
    e["normal_rad"] = spread_json(spread_of(r.normal_rad));
    e["normal_cond"] = spread_json(spread_of(r.normal_cond));
    e["shadow"] = shadow_json(r.shadow_rays, r.self_intersections, r.origin_inside, r.false_occlusions,
                              r.missed_occlusions, r.gaps_swallowed);
    e["shadow"]["undecidable"] = r.shadow_undecidable;
    e["shadow"]["reference_blocked"] = r.reference_blocked;
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", (unsigned long long)r.answer_hash);
    e["answer_hash"] = hash;
    e["seconds"] = r.seconds;
    jr.push_back(e);
  }
  doc["results"] = jr;
  json js = json::array();
  for (const Summary& s : summaries) {
    json e = counts_json(s.rays, s.undecidable, s.false_hits, s.false_misses, s.missed_near_hits,
                         s.worst_misclassified_bands);
    e["method"] = method_name(s.method), e["isa"] = isa_name(s.isa), e["scope"] = s.scope, e["cases"] = s.cases;
    e["directions"] = directions_name(s.directions);
    e["t_ulps"] = spread_json(s.t_ulps);
    e["t_rel"] = spread_json(s.t_rel);
    e["t_cond"] = spread_json(s.t_cond);
    e["normal_rad"] = spread_json(s.normal_rad);
    e["normal_cond"] = spread_json(s.normal_cond);
    e["shadow"] = shadow_json(s.shadow_rays, s.self_intersections, s.origin_inside, s.false_occlusions,
                              s.missed_occlusions, s.gaps_swallowed);
    js.push_back(e);
  }
  doc["summary"] = js;
  std::ofstream file(path);
  if (!file) {
    *error = "cannot write " + path;
    return false;
  }
  file << doc.dump(2) << "\n";
  if (!file) {
    *error = "error writing " + path;
    return false;
  }
  return true;
}

}  // namespace raypack::accuracy
