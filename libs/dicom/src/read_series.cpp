// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/read_series.cpp: decode a scanned series
// into an oriented stack (HU as int16 where it fits, float32 otherwise), files decoded in parallel.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <new>
#include <string>

#include "read_internal.hpp"

#include <planecast/core/parallel.hpp>

namespace planecast::dicom {
namespace {

namespace fs = std::filesystem;

bool is_integer(double v) { return std::abs(v - std::round(v)) < 1e-9; }

// Where each slice of a file lands: output slice k, frame, mosaic tile.
struct Target {
    std::int64_t k;
    std::int32_t frame;
    std::int32_t tile;
    double slope, intercept;
    bool flip;  ///< rows reversed (GE epi_pepolar reversed volumes)
};

// Decodes every file into `vol`. Returns false (int16 only) when a value did not fit; `junk`
// counts stored words with bits outside BitsStored (masked off).
bool decode_into(const SeriesInfo& s, core::Volume& vol, const ImportOptions& opt,
                 std::int64_t& junk) {
    std::map<fs::path, std::vector<Target>> by_file;
    for (std::size_t k = 0; k < s.slices.size(); ++k) {
        const SliceRef& sl = s.slices[k];
        by_file[sl.file].push_back({static_cast<std::int64_t>(k), sl.frame, sl.tile, sl.slope,
                                    sl.intercept, sl.flip_rows});
    }
    std::vector<std::pair<fs::path, std::vector<Target>>> jobs(by_file.begin(), by_file.end());
    const bool as_int = vol.type() == core::VoxelType::Int16;
    const std::int64_t nx = s.columns, ny = s.rows;
    const std::size_t slice_px = static_cast<std::size_t>(nx * ny);
    // Padding: PixelPaddingValue alone, or the whole range up to PixelPaddingRangeLimit
    const auto padding = s.meta.pixel_padding_value;
    std::int32_t pad_lo = 0, pad_hi = 0;
    if (padding) {
        const double lim = s.meta.pixel_padding_range_limit.value_or(*padding);
        pad_lo = static_cast<std::int32_t>(std::min(*padding, lim));
        pad_hi = static_cast<std::int32_t>(std::max(*padding, lim));
    }
    std::atomic<bool> fits{true};
    std::atomic<std::int64_t> junk_words{0};
    const double float_max = static_cast<double>(std::numeric_limits<float>::max());
    std::int16_t* out16 = as_int ? vol.int16().data() : nullptr;
    float* out32 = as_int ? nullptr : vol.float32().data();

    core::parallel_for(static_cast<std::int64_t>(jobs.size()), opt.threads, [&](std::int64_t j) {
        // (no structured binding: clang 14 cannot capture one in the lambda below)
        const fs::path& file = jobs[static_cast<std::size_t>(j)].first;
        const std::vector<Target>& targets = jobs[static_cast<std::size_t>(j)].second;
        std::vector<std::int32_t> frames;
        for (const auto& t : targets)
            if (std::find(frames.begin(), frames.end(), t.frame) == frames.end())
                frames.push_back(t.frame);
        junk_words += detail::decode_frames(
            file, frames,
            [&](std::int32_t f, const std::int32_t* v, std::int64_t rows, std::int64_t cols) {
                for (const auto& t : targets) {
                    if (t.frame != f) continue;
                    // Source block: the whole frame, or one tile of a mosaic (row-major tiles)
                    std::int64_t x0 = 0, y0 = 0;
                    if (t.tile >= 0) {
                        const std::int64_t across = cols / nx;
                        if (across < 1 || cols % nx || rows % ny || t.tile >= across * (rows / ny))
                            throw Error(Errc::BadDicom,
                                        file.string() + ": mosaic size does not match its tiles");
                        x0 = (t.tile % across) * nx;
                        y0 = (t.tile / across) * ny;
                    } else if (rows != ny || cols != nx) {
                        throw Error(Errc::BadDicom,
                                    file.string() + ": Rows x Columns " + std::to_string(rows) +
                                        " x " + std::to_string(cols) + " differ from the series");
                    }
                    const std::size_t base = static_cast<std::size_t>(t.k) * slice_px;
                    const auto islope = static_cast<std::int64_t>(std::llround(t.slope));
                    const auto iinter = static_cast<std::int64_t>(std::llround(t.intercept));
                    bool ok = true;
                    for (std::int64_t y = 0; y < ny; ++y) {
                        const std::int32_t* src = v + (y0 + y) * cols + x0;
                        const std::int64_t row = t.flip ? ny - 1 - y : y;
                        const std::size_t dst = base + static_cast<std::size_t>(row * nx);
                        for (std::int64_t x = 0; x < nx; ++x) {
                            const std::int32_t raw = src[x];
                            const bool pad = padding && raw >= pad_lo && raw <= pad_hi;
                            if (as_int) {
                                const std::int64_t hu =
                                    pad ? std::llround(opt.padding_hu) : islope * raw + iinter;
                                ok = ok && hu >= std::numeric_limits<std::int16_t>::min() &&
                                     hu <= std::numeric_limits<std::int16_t>::max();
                                out16[dst + static_cast<std::size_t>(x)] =
                                    static_cast<std::int16_t>(hu);
                            } else {
                                // Clamped: a double beyond float's range is UB to convert
                                const double val =
                                    pad ? opt.padding_hu : t.slope * raw + t.intercept;
                                out32[dst + static_cast<std::size_t>(x)] =
                                    static_cast<float>(std::clamp(val, -float_max, float_max));
                            }
                        }
                    }
                    if (!ok) fits = false;
                }
            });
    });
    junk = junk_words;
    return fits;
}

}  // namespace

namespace {

// Philips MR: the private precise-float scale (dcm2niix's default) instead of the public rescale
// when asked: FP = (stored · RS + RI) / (RS · SS) = stored / SS + RI / (RS · SS).
bool philips(const SeriesInfo& s) {
    return s.meta.manufacturer.find("Philips") != std::string::npos ||
           s.meta.manufacturer.find("PHILIPS") != std::string::npos;
}

// Philips MR with --philips-scaling float: each slice's rescale folded with its private
// MRScaleSlope (dcm2niix's float values)
SeriesInfo philips_float(const SeriesInfo& in) {
    SeriesInfo floated = in;
    for (auto& sl : floated.slices)
        if (sl.philips_scale_slope && sl.slope != 0.0) {
            const double ss = *sl.philips_scale_slope;
            sl.intercept = sl.intercept / (sl.slope * ss);
            sl.slope = 1.0 / ss;
        }
    return floated;
}

// Refusals before anything is decoded: not an image stack, no slices, a known reason, a bad
// slice (one rule for all, issue 18), an invalid grid
void check_importable(const SeriesInfo& s) {
    if (s.kind != SeriesKind::ImageStack) {
        const std::string what =
            s.instance_files.empty() ? s.series_uid : s.instance_files.front().string();
        throw Error(Errc::Unsupported, what + ": not importable as a volume: " + s.unsupported);
    }
    if (s.slices.empty() && !s.unsupported.empty())
        throw Error(Errc::Unsupported, s.series_uid + ": " + s.unsupported);
    if (s.slices.empty()) throw Error(Errc::BadDicom, s.series_uid + ": series has no slices");
    const std::string first = s.slices.front().file.string();
    if (!s.unsupported.empty()) throw Error(Errc::Unsupported, first + ": " + s.unsupported);
    // One rule for every bad slice, found by the scan (truncated, short PixelData) or while
    // decoding (corrupt RLE/JPEG): the series is refused naming the file, never imported with
    // the slice silently dropped and the rest placed on a regular grid (issue 18)
    for (const auto& w : s.warnings)
        if (w.kind == WarningKind::BadSlice)
            throw Error(Errc::BadDicom, w.message + " (a slice of the series; nothing imported)");
    try {
        core::validate(s.geometry, first);
    } catch (const Error& e) {
        if (e.code() == Errc::LimitExceeded) throw;
        throw Error(Errc::BadDicom, e.what());
    }
}

// The grid is within kMaxVoxels (validated) but may still not fit in memory, e.g. a corrupt
// encapsulated header declaring 40000 x 40000 frames over a few compressed bytes: refuse it
// naming the file instead of dying with a bare "out of memory"
core::Volume allocate_grid(const SeriesInfo& s, bool int16, const std::string& first) {
    try {
        return int16 ? core::Volume::make_int16(s.geometry) : core::Volume::make_float(s.geometry);
    } catch (const std::bad_alloc&) {
        const auto& e = s.geometry.extent;
        throw Error(Errc::LimitExceeded,
                    first + ": the series' " + std::to_string(e[0]) + "x" + std::to_string(e[1]) +
                        "x" + std::to_string(e[2]) + " grid (" +
                        std::to_string(s.geometry.voxel_count() * (int16 ? 2 : 4) >> 20) +
                        " MB) cannot be allocated on this machine; nothing imported");
    }
}

}  // namespace

namespace {

// The slices to decode: one time point's, or (kAllTimePoints) every time point's one after the
// other on a grid of slices × time points (ImportedSeries::time_points)
SeriesInfo choose_time_points(const SeriesInfo& in, int time_point) {
    SeriesInfo s = in;
    if (in.time_points.empty()) return s;
    const auto count = static_cast<int>(in.time_points.size());
    if (time_point != kAllTimePoints) {
        if (time_point < 0 || time_point >= count)
            throw Error(Errc::Usage, in.series_uid + ": no time point " +
                                         std::to_string(time_point) + " (the series has " +
                                         std::to_string(count) + ", 0 to " +
                                         std::to_string(count - 1) + ")");
        s.slices = in.time_points[static_cast<std::size_t>(time_point)].slices;
        return s;
    }
    s.slices.clear();
    for (const auto& tp : in.time_points)
        s.slices.insert(s.slices.end(), tp.slices.begin(), tp.slices.end());
    s.geometry.extent[2] *= count;
    return s;
}

}  // namespace

int parse_time_point(const std::string& text, const SeriesInfo& series) {
    const auto count = static_cast<int>(series.time_points.size());
    if (text == "all") return count ? kAllTimePoints : 0;
    const bool percent = !text.empty() && text.back() == '%';
    const std::string digits = percent ? text.substr(0, text.size() - 1) : text;
    char* end = nullptr;
    const double v = std::strtod(digits.c_str(), &end);
    if (digits.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
        throw Error(Errc::Usage, "--time-point " + text +
                                     ": expected all, an index or a phase "
                                     "such as 75%");
    if (!percent) {
        const auto i = static_cast<int>(v);
        if (i != v || (count ? i >= count : i != 0))
            throw Error(Errc::Usage, "--time-point " + text + ": the series has " +
                                         std::to_string(std::max(count, 1)) + " time point(s)");
        return i;
    }
    int best = -1;
    double dist = 1e300;
    for (int t = 0; t < count; ++t)
        if (const auto& p = series.time_points[static_cast<std::size_t>(t)].phase_percent;
            p && std::abs(*p - v) < dist)
            dist = std::abs(*p - v), best = t;
    if (best < 0)
        throw Error(Errc::Usage, "--time-point " + text +
                                     ": the series has no cardiac phases (no "
                                     "NominalPercentageOfCardiacPhase)");
    return best;
}

namespace {

// Time point records for the sidecar (slices dropped: positions travel separately)
std::vector<TimePoint> time_point_records(const SeriesInfo& in, int time_point) {
    std::vector<TimePoint> out;
    for (std::size_t t = 0; t < in.time_points.size(); ++t)
        if (time_point == kAllTimePoints || static_cast<int>(t) == time_point) {
            TimePoint p = in.time_points[t];
            p.slices.clear();
            out.push_back(std::move(p));
        }
    return out;
}

}  // namespace

core::Volume time_point_volume(const ImportedSeries& im, int t) {
    const bool all = im.time_point == kAllTimePoints;
    const auto count = all ? static_cast<int>(im.time_points.size()) : 1;
    if (t < 0 || t >= count)
        throw Error(Errc::Usage, im.series_uid + ": no time point " + std::to_string(t) +
                                     " in the imported volume (" + std::to_string(count) + ")");
    if (!all) return im.volume;
    const core::Geometry& g = im.time_geometry;
    const auto n = static_cast<std::size_t>(g.voxel_count());
    const auto from = static_cast<std::ptrdiff_t>(n * static_cast<std::size_t>(t));
    if (im.volume.type() == core::VoxelType::Int16) {
        core::Volume v = core::Volume::make_int16(g);
        const auto src = im.volume.int16();
        std::copy(src.begin() + from, src.begin() + from + static_cast<std::ptrdiff_t>(n),
                  v.int16().begin());
        return v;
    }
    core::Volume v = core::Volume::make_float(g);
    const auto src = im.volume.float32();
    std::copy(src.begin() + from, src.begin() + from + static_cast<std::ptrdiff_t>(n),
              v.float32().begin());
    return v;
}

ImportedSeries import_series(const SeriesInfo& in_all, const ImportOptions& opt) {
    const SeriesInfo in = choose_time_points(in_all, opt.time_point);
    const bool has_scale =
        philips(in) && std::any_of(in.slices.begin(), in.slices.end(),
                                   [](const SliceRef& sl) { return sl.philips_scale_slope; });
    const SeriesInfo floated = has_scale && opt.philips_scaling == PhilipsScaling::Float
                                   ? philips_float(in)
                                   : SeriesInfo{};
    const SeriesInfo& s = floated.slices.empty() ? in : floated;
    check_importable(s);
    const std::string first = s.slices.front().file.string();

    // int16 when every rescale is integral (values are checked while decoding), else float32
    // (bounded so that slope · stored + intercept cannot overflow int64)
    bool integral = is_integer(opt.padding_hu) && std::abs(opt.padding_hu) <= 32768.0;
    for (const auto& sl : s.slices)
        integral = integral && is_integer(sl.slope) && is_integer(sl.intercept) &&
                   std::abs(sl.slope) <= 65536.0 && std::abs(sl.intercept) <= 1e9;
    auto allocate = [&](bool int16) { return allocate_grid(s, int16, first); };
    ImportedSeries out;
    out.volume = allocate(integral);
    std::int64_t junk = 0;
    if (!decode_into(s, out.volume, opt, junk)) {
        out.volume = core::Volume();  // release before the float copy is allocated
        out.volume = allocate(false);
        decode_into(s, out.volume, opt, junk);
    }
    out.meta = s.meta;
    out.warnings = s.warnings;
    if (junk > 0)
        out.warnings.push_back({WarningKind::JunkHighBits,
                                std::to_string(junk) +
                                    " stored samples had bits set outside BitsStored " +
                                    std::to_string(s.meta.bits_stored) + "; masked off",
                                0.0, junk, std::nullopt});
    out.series_uid = s.series_uid;
    out.orientation = s.orientation;
    if (has_scale) out.philips_scaling = to_string(opt.philips_scaling);
    out.time_points = time_point_records(in_all, opt.time_point);
    out.time_key = in_all.time_key;
    out.time_point = in_all.time_points.empty() ? 0 : opt.time_point;
    out.time_geometry = in_all.geometry;
    const std::size_t per_volume = in_all.time_points.empty() || opt.time_point != kAllTimePoints
                                       ? s.slices.size()
                                       : in_all.slices.size();
    out.slice_positions.reserve(per_volume);
    for (std::size_t k = 0; k < per_volume; ++k) {
        const SliceRef& sl = s.slices[k];
        out.slice_positions.push_back(sl.position);
        out.slice_window_centers.push_back(sl.window_centers);
        out.slice_window_widths.push_back(sl.window_widths);
    }
    return out;
}

}  // namespace planecast::dicom
