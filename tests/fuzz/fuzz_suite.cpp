// The evaluation suite (scenarios/suites/*.yaml): methods and entries naming manifests and scenarios.
#include "emma/kernel/suite.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emma::fuzz::write_input(data, size, ".yaml");
  return emma::fuzz::refusal_is_fine([&] { emma::load_suite(path); });
}
