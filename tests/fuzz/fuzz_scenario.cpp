// The scenario (scenarios/*.yaml): world (shapes, terrain files), task (base path, windows), execution.
#include "emma/kernel/scenario.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emma::fuzz::write_input(data, size, ".yaml");
  return emma::fuzz::refusal_is_fine([&] { emma::load_scenario(path); });
}
