// The library's Status as Python exceptions (see errors.hpp).
#include "errors.hpp"

#include <cctype>

namespace raypack::python {
namespace {

py::handle not_committed_error;
py::handle unsupported_isa_error;

/// Reads the decimal number at s[pos], moving pos past it; false if none.
bool read_index(const std::string& s, std::size_t* pos, std::size_t* value) {
  std::size_t p = *pos, v = 0;
  if (p >= s.size() || !std::isdigit(static_cast<unsigned char>(s[p]))) return false;
  for (; p < s.size() && std::isdigit(static_cast<unsigned char>(s[p])); ++p) v = v * 10 + std::size_t(s[p] - '0');
  *pos = p;
  *value = v;
  return true;
}

}  // namespace

void register_errors(py::module_& m) {
  // The handles live as long as the module (they are attributes of it).
  not_committed_error = PyErr_NewExceptionWithDoc(
      "raypack.NotCommittedError",
      "The scene is traced or rendered before commit(), changed after it, or released.",
      PyExc_RuntimeError, nullptr);
  unsupported_isa_error = PyErr_NewExceptionWithDoc(
      "raypack.UnsupportedIsaError", "The requested instruction set is not available on this CPU/OS.",
      PyExc_RuntimeError, nullptr);
  m.add_object("NotCommittedError", not_committed_error);
  m.add_object("UnsupportedIsaError", unsupported_isa_error);
}

void throw_status(const Status& status) {
  switch (status.code) {
    case StatusCode::Ok:
      return;
    case StatusCode::InvalidArgument:
      throw py::value_error(status.message);
    case StatusCode::NotCommitted:
      PyErr_SetString(not_committed_error.ptr(), status.message.c_str());
      throw py::error_already_set();
    case StatusCode::UnsupportedIsa:
      PyErr_SetString(unsupported_isa_error.ptr(), status.message.c_str());
      throw py::error_already_set();
    case StatusCode::OutOfMemory:
      PyErr_SetString(PyExc_MemoryError, status.message.c_str());
      throw py::error_already_set();
  }
  throw std::runtime_error(status.message);
}

std::string stream_message(const std::string& message, std::size_t begin) {
  struct Field {
    const char* library;  // the field as the library names it, up to its '['
    const char* python;   // the argument it comes from
    const char* column;   // ", 0]" for a component of an (M, 3) array, "]" for an (M,) one
  };
  static const Field fields[] = {
      {"rays.org_x[", "origins[", ", 0]"}, {"rays.org_y[", "origins[", ", 1]"},
      {"rays.org_z[", "origins[", ", 2]"}, {"rays.dir_x[", "directions[", ", 0]"},
      {"rays.dir_y[", "directions[", ", 1]"}, {"rays.dir_z[", "directions[", ", 2]"},
      {"rays.tnear[", "tnear[", "]"},       {"rays.tfar[", "tfar[", "]"},
      {"rays direction ", "directions[", "]"}};
  for (const Field& f : fields) {
    const std::size_t at = message.find(f.library);
    if (at == std::string::npos) continue;
    const std::size_t length = std::char_traits<char>::length(f.library);
    std::size_t pos = at + length, index = 0;
    if (!read_index(message, &pos, &index)) continue;
    if (f.library[length - 1] == '[') {
      if (pos >= message.size() || message[pos] != ']') continue;
      ++pos;  // the library's closing bracket; ours comes from `column`
    }
    return message.substr(0, at) + f.python + std::to_string(begin + index) + f.column + message.substr(pos);
  }
  // A message about no particular ray (a null pointer, an unknown method).
  return message;
}

}  // namespace raypack::python
