// libFuzzer target: one input through fuzzing::designNetworkInput (tests/support/fuzz_entry_points.hpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "support/fuzz_entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static_cast<void>(cedplan::fuzzing::designNetworkInput(std::string_view(reinterpret_cast<const char*>(data), size)));
  return 0;
}
