// The subcommands of the `raypack` tool; each returns the process exit status
// (0 success, 1 failure while running, 2 bad usage or bad input).
#pragma once

#include <string>
#include <vector>

namespace raypack::tools {

using Args = std::vector<std::string>;

int run_render(const Args& args);
int run_info(const Args& args);
int run_profile(const Args& args);  // tools/cli/profile.cpp
int run_accuracy(const Args& args);  // tools/accuracy/accuracy_command.cpp

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace raypack::tools
