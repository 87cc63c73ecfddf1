#pragma once
// A Figure written to a file in one of three formats: PNG (GL raster),
// SVG (XML with the labels as <text> in DejaVu Sans) or PDF (cairo, the
// labels as text in an embedded DejaVu Sans subset). All three are drawn by
// the same painter from the same layout; lines, markers, error bars and text
// are vectors in SVG and PDF, and a map's colour bands are embedded as an
// image at kVectorRasterScale times the layout's pixel size.
//
//   plot::write_figure(fig, plot::RenderOptions{}, plot::FileFormat::Pdf, "figs/fig04.pdf");
#include <filesystem>
#include <string>
#include <string_view>

#include "render/image.h"
#include "render/plot/figure.h"

namespace hopperflow::render::plot {

enum class FileFormat { Png, Svg, Pdf };

// "png" / "svg" / "pdf" (any case) to a format; throws hopperflow::Error naming the choices.
FileFormat parse_file_format(std::string_view name);
// The file extension without the dot: "png", "svg", "pdf".
const char* file_extension(FileFormat format);

// Raster pixels per layout pixel of map bands in SVG and PDF.
inline constexpr double kVectorRasterScale = 3.0;
// PDF points per layout pixel: 0.75, so SVG (96 px per inch) and PDF pages have the same physical size.
inline constexpr double kPdfPointsPerPixel = 0.75;

struct FigureSize {
  int width = 0, height = 0;  // layout pixels (PNG pixels; SVG user units; PDF page = 0.75 pt each)
};

// Lays out `fig` and writes it to `path` atomically (a temporary renamed into
// place). `meta` becomes PNG tEXt chunks, SVG <metadata>/<title>, and the PDF's
// title/creator. Throws hopperflow::Error naming the path on failure.
FigureSize write_figure(const Figure& fig, const RenderOptions& options, FileFormat format,
                        const std::filesystem::path& path, const PngText& meta = {});

// The SVG document of `fig` (what write_figure writes for FileFormat::Svg).
std::string figure_svg(const Figure& fig, const RenderOptions& options, const PngText& meta = {});

}  // namespace hopperflow::render::plot
