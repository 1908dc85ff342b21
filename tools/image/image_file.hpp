// Writing rendered images: PNG (sRGB-encoded 8-bit) or PFM (linear float),
// chosen by the file extension, written to a temporary file and renamed so
// no half-written output is ever left behind.
#pragma once

#include <cstdint>
#include <string>

namespace raypack::tools {

/// True if `path` ends in .png or .pfm (case-insensitive).
bool supported_image_path(const std::string& path);
/// Writes width * height * 3 linear floats (top row first). False with `error` set on failure.
bool write_image(const std::string& path, const float* rgb, uint32_t width, uint32_t height,
                 std::string* error);
/// The sRGB transfer function of a linear value, clamped to [0, 1], as 8 bits.
uint8_t srgb_encode(float linear);

}  // namespace raypack::tools
