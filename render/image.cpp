#include "render/image.hpp"

#include <png.h>

#include <cassert>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "render/error.hpp"

namespace disnode::render {

namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

std::size_t byte_count(int width, int height) {
  return 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

}  // namespace

Image Image::filled(int width, int height, Rgba8 colour) {
  assert(width >= 0 && height >= 0);
  Image image{width, height, std::vector<std::uint8_t>(byte_count(width, height))};
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i + 0] = colour.r;
    image.rgba[i + 1] = colour.g;
    image.rgba[i + 2] = colour.b;
    image.rgba[i + 3] = colour.a;
  }
  return image;
}

Rgba8 Image::at(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x));
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

void Image::set(int x, int y, Rgba8 colour) {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x));
  rgba[i] = colour.r;
  rgba[i + 1] = colour.g;
  rgba[i + 2] = colour.b;
  rgba[i + 3] = colour.a;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != byte_count(image.width, image.height)) {
    throw Error("cannot write PNG " + path.string() + ": the image is empty or malformed");
  }

  // open the file ourselves, so the message can say why it failed
  File file(std::fopen(path.c_str(), "wb"));
  if (!file) {
    throw Error("cannot write PNG " + path.string() + ": " + std::strerror(errno));
  }

  // libpng's simplified API: rows top first, as Image stores them
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_stdio(&png, file.get(), 0, image.rgba.data(), 0, nullptr)) {
    throw RunError("cannot write PNG " + path.string() + ": " + png.message);
  }
  if (std::fflush(file.get()) != 0) {
    throw RunError("cannot write PNG " + path.string() + ": " + std::strerror(errno));
  }
}

Image read_png(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    throw Error("cannot read PNG " + path.string() + ": " + std::strerror(errno));
  }

  // header first, then the pixels converted to RGBA8
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_stdio(&png, file.get())) {
    throw Error("cannot read PNG " + path.string() + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image{static_cast<int>(png.width), static_cast<int>(png.height),
              std::vector<std::uint8_t>(PNG_IMAGE_SIZE(png))};
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    png_image_free(&png);
    throw Error("cannot read PNG " + path.string() + ": " + png.message);
  }
  return image;
}

}  // namespace disnode::render
