// The library's Status as Python exceptions, and its ray-stream messages in
// the Python arguments' names.
#pragma once

#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

#include <raypack/raypack.hpp>

namespace raypack::python {

namespace py = pybind11;

/// Registers raypack.NotCommittedError and raypack.UnsupportedIsaError
/// (both RuntimeError) on the module; call once at import.
void register_errors(py::module_& m);

/// Throws the Python exception for a failed status: InvalidArgument is a
/// ValueError, NotCommitted a NotCommittedError, UnsupportedIsa an
/// UnsupportedIsaError, OutOfMemory a MemoryError; the message is the library's.
void throw_status(const Status& status);

/// The library names a stream's rays by its SoA fields and by the index in
/// the call ("intersect: rays.org_x[12] is nan"); the binding traces a stream
/// in chunks, so this rewrites them into the caller's arguments and indices
/// ("intersect: origins[4108, 0] is nan"), `begin` being the chunk's first ray.
std::string stream_message(const std::string& message, std::size_t begin);

}  // namespace raypack::python
