#pragma once
// Image — an RGBA8 raster, rows top-down, plus PNG read/write (libpng) with
// text metadata. Writes are atomic: the file is written as `<path>.tmp` and
// renamed, so a reader never sees a half-written PNG under the final name.
//
//   render::Image img(640, 480, {255, 255, 255, 255});
//   img.at(10, 20) = {255, 0, 0, 255};
//   render::write_png("snap.png", img, {{"scene", "hopper"}, {"time", "612.5"}});
//   auto [back, meta] = render::read_png("snap.png");   // meta["time"] == "612.5"
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace hopperflow::render {

using Rgba8 = std::array<std::uint8_t, 4>;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width*height*4, row-major, row 0 = top

  Image() = default;
  Image(int w, int h, Rgba8 fill = {0, 0, 0, 0});
  Rgba8& at(int x, int y) { return *reinterpret_cast<Rgba8*>(&pixels[(static_cast<std::size_t>(y) * width + x) * 4]); }
  const Rgba8& at(int x, int y) const {
    return *reinterpret_cast<const Rgba8*>(&pixels[(static_cast<std::size_t>(y) * width + x) * 4]);
  }
  bool empty() const { return width == 0 || height == 0; }
};

using PngText = std::map<std::string, std::string>;

// Writes `image` as an 8-bit RGBA PNG with tEXt chunks from `text`.
// `compression` is zlib's level 0..9 (1 is fast and still small for renders).
// Throws hopperflow::Error naming the path if it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image, const PngText& text = {}, int compression = 6);

struct PngFile {
  Image image;
  PngText text;
};
// Reads any 8/16-bit gray/RGB/RGBA/palette PNG as RGBA8. Throws hopperflow::Error on failure.
PngFile read_png(const std::filesystem::path& path);

// Writes a file atomically: `write(tmp)` fills `<path>.tmp`, then it is renamed
// to `path`; on any exception the temp is removed and the exception rethrown.
// Checks first that the directory exists, with a clear error if not.
template <class WriteFn>
void write_atomically(const std::filesystem::path& path, WriteFn&& write);
void check_writable_parent(const std::filesystem::path& path);
std::filesystem::path temp_path_for(const std::filesystem::path& path);

template <class WriteFn>
void write_atomically(const std::filesystem::path& path, WriteFn&& write) {
  check_writable_parent(path);
  const auto tmp = temp_path_for(path);
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace hopperflow::render
