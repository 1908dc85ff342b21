// numpy arguments as views the C++ API can read: (M, 3) point/vector arrays,
// (M,) or scalar ray ranges, and the ValueErrors that name a wrong shape.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

namespace raypack::python {

namespace py = pybind11;

/// "(5, 2)", "(5,)", "()": a shape as Python prints it.
std::string shape_text(const py::array& a);

/// A float32 array of any layout, converted once if its dtype is not
/// float32 (bool, integer and float dtypes only; anything else is a
/// ValueError naming `name`).
py::array float32_array(const py::handle& obj, const char* name);

/// An (M, 3) float32 array read in place through its strides. Each ray's
/// three components are gathered into SoA scratch a chunk at a time; where
/// the columns are already contiguous (a Fortran-order or transposed SoA
/// array) the C++ API reads them directly.
class Vec3Array {
 public:
  Vec3Array() = default;
  /// Checks the shape (ValueError "name: expected shape (M, 3), got ...").
  Vec3Array(const py::handle& obj, const char* name);

  std::size_t size() const { return count_; }
  /// True where column k is `count` consecutive floats (no gather needed).
  bool columns_contiguous() const { return stride_row_ == ptrdiff_t(sizeof(float)); }
  /// Rays [begin, begin + n) as three SoA pointers: the array's own columns
  /// when they are contiguous, else `scratch` (3 * n floats) filled from the array.
  void columns(std::size_t begin, std::size_t n, float* scratch, const float* out[3]) const;

 private:
  py::array array_;
  const char* data_ = nullptr;
  std::size_t count_ = 0;
  ptrdiff_t stride_row_ = 0;  // bytes from ray i to ray i + 1
  ptrdiff_t stride_col_ = 0;  // bytes from component k to k + 1
};

/// tnear or tfar: one number for every ray, or an (M,) array read through its stride.
class RangeArray {
 public:
  RangeArray() = default;
  /// `obj` None gives `fallback` for every ray; a NaN scalar is a ValueError.
  RangeArray(const py::handle& obj, const char* name, std::size_t count, float fallback);

  bool is_scalar() const { return data_ == nullptr; }
  float scalar() const { return scalar_; }
  /// Rays [begin, begin + n): the array itself when contiguous, else `scratch`
  /// filled from it; for a scalar, `filled` (already holding the value).
  const float* values(std::size_t begin, std::size_t n, float* scratch, const float* filled) const;

 private:
  py::array array_;
  const char* data_ = nullptr;
  ptrdiff_t stride_ = 0;
  float scalar_ = 0.f;
};

/// Three numbers (a position, a colour) from any sequence or array:
/// ValueError "name: expected 3 numbers, got shape ..." otherwise.
void read_vec3(const py::handle& obj, const char* name, float out[3]);

}  // namespace raypack::python
