#include "io/image_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <png.h>

namespace hgrid {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw ImageError(file.string() + ": " + what);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr openFile(const std::filesystem::path& file, const char* mode) {
  FilePtr f(std::fopen(file.c_str(), mode));
  if (!f) fail(file, std::string("cannot open for ") + (mode[0] == 'w' ? "writing" : "reading") + ": " +
                         std::strerror(errno));
  return f;
}

// libpng reports errors through a callback that must not return; throwing
// from it unwinds through C frames, which libpng's docs allow in C++ builds
// only via longjmp. So the callback records the message and longjmps, and
// the caller throws once back in C++.
struct PngErrorState {
  std::string message;
};

void pngError(png_structp png, png_const_charp message) {
  static_cast<PngErrorState*>(png_get_error_ptr(png))->message = message;
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

}  // namespace

std::uint8_t linearToSrgb8(float linear) {
  const float c = std::clamp(std::isnan(linear) ? 0.0f : linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return std::uint8_t(std::lround(s * 255.0f));
}

void writePng(const std::filesystem::path& file, const Image& image) {
  if (image.width <= 0 || image.height <= 0) fail(file, "cannot write an empty image");
  std::vector<std::uint8_t> rgb(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = linearToSrgb8(image.pixels[i][c]);
  std::vector<png_bytep> rows(std::size_t(image.height));
  for (int y = 0; y < image.height; ++y) rows[std::size_t(y)] = rgb.data() + std::size_t(y) * std::size_t(image.width) * 3;

  FilePtr f = openFile(file, "wb");
  PngErrorState state;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    fail(file, "libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fail(file, "PNG write failed: " + state.message);
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) fail(file, "write error");
}

Image8 readPng(const std::filesystem::path& file) {
  FilePtr f = openFile(file, "rb");
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    fail(file, "libpng could not start");
  }
  Image8 out;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    fail(file, "not a readable PNG: " + state.message);
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  // Whatever the stored format, decode to 8-bit RGB.
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  out.width = int(png_get_image_width(png, info));
  out.height = int(png_get_image_height(png, info));
  out.rgb.resize(std::size_t(out.width) * std::size_t(out.height) * 3);
  rows.resize(std::size_t(out.height));
  for (int y = 0; y < out.height; ++y) rows[std::size_t(y)] = out.rgb.data() + std::size_t(y) * std::size_t(out.width) * 3;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

void writePfm(const std::filesystem::path& file, const Image& image) {
  if (image.width <= 0 || image.height <= 0) fail(file, "cannot write an empty image");
  std::ofstream out(file, std::ios::binary);
  if (!out) fail(file, std::string("cannot open for writing: ") + std::strerror(errno));
  // A negative scale means little-endian samples.
  out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";
  static_assert(std::endian::native == std::endian::little, "PFM writer assumes a little-endian host");
  for (int y = image.height - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(&image.at(0, y)), std::streamsize(sizeof(glm::vec3)) * image.width);
  out.flush();
  if (!out) fail(file, "write error");
}

Image readPfm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, std::string("cannot open for reading: ") + std::strerror(errno));
  std::string magic;
  long long width = 0, height = 0;
  double scale = 0.0;
  in >> magic >> width >> height >> scale;
  if (!in || (magic != "PF" && magic != "Pf")) fail(file, "not a PFM file (expected a 'PF' or 'Pf' header)");
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    fail(file, "bad PFM size " + std::to_string(width) + "x" + std::to_string(height));
  if (scale == 0.0 || !std::isfinite(scale)) fail(file, "bad PFM scale");
  in.get();  // the single whitespace byte that ends the header
  const int channels = magic == "PF" ? 3 : 1;
  const bool swap = (scale < 0.0) != (std::endian::native == std::endian::little);
  Image image{int(width), int(height)};
  std::vector<std::uint32_t> row(std::size_t(width) * std::size_t(channels));
  for (long long y = height - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(row.data()), std::streamsize(row.size() * sizeof(std::uint32_t)));
    if (!in) fail(file, "truncated PFM data");
    for (long long x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) {
        std::uint32_t bits = row[std::size_t(x) * std::size_t(channels) + std::size_t(channels == 3 ? c : 0)];
        if (swap) bits = __builtin_bswap32(bits);
        image.at(int(x), int(y))[c] = std::bit_cast<float>(bits);
      }
  }
  return image;
}

void writeImage(const std::filesystem::path& file, const Image& image) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".pfm")
    writePfm(file, image);
  else
    writePng(file, image);
}

}  // namespace hgrid
