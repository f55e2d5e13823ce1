// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/cache.cpp: hashes, cached float images
// and the JSON form of a measured point.
#include "cache.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>

namespace planecast::bench::detail {

using nlohmann::json;

namespace {

std::string hex(std::uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

// Word-wise mix for large voxel arrays (byte-wise FNV is too slow for 300 MB)
std::uint64_t mix_words(const unsigned char* p, std::size_t n, std::uint64_t h) noexcept {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, p + i, 8);
        h = (h ^ w) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
    }
    return fnv1a(std::string_view(reinterpret_cast<const char*>(p + i), n - i), h);
}

}  // namespace

std::string key_of(std::string_view text) { return hex(fnv1a(text)); }

std::string volume_hash(const core::Volume& v) {
    const core::Geometry& g = v.geometry();
    std::ostringstream geo;
    geo.precision(17);
    geo << g.extent[0] << ' ' << g.extent[1] << ' ' << g.extent[2] << ' ' << g.spacing.x << ' '
        << g.spacing.y << ' ' << g.spacing.z << ' ' << g.origin.x << ' ' << g.origin.y << ' '
        << g.origin.z;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) geo << ' ' << g.direction(r, c);
    geo << ' ' << to_string(v.type());
    std::uint64_t h = fnv1a(geo.str());
    const auto* bytes = v.type() == core::VoxelType::Int16
                            ? reinterpret_cast<const unsigned char*>(v.int16().data())
                            : reinterpret_cast<const unsigned char*>(v.float32().data());
    return hex(mix_words(bytes, v.bytes(), h));
}

void write_text(const std::filesystem::path& p, std::string_view text) {
    core::AtomicOutput out(p);
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f.write(text.data(), static_cast<std::streamsize>(text.size()));
        if (!f) throw Error(Errc::WriteFailed, p.string() + ": cannot write");
    }
    out.commit();
}

void write_float_image(const std::filesystem::path& p, const FloatImage& im) {
    std::string buf = "PCBI";
    const std::int32_t hdr[3] = {im.width, im.height, im.channels};
    buf.append(reinterpret_cast<const char*>(hdr), sizeof hdr);
    buf.append(reinterpret_cast<const char*>(im.data.data()), im.data.size() * sizeof(float));
    write_text(p, buf);
}

std::optional<FloatImage> read_float_image(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) return std::nullopt;
    char magic[4];
    std::int32_t hdr[3];
    if (!f.read(magic, 4) || std::memcmp(magic, "PCBI", 4) != 0) return std::nullopt;
    if (!f.read(reinterpret_cast<char*>(hdr), sizeof hdr)) return std::nullopt;
    if (hdr[0] < 1 || hdr[1] < 1 || hdr[2] < 1 || hdr[2] > 4 ||
        std::int64_t{hdr[0]} * hdr[1] > (std::int64_t{1} << 28))
        return std::nullopt;
    FloatImage im{hdr[0], hdr[1], hdr[2], {}};
    im.data.resize(static_cast<std::size_t>(hdr[0]) * hdr[1] * hdr[2]);
    if (!f.read(reinterpret_cast<char*>(im.data.data()),
                static_cast<std::streamsize>(im.data.size() * sizeof(float))))
        return std::nullopt;
    return im;
}

json number(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (std::isnan(v)) return nullptr;
    return v;
}

double number_from(const json& j) {
    if (j.is_string()) {
        if (j.get<std::string>() == "inf") return std::numeric_limits<double>::infinity();
        if (j.get<std::string>() == "-inf") return -std::numeric_limits<double>::infinity();
    }
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    return j.get<double>();
}

std::string format_number(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

json to_json(const metrics::ErrorStats& e) {
    return {{"rmse", e.rmse},
            {"psnr_db", number(e.psnr_db)},
            {"max_abs", e.max_abs},
            {"p99_abs", e.p99_abs},
            {"ssim_luma", e.ssim_luma}};
}

metrics::ErrorStats stats_from_json(const json& j) {
    metrics::ErrorStats e;
    e.rmse = j.at("rmse").get<double>();
    e.psnr_db = number_from(j.at("psnr_db"));
    e.max_abs = j.at("max_abs").get<double>();
    e.p99_abs = j.at("p99_abs").get<double>();
    e.ssim_luma = j.at("ssim_luma").get<double>();
    return e;
}

json to_json(const Point& p) {
    json j = {
        {"sampler", to_string(p.variant)},
        {"plane_family", is_plane(p.variant) ? render::to_string(p.family) : "-"},
        {"step_mm", p.step_mm ? json(*p.step_mm) : json(p.step_label())},
        {"plane_stride", p.plane_stride},
        {"classification", render::to_string(p.classification)},
        {"threads", p.threads},
        {"threads_used", p.threads_used},
        {"seconds", {{"median", p.seconds.median}, {"min", p.seconds.min}, {"max", p.seconds.max}}},
        {"prepare_seconds", p.prepare_seconds},
        {"samples", p.samples},
        {"samples_per_second", p.samples_per_second},
        {"error", to_json(p.error)},
        {"error_vs_check_reference", to_json(p.error_check)},
        {"key", p.key}};
    if (p.truth_error) j["error_vs_truth"] = to_json(*p.truth_error);
    return j;
}

Point point_from_json(const json& j) {
    Point p;
    const auto v = parse_variant(j.at("sampler").get<std::string>());
    if (!v) throw std::runtime_error("bad sampler");
    p.variant = *v;
    if (is_plane(p.variant)) {
        const auto f = render::parse_plane_family(j.at("plane_family").get<std::string>());
        if (!f) throw std::runtime_error("bad family");
        p.family = *f;
    }
    if (j.at("step_mm").is_number())
        p.step_mm = j.at("step_mm").get<double>();
    else
        p.step_mode = render::parse_step_mode(j.at("step_mm").get<std::string>())
                          .value_or(render::StepMode::Crossings);
    p.plane_stride = j.value("plane_stride", 1);
    const auto cl = render::parse_classification(j.at("classification").get<std::string>());
    if (!cl) throw std::runtime_error("bad classification");
    p.classification = *cl;
    p.threads = j.at("threads").get<int>();
    p.threads_used = j.at("threads_used").get<int>();
    p.seconds = {j.at("seconds").at("median").get<double>(),
                 j.at("seconds").at("min").get<double>(), j.at("seconds").at("max").get<double>()};
    p.prepare_seconds = j.at("prepare_seconds").get<double>();
    p.samples = j.at("samples").get<std::int64_t>();
    p.samples_per_second = j.at("samples_per_second").get<double>();
    p.error = stats_from_json(j.at("error"));
    p.error_check = stats_from_json(j.at("error_vs_check_reference"));
    if (j.contains("error_vs_truth")) p.truth_error = stats_from_json(j.at("error_vs_truth"));
    p.key = j.at("key").get<std::string>();
    return p;
}

}  // namespace planecast::bench::detail
