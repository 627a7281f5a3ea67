#include "png.hpp"

#include <zlib.h>

#include "emma/kernel/errors.hpp"
#include "emma/kernel/files.hpp"

namespace emma::cli {
namespace {

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

// Length, type, data, and the CRC-32 of type + data (PNG spec, 5.3).
void chunk(std::ostream& file, const char* type, const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out;
  put32(out, static_cast<std::uint32_t>(data.size()));
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, static_cast<std::uint32_t>(crc32(0, out.data() + 4, static_cast<uInt>(out.size() - 4))));
  file.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
}

}  // namespace

void write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * height * 3)
    throw Error("PNG " + path + ": " + std::to_string(rgb.size()) + " bytes do not make a " +
                std::to_string(width) + " x " + std::to_string(height) + " RGB image");
  // Scanlines, each led by filter byte 0: flat-coloured figures compress well without prediction.
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(height) * (1 + 3 * static_cast<std::size_t>(width)));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(y) * 3 * width,
               rgb.begin() + static_cast<std::ptrdiff_t>(y + 1) * 3 * width);
  }
  uLongf z_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> z(z_size);
  const int rc =
      compress2(z.data(), &z_size, raw.data(), static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION);
  if (rc != Z_OK) throw Error("PNG " + path + ": zlib compress2 failed (code " + std::to_string(rc) + ")");
  z.resize(z_size);

  write_file_atomically(path, [&](std::ostream& file) {
    const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    file.write(reinterpret_cast<const char*>(signature), 8);
    std::vector<std::uint8_t> header;
    put32(header, static_cast<std::uint32_t>(width));
    put32(header, static_cast<std::uint32_t>(height));
    header.insert(header.end(), {8, 2, 0, 0, 0});  // 8-bit, RGB, deflate, no filter, no interlace
    chunk(file, "IHDR", header);
    chunk(file, "IDAT", z);
    chunk(file, "IEND", {});
  });
}

}  // namespace emma::cli
