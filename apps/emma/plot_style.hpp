// The look every figure kind shares: ink and grid colours, text sizes (px, at the default 1200 x 800), and
// the small helpers the figure code uses throughout. Internal to the figure code.
#pragma once

#include <algorithm>
#include <cmath>

#include "surface.hpp"

namespace emma::cli::detail {

constexpr Rgb kInk = {0, 0, 0}, kGrid = {226, 226, 226}, kWhite = {255, 255, 255};
constexpr double kTextPx = 16, kTitlePx = 22, kSmallTextPx = 11;

inline bool finite(double v) {
  return std::isfinite(v);
}

inline Rgb mix(Rgb a, Rgb b, double t) {  // a at t = 0, b at t = 1
  const auto m = [t](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + (v - u) * std::clamp(t, 0.0, 1.0)));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

}  // namespace emma::cli::detail
