#pragma once
// FNV-1a 64, the one hash of the runtime: the state spec's hash and a model's
// parameter digest. Not cryptographic: it catches corruption, the signature
// catches forgery.
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace agv {

inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ULL;

inline std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t h = kFnv1aOffset) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = kFnv1aOffset) {
  return fnv1a64({reinterpret_cast<const unsigned char*>(text.data()), text.size()}, h);
}

// Floats as their little-endian bytes (ONNX's raw_data layout on this target).
inline std::uint64_t fnv1a64(std::span<const float> values, std::uint64_t h = kFnv1aOffset) {
  return fnv1a64({reinterpret_cast<const unsigned char*>(values.data()), values.size_bytes()}, h);
}

}  // namespace agv
