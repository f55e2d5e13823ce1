// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/uid.cpp: "2.25." UIDs from a hash.
#include <algorithm>

#include <planecast/dicom/uid.hpp>

namespace planecast::dicom {
namespace {

__extension__ using u128 = unsigned __int128;

// FNV-1a over 128 bits (offset basis and prime of the FNV specification).
u128 fnv1a_128(std::string_view bytes) noexcept {
    const u128 prime = (u128{1} << 88) | 0x13b;
    u128 h = (u128{0x6c62272e07bb0142ULL} << 64) | 0x62b821756295c58dULL;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= prime;
    }
    return h;
}

}  // namespace

std::string uid_from_hash(std::string_view key) {
    u128 h = fnv1a_128(key);
    std::string digits;
    do {
        digits.push_back(static_cast<char>('0' + static_cast<int>(h % 10)));
        h /= 10;
    } while (h != 0);
    std::reverse(digits.begin(), digits.end());
    return "2.25." + digits;  // PS3.5 B.2
}

}  // namespace planecast::dicom
