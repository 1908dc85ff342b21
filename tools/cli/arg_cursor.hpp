// A cursor over a subcommand's arguments: each option in turn, and the
// argument after it as its value.
#pragma once

#include <cstdlib>
#include <string>

#include "commands.hpp"

namespace raypack::tools {

/// Walks the arguments one by one; an option takes the argument after it as its value.
class ArgCursor {
 public:
  explicit ArgCursor(const Args& args) : args_(args) {}

  /// Moves to the next argument; false after the last.
  bool next() { return ++next_ <= args_.size(); }
  /// The argument the cursor stands on.
  const std::string& arg() const { return args_[next_ - 1]; }
  /// Takes the argument after this one as its value; false if there is none.
  bool value(std::string* out) {
    if (next_ >= args_.size()) return false;
    *out = args_[next_++];
    return true;
  }
  /// Takes the value as a whole number in [min, max]; otherwise false with an
  /// error naming the option, the range and what was given.
  bool count(unsigned long min, unsigned long max, unsigned long* out, std::string* error) {
    const std::string& option = arg();
    std::string v;
    if (value(&v) && !v.empty() && v.size() <= 10 && v.find_first_not_of("0123456789") == std::string::npos) {
      *out = std::strtoul(v.c_str(), nullptr, 10);
      if (*out >= min && *out <= max) return true;
    }
    *error = option + " needs an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" +
             v + "'";
    return false;
  }

 private:
  const Args& args_;
  std::size_t next_ = 0;
};

}  // namespace raypack::tools
