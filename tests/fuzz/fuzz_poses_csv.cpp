// The `emma ik --poses` CSV reader.
#include "fuzz_input.hpp"
#include "poses_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = emma::fuzz::write_input(data, size, ".csv");
  return emma::fuzz::refusal_is_fine([&] { emma::cli::read_poses(path); });
}
