// What the commands check on their arguments before any work, so that a bad argument is refused at once
// and never after a long plan or run: finite numbers, output files of a known kind, an output folder that
// can be created.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "figure_format.hpp"

namespace emma::cli {

// Every numeric option's check: "inf" and "nan" parse as doubles, but no pose, angle or distance is either.
// A usage error (exit 2) naming the option.
CLI::Validator finite_number();

// A file name ending in one of `extensions` (e.g. {".bt", ".ot"}): the format is chosen by it, so any
// other is refused up front (exit 2) instead of silently written in a default format.
CLI::Validator file_extension(const std::vector<std::string>& extensions);

// `--format png|svg|pdf` (default png) for the commands that write figures; any other value is a usage error
// (exit 2) naming the option.
void add_figure_format_option(CLI::App& cmd, FigureFormat& format);

// Creates the folder `dir` that `option` (e.g. "-o") writes into; throws Error (exit 1) naming both when it
// cannot be, e.g. under a regular file.
void create_output_folder(const std::string& option, const std::string& dir);

// The folder a file is written into ("." for a bare name).
std::string folder_of(const std::string& file);

}  // namespace emma::cli
