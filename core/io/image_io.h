// Image files: PNG for display (8-bit sRGB, through Debian's libpng) and
// PFM, the Portable Float Map, for references and error measurement (32-bit
// float RGB, exact). PNG output clamps linear values to [0, 1] and applies
// the sRGB transfer curve; there is no other tone mapping, so an image meant
// for display should keep its radiance in that range. PFM is written
// little-endian, bottom row first as the format says, and read in either
// byte order, colour ("PF") or grey ("Pf"). Every failure throws ImageError
// naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "render/image.h"

namespace hgrid {

class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// 8-bit RGB pixels as decoded from a PNG, row 0 at the top.
struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 per pixel
};

std::uint8_t linearToSrgb8(float linear);  // clamped to [0, 1], then the sRGB curve

void writePng(const std::filesystem::path& file, const Image& image);
Image8 readPng(const std::filesystem::path& file);  // any PNG, converted to 8-bit RGB

void writePfm(const std::filesystem::path& file, const Image& image);
Image readPfm(const std::filesystem::path& file);

// PFM when the name ends in .pfm (any case), else PNG.
void writeImage(const std::filesystem::path& file, const Image& image);

}  // namespace hgrid
