// A hash that is the same on every machine, compiler and run (std::hash promises none of that): it assigns
// runs to shards and identifies an evaluation's inputs, both of which must agree across a cluster's nodes.
#pragma once

#include <cstdint>
#include <string_view>

namespace emma::cli {

inline constexpr std::uint64_t kStableHashStart = 14695981039346656037ull;  // FNV-1a's offset basis

// 64-bit FNV-1a of `bytes`, continuing from `hash` (pass the previous result to hash several pieces).
inline std::uint64_t stable_hash(std::string_view bytes, std::uint64_t hash = kStableHashStart) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;  // FNV's 64-bit prime
  }
  return hash;
}

}  // namespace emma::cli
