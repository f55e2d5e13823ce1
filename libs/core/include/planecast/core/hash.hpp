// SPDX-License-Identifier: Apache-2.0 — planecast/core/hash.hpp: the 64-bit FNV-1a hash the
// modules share (bench cache keys, cohort task keys, the report's pseudonym key).
#pragma once

#include <cstdint>
#include <string_view>

namespace planecast::core {

/// The FNV-1a offset basis: the hash of no bytes.
inline constexpr std::uint64_t kFnv1aBasis = 0xcbf29ce484222325ULL;

/// 64-bit FNV-1a of `bytes`, continued from `h` (the basis for a fresh hash).
constexpr std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnv1aBasis) noexcept {
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;  // FNV-1a 64 prime
    }
    return h;
}

}  // namespace planecast::core
