#include "plot_marks.hpp"

#include "plot_style.hpp"

namespace emma::cli::detail {

void draw_series(Surface& c, const Frame& f, const Series& s) {
  std::vector<Point> run;
  const auto flush = [&] {
    c.polyline(run, s.color, s.width_px, s.dash_px);
    run.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (finite(s.x[i]) && finite(s.y[i]))
      run.push_back(f.to_px(s.x[i], s.y[i]));
    else if (!run.empty())
      flush();
  }
  if (!run.empty()) flush();
}

void draw_marker(Surface& c, Point p, const Marker& m) {
  c.fill_circle(p, 7, m.color);
  c.circle(p, 7, kWhite, 2);
  if (m.label.empty()) return;
  const Point at{p.x + 11, p.y - 9};
  // A pale backing keeps the label readable over lines and obstacles; it reaches below the descenders.
  const double w = c.text_width(m.label, kTextPx), h = c.text_height(kTextPx) + 0.3 * kTextPx;
  c.fill_rect({at.x - 2, at.y - 2}, {at.x + w + 2, at.y + h + 2}, kWhite, 0.75);
  c.text(at, m.label, kInk, kTextPx);
}

}  // namespace emma::cli::detail
