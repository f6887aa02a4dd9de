// An RGB image in memory (8 bits per channel, rows top to bottom) and writing
// it as PNG. Files are written to a temporary name and renamed, so a reader
// never sees half an image.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace fragaria::render {

using Rgb = std::array<std::uint8_t, 3>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 is the top row

  Image() = default;
  Image(int width_px, int height_px, Rgb fill = {0, 0, 0});

  Rgb at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int x, int y, Rgb colour) {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[i] = colour[0];
    rgb[i + 1] = colour[1];
    rgb[i + 2] = colour[2];
  }
  bool empty() const { return width <= 0 || height <= 0; }
};

// Encodes as PNG and writes atomically (temporary file in the same folder, then
// rename). Creates missing parent folders. Throws std::runtime_error on failure.
void write_png(const Image& image, const std::filesystem::path& path);

// Reads a PNG (or any format OpenCV reads) into RGB. Throws std::invalid_argument
// naming the file when it is missing or not an image.
Image read_image(const std::filesystem::path& path);

// Parses "WIDTHxHEIGHT" (e.g. "1280x720", 16..8192 each). Throws
// std::invalid_argument naming the value and the expected form.
std::pair<int, int> parse_image_size(const std::string& text);

// Writes bytes atomically: temporary name beside `path`, flush, rename.
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<std::uint8_t>& bytes);

}  // namespace fragaria::render
