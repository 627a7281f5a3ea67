// The file formats a figure can be written in: PNG (a raster, the default) or SVG and PDF (vectors, for
// papers and slides). The format and the file's extension go together, so neither can contradict the other.
#pragma once

#include <optional>
#include <string>

namespace emma::cli {

enum class FigureFormat { kPng, kSvg, kPdf };

// "png", "svg", "pdf": the name the command line takes and the extension without its dot.
std::string name_of(FigureFormat format);
std::optional<FigureFormat> figure_format_named(const std::string& name);

// ".png", ".svg" or ".pdf".
std::string extension_of(FigureFormat format);

// The format `path`'s extension names; throws emma::Error for any other extension.
FigureFormat figure_format_of_file(const std::string& path);

// DIR/NAME.EXT for `format`, once the same figure in the other formats is removed from DIR (an earlier run's,
// written with another --format): a folder's figures are all of its latest run.
std::string figure_file(const std::string& dir, const std::string& name, FigureFormat format);

}  // namespace emma::cli
