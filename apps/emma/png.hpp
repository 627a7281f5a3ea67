// A minimal PNG writer (8-bit RGB, deflate-compressed with zlib), so slices of the field and the evaluation
// figures open in any image viewer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace emma::cli {

// rgb: width * height * 3 bytes, rows top to bottom. Writes `path` complete or not at all; throws
// emma::Error.
void write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace emma::cli
