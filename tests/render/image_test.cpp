// Tests render/image.hpp: PNG files written and read back, checked against the PNG format's
// own header bytes, and clear errors for paths that cannot be written.

#include "render/image.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "render/error.hpp"
#include "tests/render/fixtures.hpp"

namespace disnode::render {
namespace {

using test::error_of;

// a 5x3 image where every pixel differs
Image pattern() {
  Image image = Image::filled(5, 3, {});
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      image.set(x, y,
                {static_cast<std::uint8_t>(40 * x), static_cast<std::uint8_t>(80 * y),
                 static_cast<std::uint8_t>(200 - 10 * x - 30 * y),
                 static_cast<std::uint8_t>(255 - 7 * x)});
    }
  }
  return image;
}

std::vector<unsigned char> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Image, FilledSetAndAtAddressRowsFromTheTop) {
  Image image = Image::filled(3, 2, {1, 2, 3, 4});
  image.set(2, 1, {9, 8, 7, 6});
  EXPECT_EQ(image.at(0, 0), (Rgba8{1, 2, 3, 4}));
  EXPECT_EQ(image.at(2, 1), (Rgba8{9, 8, 7, 6}));
  // row 1, column 2 is the last pixel of the buffer
  EXPECT_EQ(image.rgba[4 * 5], 9);
}

TEST(Png, RoundTripKeepsEveryPixel) {
  const std::filesystem::path path = test::output_dir() / "pattern.png";
  const Image written = pattern();
  write_png(path, written);
  const Image read = read_png(path);
  EXPECT_EQ(read.width, 5);
  EXPECT_EQ(read.height, 3);
  EXPECT_EQ(read.rgba, written.rgba);
}

TEST(Png, HeaderSaysRgbaOfTheRightSize) {
  // signature, then the IHDR chunk: width and height big-endian, 8 bits, colour type 6 (RGBA)
  const std::filesystem::path path = test::output_dir() / "header.png";
  write_png(path, Image::filled(300, 2, {10, 20, 30, 255}));
  const std::vector<unsigned char> bytes = file_bytes(path);
  ASSERT_GE(bytes.size(), 33u);
  const unsigned char signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(std::begin(signature), std::end(signature), bytes.begin()));
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  EXPECT_EQ((bytes[16] << 24) | (bytes[17] << 16) | (bytes[18] << 8) | bytes[19], 300);
  EXPECT_EQ((bytes[20] << 24) | (bytes[21] << 16) | (bytes[22] << 8) | bytes[23], 2);
  EXPECT_EQ(bytes[24], 8);
  EXPECT_EQ(bytes[25], 6);
}

TEST(Png, UnwritableDirectoryNamesThePath) {
  const std::string missing = "/nonexistent-disnode-dir/frame_000001.png";
  const std::string message = error_of([&] { write_png(missing, pattern()); });
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;

  // a regular file where a directory should be (root may write anywhere else)
  const std::filesystem::path file = test::output_dir() / "not-a-directory";
  std::ofstream(file) << "x";
  const std::string under_file = (file / "frame.png").string();
  const std::string second = error_of([&] { write_png(under_file, pattern()); });
  EXPECT_NE(second.find(under_file), std::string::npos) << second;
}

TEST(Png, EmptyImageIsAnError) {
  const std::string message =
      error_of([&] { write_png(test::output_dir() / "empty.png", Image{}); });
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST(Png, ReadingAMissingOrBrokenFileNamesThePath) {
  const std::string missing = "/nonexistent-disnode-dir/golden.png";
  EXPECT_NE(error_of([&] { read_png(missing); }).find(missing), std::string::npos);
  const std::filesystem::path broken = test::output_dir() / "broken.png";
  std::ofstream(broken) << "not a png at all";
  EXPECT_NE(error_of([&] { read_png(broken); }).find(broken.string()), std::string::npos);
}

}  // namespace
}  // namespace disnode::render
