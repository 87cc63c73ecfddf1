#include "render/image.h"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <fmt/core.h>
#include <memory>

#include "core/error.h"

namespace hopperflow::render {

Image::Image(int w, int h, Rgba8 fill) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h * 4) {
  for (std::size_t i = 0; i < pixels.size(); i += 4) std::memcpy(&pixels[i], fill.data(), 4);
}

void check_writable_parent(const std::filesystem::path& path) {
  auto dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(fmt::format("{}: cannot write: directory '{}' does not exist", path.string(), dir.string()));
}

std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  // Keep the extension last so tools (and libavformat) still recognise the type.
  auto tmp = path;
  tmp.replace_filename(path.stem().string() + ".tmp" + path.extension().string());
  return tmp;
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void png_error_handler(png_structp png, png_const_charp msg) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  *what = msg;
  png_longjmp(png, 1);
}
void png_warning_handler(png_structp, png_const_charp) {}

void write_png_file(const std::filesystem::path& path, const Image& image, const PngText& text, int compression) {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw Error(fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  std::string what;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &what, png_error_handler, png_warning_handler);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(fmt::format("{}: libpng could not start", path.string()));
  }
  std::vector<png_text> chunks;
  std::vector<png_bytep> rows(image.height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(fmt::format("{}: PNG write failed: {}", path.string(), what));
  }
  png_init_io(png, f.get());
  png_set_compression_level(png, compression);
  png_set_filter(png, 0, compression <= 1 ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (const auto& [key, value] : text) {
    png_text t{};
    t.compression = PNG_TEXT_COMPRESSION_NONE;
    t.key = const_cast<char*>(key.c_str());
    t.text = const_cast<char*>(value.c_str());
    t.text_length = value.size();
    chunks.push_back(t);
  }
  if (!chunks.empty()) png_set_text(png, info, chunks.data(), static_cast<int>(chunks.size()));
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(&image.pixels[static_cast<std::size_t>(y) * image.width * 4]);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get()))
    throw Error(fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image, const PngText& text, int compression) {
  if (image.empty()) throw Error(fmt::format("{}: refusing to write an empty image", path.string()));
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_png_file(tmp, image, text, compression); });
}

PngFile read_png(const std::filesystem::path& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw Error(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw Error(fmt::format("{}: not a PNG file", path.string()));
  std::string what;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &what, png_error_handler, png_warning_handler);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw Error(fmt::format("{}: libpng could not start", path.string()));
  }
  PngFile out;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error(fmt::format("{}: PNG read failed: {}", path.string(), what));
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  out.image = Image(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
  rows.resize(out.image.height);
  for (int y = 0; y < out.image.height; ++y) rows[y] = &out.image.pixels[static_cast<std::size_t>(y) * out.image.width * 4];
  png_read_image(png, rows.data());
  png_read_end(png, info);
  png_textp texts = nullptr;
  int n = png_get_text(png, info, &texts, nullptr);
  for (int i = 0; i < n; ++i) out.text[texts[i].key] = std::string(texts[i].text, texts[i].text_length);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

}  // namespace hopperflow::render
