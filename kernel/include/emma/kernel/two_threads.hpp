// Work split over the machine's two cores: the field's grid passes (the field's build-time target assumes
// both) and path validation.
#pragma once

#include <thread>

namespace emma {

// Runs body(0) here and body(1) on a second thread. The two must write disjoint data, so the result does
// not depend on timing.
template <class Body>
void on_two_threads(const Body& body) {
  std::thread second([&] { body(1); });
  body(0);
  second.join();
}

// Runs body(begin, end) over the two halves of [0, count).
template <class Body>
void for_two_halves(int count, const Body& body) {
  on_two_threads([&](int half) { half == 0 ? body(0, count / 2) : body(count / 2, count); });
}

}  // namespace emma
