#pragma once
// CRC-32C (Castagnoli), the checksum over a checkpoint's payload: catches
// bit flips, truncation within the payload and appended garbage.
#include <cstdint>
#include <string_view>

namespace agv::files {

std::uint32_t crc32c(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace agv::files
