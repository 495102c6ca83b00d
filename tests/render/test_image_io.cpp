// Image files: PFM round trips exactly, PNG decodes (through libpng) to the
// size and the sRGB values the standard curve gives, and unwritable or bad
// files fail with an error naming the file.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/image_io.h"
#include "temp_file.h"

using namespace hgrid;
using hgrid::test::TempFile;

namespace {

Image gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.at(x, y) = {float(x) / float(w), float(y) * 1e-3f - 0.25f, 1e-30f * float(x + y)};
  return image;
}

}  // namespace

TEST_CASE("PFM write then read is exact", "[render][io]") {
  Image image = gradient(7, 5);
  image.at(3, 2) = {std::numeric_limits<float>::infinity(), -0.0f, 3.0e38f};
  const TempFile scratch("roundtrip.pfm");
  const auto& file = scratch.path;
  writeImage(file, image);
  const Image back = readPfm(file);
  REQUIRE(back.width == 7);
  REQUIRE(back.height == 5);
  CHECK(std::memcmp(back.pixels.data(), image.pixels.data(), image.pixels.size() * sizeof(glm::vec3)) == 0);
  // Row 0 is the top: stored last in the file, as PFM orders rows bottom-up.
  std::ifstream in(file, std::ios::binary);
  in.seekg(-std::streamoff(7 * 3 * sizeof(float)), std::ios::end);
  float first = -1.0f;
  in.read(reinterpret_cast<char*>(&first), sizeof first);
  CHECK(first == image.at(0, 0).x);
}

TEST_CASE("PNG decodes to the right size and sRGB values", "[render][io]") {
  Image image(9, 4, glm::vec3(0.5f, 0.0f, 1.0f));
  image.at(8, 3) = {2.0f, -1.0f, 0.0031308f};
  const TempFile scratch("out.png");
  const auto& file = scratch.path;
  writeImage(file, image);
  REQUIRE(std::filesystem::exists(file));
  const Image8 png = readPng(file);
  REQUIRE(png.width == 9);
  REQUIRE(png.height == 4);
  // sRGB(0.5) = 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 -> 188; 0 -> 0; 1 -> 255.
  CHECK(int(png.rgb[0]) == 188);
  CHECK(int(png.rgb[1]) == 0);
  CHECK(int(png.rgb[2]) == 255);
  // Clamped above and below; the linear segment ends at 0.0031308 (12.92 x -> 0.04045 -> 10).
  const std::size_t last = (3 * 9 + 8) * 3;
  CHECK(int(png.rgb[last]) == 255);
  CHECK(int(png.rgb[last + 1]) == 0);
  CHECK(int(png.rgb[last + 2]) == 10);
}

TEST_CASE("image files that cannot be written or read name the file", "[render][io]") {
  const Image image(2, 2);
  const std::string missingDir = "/nonexistent-hgrid-dir/out.png";
  CHECK_THROWS_WITH(writeImage(missingDir, image), Catch::Contains(missingDir));
  CHECK_THROWS_AS(writeImage("/nonexistent-hgrid-dir/out.pfm", image), ImageError);

  const TempFile notPfm("bad.pfm");
  std::ofstream(notPfm.path) << "P6\n2 2\n255\n";
  CHECK_THROWS_WITH(readPfm(notPfm.path), Catch::Contains(notPfm.path.string()));
  const TempFile truncated("truncated.pfm");
  std::ofstream(truncated.path, std::ios::binary) << "PF\n4 4\n-1.0\n" << std::string(10, '\0');
  CHECK_THROWS_WITH(readPfm(truncated.path), Catch::Contains("truncated"));
  CHECK_THROWS_AS(readPng(notPfm.path), ImageError);
}
