// libFuzzer: the MCAP reader on arbitrary bytes (a recording cut off, damaged or not MCAP at all).
#include <cstddef>
#include <cstdint>

#include "msl/recorder/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  msl::recorder::McapReader reader;
  if (!reader.open_memory(data, size)) return 0;
  msl::recorder::mcap::MessageView m;
  std::size_t n = 0;
  while (reader.next(&m) && n < 100000) {
    if (m.size && !m.data) __builtin_trap();
    ++n;
  }
  return 0;
}
