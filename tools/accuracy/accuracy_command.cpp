// `raypack accuracy`: the stress suite for every method and ISA against the
// __float128 reference, as a table and (with --json) a JSON report.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/arg_cursor.hpp"
#include "cli/commands.hpp"
#include "report.hpp"

namespace raypack::tools {
namespace {

void accuracy_usage(FILE* out) {
  std::fprintf(out,
               "usage: raypack accuracy [options]\n"
               "\n"
               "Runs the accuracy stress suite (far and near-tangent spheres, a ground sphere\n"
               "and a planet seen from near their surface, a sphere 1e6 from the origin, origins\n"
               "inside large spheres, thin shells, touching spheres) through raypack::intersect\n"
               "and raypack::occluded, and judges each answer against a __float128 reference\n"
               "computed from the same float inputs. Occlusion rays start where the renderer\n"
               "starts them, from the kernel's own hits.\n"
               "\n"
               "  --rays N        primary rays per case (default 2000)\n"
               "  --seed S        seed of the ray generator (default 1)\n"
               "  --method M      stable|naive|geometric|precise|all, comma-separated (default all)\n"
               "  --isa I         scalar|avx2|avx512|all, comma-separated (default all the CPU supports)\n"
               "  --case TEXT     only cases whose name contains TEXT (repeatable)\n"
               "  --directions D  unit|given|scaled|all, comma-separated (default all): how the\n"
               "                  rays' directions reach the kernel (float length exactly 1; the\n"
               "                  float rounding of the unit vector; that times 10^U(-3, 3))\n"
               "  --list          list the cases and exit\n"
               "  --json FILE     also write the full report as JSON\n"
               "  --quiet         no progress on stderr\n"
               "\n"
               "Exit status 0 when the run completed (whatever it found), 2 on bad usage.\n");
}

int bad(const std::string& message) {
  std::fprintf(stderr, "raypack accuracy: %s\n", message.c_str());
  return kExitBadInput;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::size_t end = comma == std::string::npos ? s.size() : comma;
    if (end > start) out.push_back(s.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool parse_count(const std::string& s, unsigned long long max, unsigned long long* out) {
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *out = std::strtoull(s.c_str(), nullptr, 10);
  return *out <= max;
}

}  // namespace

int run_accuracy(const Args& args) {
  unsigned long long rays = 2000, seed = 1;
  std::vector<Method> methods;
  std::vector<Isa> isas;
  std::vector<std::string> filters;
  std::vector<accuracy::Directions> styles;
  std::string json_path;
  bool quiet = false, list = false;
  for (ArgCursor cursor(args); cursor.next();) {
    const std::string& a = cursor.arg();
    std::string v;
    if (a == "--help" || a == "-h") {
      accuracy_usage(stdout);
      return kExitOk;
    } else if (a == "--rays") {
      if (!cursor.value(&v) || !parse_count(v, 100000000ull, &rays) || rays == 0)
        return bad("--rays needs a whole number from 1 to 100000000, got '" + v + "'");
    } else if (a == "--seed") {
      if (!cursor.value(&v) || !parse_count(v, ~0ull, &seed)) return bad("--seed needs a whole number, got '" + v + "'");
    } else if (a == "--method") {
      if (!cursor.value(&v)) return bad("--method needs a value");
      for (const std::string& name : split(v)) {
        Method m;
        if (name == "all") {
          methods.insert(methods.end(), {Method::Stable, Method::Naive, Method::Geometric, Method::Precise});
        } else if (parse_method(name, &m)) {
          methods.push_back(m);
        } else {
          return bad("--method: unknown method '" + name + "' (stable|naive|geometric|precise|all)");
        }
      }
    } else if (a == "--isa") {
      if (!cursor.value(&v)) return bad("--isa needs a value");
      for (const std::string& name : split(v)) {
        Isa isa;
        if (name == "all") {
          for (Isa each : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
            if (isa_supported(each)) isas.push_back(each);
        } else if (parse_isa(name, &isa) && isa != Isa::Auto) {
          if (!isa_supported(isa)) return bad("--isa: " + name + " is not supported on this CPU/OS");
          isas.push_back(isa);
        } else {
          return bad("--isa: unknown ISA '" + name + "' (scalar|avx2|avx512|all)");
        }
      }
    } else if (a == "--case") {
      if (!cursor.value(&v) || v.empty()) return bad("--case needs a text");
      filters.push_back(v);
    } else if (a == "--directions") {
      if (!cursor.value(&v)) return bad("--directions needs a value");
      for (const std::string& name : split(v)) {
        bool known = false;
        for (accuracy::Directions d :
             {accuracy::Directions::Unit, accuracy::Directions::Given, accuracy::Directions::Scaled}) {
          if (name == "all" || name == accuracy::directions_name(d)) styles.push_back(d), known = true;
        }
        if (!known) return bad("--directions: unknown style '" + name + "' (unit|given|scaled|all)");
      }
    } else if (a == "--json") {
      if (!cursor.value(&v) || v.empty()) return bad("--json needs a file name");
      json_path = v;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--list") {
      list = true;
    } else {
      return bad("unknown option '" + a + "' (see --help)");
    }
  }
  if (methods.empty()) methods = {Method::Stable, Method::Naive, Method::Geometric, Method::Precise};
  // Each method and ISA once, in the order given.
  auto dedupe = [](auto* v) {
    for (std::size_t i = 0; i < v->size(); ++i)
      for (std::size_t j = v->size(); j-- > i + 1;)
        if ((*v)[j] == (*v)[i]) v->erase(v->begin() + std::ptrdiff_t(j));
  };
  dedupe(&methods);
  if (isas.empty())
    for (Isa each : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
      if (isa_supported(each)) isas.push_back(each);
  dedupe(&isas);

  std::vector<accuracy::AccuracyCase> suite;
  for (accuracy::AccuracyCase& c : accuracy::build_suite(std::size_t(rays), seed)) {
    bool keep = filters.empty();
    for (const std::string& f : filters) keep = keep || c.name.find(f) != std::string::npos;
    bool style = styles.empty();
    for (accuracy::Directions d : styles) style = style || c.directions == d;
    keep = keep && style;
    if (keep) suite.push_back(std::move(c));
  }
  if (suite.empty()) return bad("no case matches --case");
  if (list) {
    for (const accuracy::AccuracyCase& c : suite)
      std::printf("%-34s %-10s spheres %zu  distance/radius %g%s\n", c.name.c_str(), c.group.c_str(),
                  c.spheres.size(), c.distance_ratio, c.near_surface ? "  (origins near the surface)" : "");
    return kExitOk;
  }

  std::vector<accuracy::CaseResult> results;
  const std::size_t total = suite.size() * methods.size() * isas.size();
  for (std::size_t ci = 0; ci < suite.size(); ++ci) {
    const accuracy::AccuracyCase& c = suite[ci];
    if (!quiet) std::fprintf(stderr, "\r  [%zu/%zu] %-34s reference...        ", results.size(), total, c.name.c_str());
    const accuracy::CaseReference ref = accuracy::reference_for(c);
    for (Method m : methods) {
      for (Isa isa : isas) {
        if (!quiet)
          std::fprintf(stderr, "\r  [%zu/%zu] %-34s %-9s %-7s", results.size() + 1, total, c.name.c_str(),
                       method_name(m), isa_name(isa));
        accuracy::CaseResult r;
        std::string error;
        if (!accuracy::measure_case(c, ref, m, isa, &r, &error)) {
          std::fprintf(stderr, "\nraypack accuracy: case %s, %s/%s: %s\n", c.name.c_str(), method_name(m),
                       isa_name(isa), error.c_str());
          return kExitFailure;
        }
        results.push_back(std::move(r));
      }
    }
  }
  if (!quiet) std::fprintf(stderr, "\r%70s\r", "");
  const std::vector<accuracy::Summary> summaries = accuracy::summarise(results);
  accuracy::print_table(stdout, results, summaries);
  if (!json_path.empty()) {
    std::string error;
    if (!accuracy::write_json(json_path, suite, results, summaries, std::size_t(rays), seed, &error)) {
      std::fprintf(stderr, "raypack accuracy: %s\n", error.c_str());
      return kExitFailure;
    }
    std::printf("wrote %s\n", json_path.c_str());
  }
  return kExitOk;
}

}  // namespace raypack::tools
