// numpy arguments as views the C++ API can read (see arrays.hpp).
#include "arrays.hpp"

#include <emmintrin.h>  // SSE2

#include <cmath>
#include <cstring>

namespace raypack::python {
namespace {

void deinterleave(const float* __restrict xyz, std::size_t n, float* __restrict x, float* __restrict y,
                  float* __restrict z) {
  std::size_t i = 0;
  // Four rows at a time by SSE2 shuffles (in the x86-64 baseline the module
  // is built for; g++ does not vectorise the stride-3 loop for it).
  for (; i + 4 <= n; i += 4) {
    const __m128 a = _mm_loadu_ps(xyz + 3 * i);      // x0 y0 z0 x1
    const __m128 b = _mm_loadu_ps(xyz + 3 * i + 4);  // y1 z1 x2 y2
    const __m128 c = _mm_loadu_ps(xyz + 3 * i + 8);  // z2 x3 y3 z3
    const __m128 x23 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2));  // x2 x2 x3 x3
    const __m128 y01 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1));  // y0 y0 y1 y1
    const __m128 y23 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3));  // y2 y2 y3 y3
    const __m128 z01 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2));  // z0 z0 z1 z1
    const __m128 z23 = _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0));  // z2 z2 z3 z3
    _mm_storeu_ps(x + i, _mm_shuffle_ps(a, x23, _MM_SHUFFLE(2, 0, 3, 0)));
    _mm_storeu_ps(y + i, _mm_shuffle_ps(y01, y23, _MM_SHUFFLE(2, 0, 2, 0)));
    _mm_storeu_ps(z + i, _mm_shuffle_ps(z01, z23, _MM_SHUFFLE(2, 0, 2, 0)));
  }
  for (; i < n; ++i) {
    x[i] = xyz[3 * i];
    y[i] = xyz[3 * i + 1];
    z[i] = xyz[3 * i + 2];
  }
}

}  // namespace

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(a.shape(d));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

py::array float32_array(const py::handle& obj, const char* name) {
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + ": expected an array of numbers, got " +
                          std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw py::value_error(std::string(name) + ": expected real numbers, got dtype " +
                          std::string(py::str(a.dtype())));
  if (py::isinstance<py::array_t<float>>(a)) return a;
  // Converted once, C-contiguous.
  return py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
}

Vec3Array::Vec3Array(const py::handle& obj, const char* name) {
  array_ = float32_array(obj, name);
  if (array_.ndim() != 2 || array_.shape(1) != 3)
    throw py::value_error(std::string(name) + ": expected shape (M, 3), got " + shape_text(array_));
  data_ = static_cast<const char*>(array_.data());
  count_ = std::size_t(array_.shape(0));
  stride_row_ = array_.strides(0);
  stride_col_ = array_.strides(1);
}

void Vec3Array::columns(std::size_t begin, std::size_t n, float* scratch, const float* out[3]) const {
  if (columns_contiguous()) {
    for (int k = 0; k < 3; ++k)
      out[k] = reinterpret_cast<const float*>(data_ + k * stride_col_) + begin;
    return;
  }
  float* x = scratch;
  float* y = scratch + n;
  float* z = scratch + 2 * n;
  const char* row = data_ + ptrdiff_t(begin) * stride_row_;
  if (stride_col_ == ptrdiff_t(sizeof(float)) && stride_row_ == ptrdiff_t(3 * sizeof(float))) {
    // Packed AoS (the C-contiguous case): deinterleave's shuffles (the
    // scratch never overlaps the caller's array).
    deinterleave(reinterpret_cast<const float*>(row), n, x, y, z);
  } else {
    for (std::size_t i = 0; i < n; ++i, row += stride_row_) {
      std::memcpy(&x[i], row, sizeof(float));
      std::memcpy(&y[i], row + stride_col_, sizeof(float));
      std::memcpy(&z[i], row + 2 * stride_col_, sizeof(float));
    }
  }
  out[0] = x;
  out[1] = y;
  out[2] = z;
}

RangeArray::RangeArray(const py::handle& obj, const char* name, std::size_t count, float fallback) {
  scalar_ = fallback;
  if (obj.is_none()) return;
  py::array a = float32_array(obj, name);
  if (a.ndim() == 0) {
    scalar_ = *static_cast<const float*>(a.data());
    if (std::isnan(scalar_)) throw py::value_error(std::string(name) + ": is nan (must not be NaN)");
    return;
  }
  if (a.ndim() != 1 || std::size_t(a.shape(0)) != count)
    throw py::value_error(std::string(name) + ": expected a number or shape (" + std::to_string(count) +
                          ",), got " + shape_text(a));
  array_ = a;
  data_ = static_cast<const char*>(a.data());
  stride_ = a.strides(0);
}

const float* RangeArray::values(std::size_t begin, std::size_t n, float* scratch, const float* filled) const {
  if (data_ == nullptr) return filled;
  const char* p = data_ + ptrdiff_t(begin) * stride_;
  if (stride_ == ptrdiff_t(sizeof(float))) return reinterpret_cast<const float*>(p);
  for (std::size_t i = 0; i < n; ++i, p += stride_) std::memcpy(&scratch[i], p, sizeof(float));
  return scratch;
}

void read_vec3(const py::handle& obj, const char* name, float out[3]) {
  py::array a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + ": expected 3 numbers");
  }
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(std::string(name) + ": expected 3 numbers, got shape " + shape_text(a));
  std::memcpy(out, a.data(), 3 * sizeof(float));
}

}  // namespace raypack::python
