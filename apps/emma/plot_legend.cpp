#include "plot_legend.hpp"

#include "plot_style.hpp"

namespace emma::cli::detail {
namespace {

// Data ink is whatever is not the background, a grid line or a blend of the two (their antialiased edges):
// those are the neutral greys from the grid's to white.
bool is_ink(Rgb p) {
  return !(p.r == p.g && p.g == p.b && p.r >= kGrid.r);
}

}  // namespace

void draw_legend(Surface& c, const std::vector<LegendEntry>& entries, double left, double top, double right,
                 double bottom) {
  if (entries.empty()) return;
  const double row = 1.5 * kTextPx, swatch = 36, pad = 10;
  double text_w = 0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, c.text_width(e.label, kTextPx));
  const double w = pad * 3 + swatch + text_w, h = pad + row * static_cast<double>(entries.size());
  const Point corners[4] = {{right - w - 8, top + 8},
                            {left + 8, top + 8},
                            {right - w - 8, bottom - h - 8},
                            {left + 8, bottom - h - 8}};
  const Raster drawn = c.raster();
  long best_ink = -1;
  Point at = corners[0];
  for (const Point& p : corners) {
    long ink = 0;
    for (int y = std::max(0, int(p.y)); y < std::min(drawn.height(), int(p.y + h)); ++y)
      for (int x = std::max(0, int(p.x)); x < std::min(drawn.width(), int(p.x + w)); ++x)
        ink += is_ink(drawn.pixel(x, y));
    if (best_ink < 0 || ink < best_ink) best_ink = ink, at = p;
  }
  c.fill_rect(at, {at.x + w, at.y + h}, kWhite, 0.9);
  c.rect(at, {at.x + w, at.y + h}, {120, 120, 120});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double y = at.y + pad / 2.0 + row * (i + 0.5);
    if (e.patch)
      c.fill_rect({at.x + pad, y - 8}, {at.x + pad + swatch, y + 8}, e.color);
    else
      c.line({at.x + pad, y}, {at.x + pad + swatch, y}, e.color, std::max(2.0, e.width_px), e.dash_px);
    c.text({at.x + 2 * pad + swatch, y}, e.label, kInk, kTextPx, Align::kStart, Align::kCenter);
  }
}

void add_patch_entry(std::vector<LegendEntry>& entries, const std::string& label, Rgb color) {
  const auto same = [&](const LegendEntry& e) { return e.label == label; };
  if (!label.empty() && std::none_of(entries.begin(), entries.end(), same))
    entries.push_back({label, color, true});
}

void add_series_entries(std::vector<LegendEntry>& entries, const std::vector<Series>& series) {
  for (const Series& s : series)
    if (!s.label.empty()) entries.push_back({s.label, s.color, false, s.width_px, s.dash_px});
}

}  // namespace emma::cli::detail
