// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/cache.hpp: content hashes and the files
// of the sweep cache (float images, per-point JSON), each written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/hash.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::bench::detail {

/// 64-bit FNV-1a, continued from `h` (core's).
using core::fnv1a;
/// Hash of a volume's geometry and voxels, as 16 hex digits.
std::string volume_hash(const core::Volume& v);
/// 16 hex digits of fnv1a(text).
std::string key_of(std::string_view text);

/// A float image with `channels` values per pixel (cache file: "PCBI" w h c, then floats).
struct FloatImage {
    int width = 0, height = 0, channels = 4;
    std::vector<float> data;
};
void write_float_image(const std::filesystem::path& p, const FloatImage& im);
std::optional<FloatImage> read_float_image(
    const std::filesystem::path& p);  ///< nullopt: absent/bad

/// Writes text atomically (temporary sibling, then rename); Error{WriteFailed} naming the file.
void write_text(const std::filesystem::path& p, std::string_view text);

nlohmann::json to_json(const metrics::ErrorStats& e);
metrics::ErrorStats stats_from_json(const nlohmann::json& j);
nlohmann::json to_json(const Point& p);
Point point_from_json(const nlohmann::json& j);  ///< throws nlohmann::json::exception if bad
/// JSON number, or the string "inf" for +infinity (PSNR of identical images).
nlohmann::json number(double v);
double number_from(const nlohmann::json& j);

/// "0.3", "0.075", "inf": shortest decimal that reads back as the same step.
std::string format_number(double v);

}  // namespace planecast::bench::detail
