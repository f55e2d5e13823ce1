// SPDX-License-Identifier: Apache-2.0 — libs/window/src/voi.cpp: DICOM VOI LUT functions
// (PS3.3 C.11.2.1.2/3) and whole-volume windowing.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/window/voi.hpp>

namespace planecast::window {
namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) {
        return c == '_' ? '-' : static_cast<char>(std::tolower(c));
    });
    return out;
}

// Truncation toward zero into [0, out_max]; the conversion dcm2pnm applies (a double cast to
// its unsigned output type), made safe for the tiny negative values rounding can produce.
std::uint32_t truncate(double y, std::uint32_t out_max) noexcept {
    if (!(y > 0.0)) return 0;  // also NaN
    const double t = std::trunc(y);
    return t >= static_cast<double>(out_max) ? out_max : static_cast<std::uint32_t>(t);
}

// Voxels per parallel work item: large enough to amortise the dispatch, small enough to balance.
constexpr std::int64_t kChunk = 1 << 18;

template <class Out>
void window_int16(std::span<const std::int16_t> in, std::span<Out> out, const Int16Lut& lut,
                  int threads) {
    const auto n = static_cast<std::int64_t>(in.size());
    core::parallel_for((n + kChunk - 1) / kChunk, threads, [&](std::int64_t c) {
        const std::int64_t begin = c * kChunk;
        const std::int64_t end = std::min(n, begin + kChunk);
        // Raw locals: a uint8_t store may alias anything, which would otherwise make the
        // compiler reload the table pointer after every voxel
        const std::int16_t* const src = in.data();
        Out* const dst = out.data();
        const std::uint16_t* const zero = lut.data() + 32768;  // entry of value 0
        for (std::int64_t i = begin; i < end; ++i) dst[i] = static_cast<Out>(zero[src[i]]);
    });
}

template <class Out>
void window_float(std::span<const float> in, std::span<Out> out, const VoiWindow& w,
                  std::uint32_t out_max, int threads) {
    const auto n = static_cast<std::int64_t>(in.size());
    core::parallel_for((n + kChunk - 1) / kChunk, threads, [&](std::int64_t c) {
        const std::int64_t begin = c * kChunk;
        const std::int64_t end = std::min(n, begin + kChunk);
        for (std::int64_t i = begin; i < end; ++i)
            out[static_cast<std::size_t>(i)] =
                static_cast<Out>(voi_quantized(w, in[static_cast<std::size_t>(i)], out_max));
    });
}

template <class Out>
void window_volume(const core::Volume& volume, const VoiWindow& w, std::span<Out> out,
                   std::uint32_t out_max, int threads) {
    check_window(w, "window");
    if (out.size() != volume.size())
        throw Error(Errc::Internal, "window_volume: output holds " + std::to_string(out.size()) +
                                        " values for " + std::to_string(volume.size()) + " voxels");
    if (volume.type() == core::VoxelType::Int16) {
        const Int16Lut lut(w, out_max);
        window_int16(volume.int16(), out, lut, threads);
    } else {
        window_float(volume.float32(), out, w, out_max, threads);
    }
}

}  // namespace

std::optional<VoiFunction> parse_voi_function(std::string_view text) noexcept {
    const std::string t = lower(text);
    if (t == "linear") return VoiFunction::Linear;
    if (t == "linear-exact") return VoiFunction::LinearExact;
    if (t == "sigmoid") return VoiFunction::Sigmoid;
    return std::nullopt;
}

const char* to_string(VoiFunction f) noexcept {
    switch (f) {
        case VoiFunction::Linear:
            return "linear";
        case VoiFunction::LinearExact:
            return "linear-exact";
        case VoiFunction::Sigmoid:
            return "sigmoid";
    }
    return "linear";
}

void check_window(const VoiWindow& w, const std::string& what) {
    if (!std::isfinite(w.center) || !std::isfinite(w.width))
        throw Error(Errc::Usage, what + ": window centre and width must be finite numbers");
    // PS3.3 C.11.2.1.2.1: LINEAR needs w >= 1; C.11.2.1.3.1/2: LINEAR_EXACT, SIGMOID need w > 0
    if (w.function == VoiFunction::Linear && w.width < 1.0)
        throw Error(Errc::Usage, what + ": window width " + std::to_string(w.width) +
                                     " is invalid (LINEAR needs W >= 1)");
    if (w.width <= 0.0)
        throw Error(Errc::Usage, what + ": window width " + std::to_string(w.width) +
                                     " is invalid (" + to_string(w.function) + " needs W > 0)");
}

double voi(const VoiWindow& w, double x, double y_min, double y_max) noexcept {
    if (std::isnan(x)) return y_min;
    const double c = w.center;
    const double range = y_max - y_min;
    switch (w.function) {
        case VoiFunction::Linear: {
            const double half = (w.width - 1.0) / 2.0;
            if (x <= c - 0.5 - half) return y_min;
            if (x > c - 0.5 + half) return y_max;
            return ((x - (c - 0.5)) / (w.width - 1.0) + 0.5) * range + y_min;
        }
        case VoiFunction::LinearExact: {
            if (x <= c - w.width / 2.0) return y_min;
            if (x > c + w.width / 2.0) return y_max;
            return ((x - c) / w.width + 0.5) * range + y_min;
        }
        case VoiFunction::Sigmoid:
            return range / (1.0 + std::exp(-4.0 * (x - c) / w.width)) + y_min;
    }
    return y_min;
}

std::uint32_t voi_quantized(const VoiWindow& w, double x, std::uint32_t out_max) noexcept {
    if (std::isnan(x)) return 0;
    const double c = w.center;
    const double high = static_cast<double>(out_max);
    switch (w.function) {
        case VoiFunction::Linear: {
            // DCMTK dimoopxt.h, "VOI LINEAR #6": y = offset + x·gradient, borders per PS3.3
            const double width_1 = w.width - 1.0;
            if (x <= c - 0.5 - width_1 / 2.0) return 0;
            if (x > c - 0.5 + width_1 / 2.0) return out_max;
            const double offset = high - ((c - 0.5) / width_1 + 0.5) * high;
            const double gradient = high / width_1;
            return truncate(offset + x * gradient, out_max);
        }
        case VoiFunction::LinearExact: {
            if (x <= c - w.width / 2.0) return 0;
            if (x > c + w.width / 2.0) return out_max;
            return truncate(((x - c) / w.width + 0.5) * high, out_max);
        }
        case VoiFunction::Sigmoid:
            // DCMTK "VOI SIGMOID #6": outrange / (1 + exp(-4 (x - c) / w)) + low
            return truncate(high / (1.0 + std::exp(-4.0 * (x - c) / w.width)), out_max);
    }
    return 0;
}

Int16Lut::Int16Lut(const VoiWindow& w, std::uint32_t out_max) : m_table(65536) {
    PLANECAST_CHECK(out_max <= 65535);
    for (int x = -32768; x <= 32767; ++x)
        m_table[static_cast<std::size_t>(x + 32768)] =
            static_cast<std::uint16_t>(voi_quantized(w, x, out_max));
}

void window_volume_u8(const core::Volume& volume, const VoiWindow& w, std::span<std::uint8_t> out,
                      int threads) {
    window_volume(volume, w, out, 255, threads);
}

void window_volume_u16(const core::Volume& volume, const VoiWindow& w, std::span<std::uint16_t> out,
                       int threads) {
    window_volume(volume, w, out, 65535, threads);
}

}  // namespace planecast::window
