// The `raypack` command: render scenes to images, report the CPU's paths,
// profile a render stage by stage, measure accuracy.
#include <cstdio>
#include <cstring>

#include "commands.hpp"

namespace {

void usage(FILE* out) {
  std::fprintf(out,
               "usage: raypack <command> [options]\n"
               "\n"
               "commands:\n"
               "  render   render a scene to PNG or PFM and print rays per second\n"
               "  info     show the CPU's SIMD paths, the one auto-dispatch picks, and versions\n"
               "  profile  time each stage of a render per ray on every ISA, SIMD over scalar per stage\n"
               "  accuracy measure every method and ISA against a quad-precision reference\n"
               "\n"
               "Run 'raypack <command> --help' for the options of a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace raypack::tools;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::string command = argv[1];
  const Args args(argv + 2, argv + argc);
  if (command == "render") return run_render(args);
  if (command == "info") return run_info(args);
  if (command == "profile") return run_profile(args);
  if (command == "accuracy") return run_accuracy(args);
  std::fprintf(stderr, "raypack: unknown command '%s'\n\n", command.c_str());
  usage(stderr);
  return kExitBadInput;
}
