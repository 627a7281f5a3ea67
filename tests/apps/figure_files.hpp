// What the figure tests check in a written vector figure, without looking at its drawing: an SVG is XML
// with an <svg> root made of paths (not an embedded image), a PDF starts with its signature.
#pragma once

#include <expat.h>

#include <fstream>
#include <iterator>
#include <string>

namespace figure_test {

struct SvgSummary {
  bool well_formed = false;
  std::string root;           // the first element's name
  std::string width, height;  // the root's attributes
  int paths = 0, images = 0;
};

inline SvgSummary parse_svg(const std::string& text) {
  SvgSummary s;
  XML_Parser parser = XML_ParserCreate(nullptr);
  XML_SetUserData(parser, &s);
  XML_SetStartElementHandler(parser, [](void* data, const XML_Char* name, const XML_Char** attributes) {
    auto& summary = *static_cast<SvgSummary*>(data);
    const std::string element = name;
    if (summary.root.empty()) {
      summary.root = element;
      for (int i = 0; attributes[i] != nullptr; i += 2) {
        if (std::string(attributes[i]) == "width") summary.width = attributes[i + 1];
        if (std::string(attributes[i]) == "height") summary.height = attributes[i + 1];
      }
    }
    summary.paths += element == "path";
    summary.images += element == "image";
  });
  s.well_formed = XML_Parse(parser, text.data(), static_cast<int>(text.size()), XML_TRUE) == XML_STATUS_OK;
  XML_ParserFree(parser);
  return s;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline SvgSummary parse_svg_file(const std::string& path) {
  return parse_svg(read_bytes(path));
}

inline bool is_pdf_file(const std::string& path) {
  const std::string bytes = read_bytes(path);
  return bytes.rfind("%PDF-", 0) == 0 && bytes.find("%%EOF") != std::string::npos;
}

}  // namespace figure_test
