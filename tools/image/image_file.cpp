// PNG through libpng, PFM by hand; both via a temporary file and rename().
#include "image_file.hpp"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace raypack::tools {
namespace {

std::string extension(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// `row` holds w * 3 bytes; allocated by the caller so nothing with a destructor
// lives across setjmp.
bool write_png(FILE* f, const float* rgb, uint32_t w, uint32_t h, uint8_t* row, std::string* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng: cannot create the writer";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng: write failed";
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  for (uint32_t y = 0; y < h; ++y) {
    const float* src = rgb + std::size_t(y) * w * 3;
    for (std::size_t i = 0; i < std::size_t(w) * 3; ++i) row[i] = srgb_encode(src[i]);
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool write_pfm(FILE* f, const float* rgb, uint32_t w, uint32_t h, std::string* error) {
  // PFM: "PF", size, and a negative scale for little-endian; rows bottom to top.
  if (std::fprintf(f, "PF\n%u %u\n-1.0\n", w, h) < 0) {
    *error = "write failed";
    return false;
  }
  for (uint32_t y = h; y-- > 0;)
    if (std::fwrite(rgb + std::size_t(y) * w * 3, sizeof(float) * 3, w, f) != w) {
      *error = "write failed";
      return false;
    }
  return true;
}

}  // namespace

bool supported_image_path(const std::string& path) {
  const std::string ext = extension(path);
  return ext == "png" || ext == "pfm";
}

uint8_t srgb_encode(float linear) {
  float v = std::isnan(linear) ? 0.f : std::clamp(linear, 0.f, 1.f);
  v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
  return uint8_t(std::lround(v * 255.f));
}

bool write_image(const std::string& path, const float* rgb, uint32_t width, uint32_t height,
                 std::string* error) {
  if (!supported_image_path(path)) {
    *error = path + ": unknown image type (use .png or .pfm)";
    return false;
  }
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  std::string why;
  std::vector<uint8_t> row(extension(path) == "png" ? std::size_t(width) * 3 : 0);
  bool ok = extension(path) == "png" ? write_png(f, rgb, width, height, row.data(), &why)
                                      : write_pfm(f, rgb, width, height, &why);
  ok = (std::fclose(f) == 0) && ok;
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    why = std::strerror(errno);
    ok = false;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    *error = path + ": " + (why.empty() ? "write failed" : why);
  }
  return ok;
}

}  // namespace raypack::tools
