// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/scan_series.cpp: walk a folder, read headers
// in parallel, group by SeriesInstanceUID, split, sort along the normal, check spacing (SPEC §3).
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>

#include "read_internal.hpp"
#include <sys/stat.h>

#include <planecast/core/parallel.hpp>
#include <planecast/core/statistics.hpp>

namespace planecast::dicom {
namespace {

namespace fs = std::filesystem;
using core::Vec3;
using detail::FileHeader;
using detail::FrameHeader;

constexpr double kPi = 3.14159265358979323846;
// Largest lateral drift of a stack that is rounding, not shear (see build_series)
constexpr double kShearToleranceMm = 0.2;

using detail::fmt;

// The walk visits each folder and counts each file once, identified by device + inode, so
// symlink loops (`self -> .`, `up -> ..`) and links to files already seen add nothing; it
// stops at kMaxWalkDepth levels and kMaxWalkFiles files (issue 18).
constexpr int kMaxWalkDepth = 32;
constexpr std::size_t kMaxWalkFiles = 1000000;
using FileId = std::pair<std::uint64_t, std::uint64_t>;

struct Walk {
    std::set<FileId> seen;  // folders and files already listed
    bool truncated = false;
};

std::optional<FileId> file_id(const fs::path& p) {
    struct ::stat st {};
    if (::stat(p.c_str(), &st) != 0) return std::nullopt;
    return FileId{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

// Collect regular files below `dir`; unreadable sub-folders become skipped entries.
void list_files(const fs::path& dir, std::vector<fs::path>& out, ScanReport& report, int depth,
                Walk& walk) {
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) {
        if (depth == 0)
            throw Error(Errc::InputMissing,
                        dir.string() + ": cannot list folder (" + ec.message() + ")");
        report.skipped.push_back(
            {dir, "cannot list folder (" + ec.message() + ")", Errc::InputMissing});
        return;
    }
    if (const auto id = file_id(dir)) walk.seen.insert(*id);
    std::vector<fs::path> entries;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) break;
        entries.push_back(it->path());
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& p : entries) {
        std::error_code sec;
        const auto st = fs::status(p, sec);
        if (!fs::is_directory(st) && !fs::is_regular_file(st)) continue;
        const auto id = file_id(p);
        if (id && !walk.seen.insert(*id).second) continue;  // a loop or a second link
        if (fs::is_directory(st)) {
            if (depth < kMaxWalkDepth) list_files(p, out, report, depth + 1, walk);
        } else if (out.size() < kMaxWalkFiles) {
            out.push_back(p);
        } else if (!walk.truncated) {
            walk.truncated = true;
            report.skipped.push_back({p,
                                      "more than " + std::to_string(kMaxWalkFiles) +
                                          " files below the folder; the rest are not read",
                                      Errc::LimitExceeded});
        }
    }
}

// One usable 2-D image before series assembly.
struct Item {
    const FileHeader* header;
    std::int32_t frame;
    FrameHeader fh;
};

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

bool same_stack(const Item& a, const Item& b) {
    if (a.header->rows != b.header->rows || a.header->columns != b.header->columns) return false;
    const auto& oa = *a.fh.orientation;
    const auto& ob = *b.fh.orientation;
    for (int i = 0; i < 6; ++i)
        if (!near(oa[i], ob[i], 1e-3)) return false;
    const auto& sa = *a.fh.pixel_spacing;
    const auto& sb = *b.fh.pixel_spacing;
    return near(sa[0], sb[0], 1e-4 * sa[0]) && near(sa[1], sb[1], 1e-4 * sa[1]);
}

void merge_meta(SeriesMetadata& into, const SeriesMetadata& m) {
    for (const auto& ts : m.transfer_syntaxes)
        if (std::find(into.transfer_syntaxes.begin(), into.transfer_syntaxes.end(), ts) ==
            into.transfer_syntaxes.end())
            into.transfer_syntaxes.push_back(ts);
}

// Slices of a Siemens mosaic: tile k sits at the corrected corner + k·spacing·normal
// (dcm2niix nii_dicom.cpp mosaic correction: shift by half the unused mosaic width/height).
// Every mosaic file of one series is one volume of it (a 4-D series when there are several).
bool expand_mosaic(const Item& it, SeriesInfo& s, Vec3 r, Vec3 c, Vec3& n, double& dz) {
    const FileHeader& h = *it.header;
    const int count = h.mosaic_images;
    if (count <= 1) {
        s.unsupported = "Siemens mosaic not supported: NumberOfImagesInMosaic missing";
        s.warnings.push_back({WarningKind::Mosaic, h.file.string() + ": " + s.unsupported});
        return false;
    }
    const int across = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
    if (h.rows % across || h.columns % across) {
        s.unsupported = "Siemens mosaic not supported: " + std::to_string(h.rows) + " x " +
                        std::to_string(h.columns) + " is not a grid of " + std::to_string(across) +
                        " x " + std::to_string(across) + " tiles";
        s.warnings.push_back({WarningKind::Mosaic, h.file.string() + ": " + s.unsupported});
        return false;
    }
    const std::int64_t tr = h.rows / across, tc = h.columns / across;
    const auto& ps = *it.fh.pixel_spacing;
    const Vec3 corner =
        *it.fh.position + r * (ps[1] * (h.columns - tc) / 2.0) + c * (ps[0] * (h.rows - tr) / 2.0);
    if (h.csa_slice_normal && core::dot(*h.csa_slice_normal, n) < 0) n = -n;
    dz = h.spacing_between_slices.value_or(h.meta.slice_thickness_mm.value_or(1.0));
    if (!(dz > 0)) dz = 1.0;
    const bool first = s.slices.empty();
    s.rows = tr;
    s.columns = tc;
    for (int k = 0; k < count; ++k)
        s.slices.push_back({h.file, it.frame, k, corner + n * (k * dz), it.fh.slope,
                            it.fh.intercept, h.meta.window_centers, h.meta.window_widths,
                            std::nullopt, it.fh.keys, false});
    if (first)
        s.warnings.push_back({WarningKind::Mosaic,
                              "Siemens mosaic de-mosaiced into " + std::to_string(count) +
                                  " slices of " + std::to_string(tr) + " x " + std::to_string(tc),
                              0.0, count, std::nullopt});
    return true;
}

// Series fields from the first item, files counted, text and rescale problems warned
SeriesInfo start_series(const std::vector<Item>& items) {
    SeriesInfo s;
    const FileHeader& h0 = *items.front().header;
    s.meta = h0.meta;
    s.meta.frame_type = items.front().fh.frame_type;
    s.meta.rescale_slope = items.front().fh.slope;
    s.meta.rescale_intercept = items.front().fh.intercept;
    s.series_uid = h0.series_uid;
    s.study_uid = h0.study_uid;
    s.sop_class_name = h0.sop_class_name;
    s.rows = h0.rows;
    s.columns = h0.columns;
    std::set<fs::path> files;
    bool invalid_slope = false;
    for (const auto& it : items) {
        files.insert(it.header->file);
        merge_meta(s.meta, it.header->meta);
        invalid_slope = invalid_slope || it.fh.slope_invalid;
    }
    s.files = static_cast<std::int64_t>(files.size());
    for (const auto& it : items)
        if (!it.header->text_problem.empty()) {
            s.warnings.push_back(
                {WarningKind::TextNotConverted,
                 it.header->file.filename().string() + ": " + it.header->text_problem});
            break;
        }
    if (invalid_slope)
        s.warnings.push_back({WarningKind::InvalidRescale,
                              "RescaleSlope 0 or invalid in at least one slice; slope 1 used"});
    return s;
}

// Slices: tiles of mosaics (every file of the stack one), or one per item. Returns whether the
// stack is a mosaic (then `n` may flip to the CSA normal and `mosaic_dz` is the tile spacing).
bool collect_slices(const std::vector<Item>& items, SeriesInfo& s, Vec3 r, Vec3 c, Vec3& n,
                    double& mosaic_dz) {
    const FileHeader& h0 = *items.front().header;
    const bool mosaic =
        std::all_of(items.begin(), items.end(), [](const Item& it) { return it.header->mosaic; });
    if (mosaic) {
        for (const auto& it : items)
            if (!expand_mosaic(it, s, r, c, n, mosaic_dz)) {
                s.slices.assign(1, {h0.file,
                                    0,
                                    -1,
                                    *items.front().fh.position,
                                    1.0,
                                    0.0,
                                    {},
                                    {},
                                    std::nullopt,
                                    {},
                                    false});
                break;
            }
        return s.unsupported.empty();
    }
    if (h0.mosaic)
        s.warnings.push_back({WarningKind::Mosaic, "Siemens mosaic files stacked as 2-D"});
    bool reversed = false;
    for (const auto& it : items) {
        s.slices.push_back({it.header->file, it.frame, -1, *it.fh.position, it.fh.slope,
                            it.fh.intercept, it.fh.window_centers, it.fh.window_widths,
                            it.fh.philips_scale_slope, it.fh.keys, it.fh.keys.ge_pepolar_reversed});
        reversed = reversed || it.fh.keys.ge_pepolar_reversed;
    }
    if (reversed)
        s.warnings.push_back({WarningKind::PhaseEncodingReversed,
                              "GE epi_pepolar volumes acquired with reversed phase-encoding "
                              "polarity: rows flipped (as dcm2niix does), kept as a series of "
                              "their own"});
    return false;
}

// Steps along the normal that differ from the median `med` by more than 1 %: a whole multiple
// is missing slices, anything else irregular spacing. Returns whether any step differs.
bool warn_uneven_steps(SeriesInfo& s, const std::vector<double>& along, double med) {
    bool irregular = false;
    for (std::size_t k = 0; k < along.size(); ++k) {
        if (std::abs(along[k] - med) <= 0.01 * med) continue;
        irregular = true;
        const double ratio = along[k] / med;
        const auto m = static_cast<std::int64_t>(std::llround(ratio));
        if (m >= 2 && std::abs(ratio - static_cast<double>(m)) < 0.1) {
            s.warnings.push_back({WarningKind::MissingSlice,
                                  std::to_string(m - 1) + " slice(s) missing: gap of " +
                                      fmt(along[k]) + " mm after " + fmt(s.slices[k].position) +
                                      " (median step " + fmt(med) + " mm)",
                                  along[k], m - 1, s.slices[k].position});
        } else {
            s.warnings.push_back({WarningKind::IrregularSpacing,
                                  "irregular spacing: step of " + fmt(along[k]) + " mm after " +
                                      fmt(s.slices[k].position) + " (median " + fmt(med) + " mm)",
                                  along[k], 0, s.slices[k].position});
        }
    }
    return irregular;
}

// Every slice on the line through the first and last (the k axis of the volume): beyond half
// a pixel (stack_from_positions' rule) the stack cannot be represented
void check_off_axis(SeriesInfo& s, const std::array<double, 2>& ps) {
    const Vec3 u = core::normalized(s.slices.back().position - s.slices.front().position);
    const double tol = 0.5 * std::min(ps[0], ps[1]);
    for (const auto& sl : s.slices) {
        const Vec3 d = sl.position - s.slices.front().position;
        const double off = core::norm(d - u * core::dot(d, u));
        if (!(off > tol)) continue;
        const std::string what = sl.file.string() + ": slice at " + fmt(sl.position) + " lies " +
                                 fmt(off) + " mm (" + fmt(off / std::min(ps[0], ps[1]), 3) +
                                 " pixels) off the stack's slice axis";
        s.warnings.push_back({WarningKind::OffAxisSlice, what, off, 1, sl.position});
        if (s.unsupported.empty())
            s.unsupported = what + "; the stack cannot be represented as one volume";
    }
}

// Slice step of a stack of two or more slices from positions along the normal (SPEC §2), with
// the irregular/missing/off-axis/tilt checks
Vec3 stack_step(SeriesInfo& s, Vec3 n, const std::array<double, 2>& ps,
                const std::optional<double>& gantry_tilt_deg) {
    const std::size_t count = s.slices.size();
    std::vector<double> along, length;
    for (std::size_t k = 0; k + 1 < count; ++k) {
        const Vec3 d = s.slices[k + 1].position - s.slices[k].position;
        along.push_back(core::dot(d, n));
        length.push_back(core::norm(d));
    }
    const double med = core::median(along);
    const bool irregular = warn_uneven_steps(s, along, med);
    const Vec3 span = s.slices.back().position - s.slices.front().position;
    Vec3 step = irregular ? core::normalized(span) * core::median(length)
                          : span / static_cast<double>(count - 1);
    check_off_axis(s, ps);
    // Shear from the geometry: the last slice's drift off the first slice's normal. Stored
    // decimals (DS, ≥ 1 decimal in practice) move each position by ≤ 0.05 mm per axis, so
    // rounding drifts ≤ √3·0.1 ≈ 0.17 mm over any stack; below min(0.2 mm, half a pixel) it is
    // no shear (and far below a voxel), and the stack axis is the normal itself
    // (docs/dicom.md).
    const double lateral = core::norm(span - core::dot(span, n) * n);
    if (lateral <= std::min(kShearToleranceMm, 0.5 * std::min(ps[0], ps[1])))
        step = n * (irregular ? med : core::dot(span, n) / static_cast<double>(count - 1));
    const double cosang = std::min(1.0, std::abs(core::dot(core::normalized(step), n)));
    const double tilt = std::acos(cosang) * 180.0 / kPi;
    if (tilt > 0.01) {
        std::string msg = "gantry tilt / sheared stack: slice offset is " + fmt(tilt) +
                          " deg from the slice normal";
        if (gantry_tilt_deg) msg += " (GantryDetectorTilt " + fmt(*gantry_tilt_deg) + ")";
        s.warnings.push_back({WarningKind::GantryTilt, msg, tilt, 0, std::nullopt});
    }
    return step;
}

void warn_pixel_padding(SeriesInfo& s, const FileHeader& h0) {
    if (!h0.pixel_padding) return;
    s.warnings.push_back(
        {WarningKind::PixelPadding,
         "PixelPaddingValue " + std::to_string(*h0.pixel_padding) +
             (h0.meta.pixel_padding_range_limit
                  ? " with PixelPaddingRangeLimit " + fmt(*h0.meta.pixel_padding_range_limit, 10) +
                        " present: the whole stored range is padding, "
                        "mapped to the padding HU"
                  : std::string(" present: padded voxels are mapped to "
                                "the padding HU")),
         static_cast<double>(*h0.pixel_padding), 0, std::nullopt});
}

// Sort, de-duplicate and check one stack; fills geometry and warnings.
SeriesInfo build_series(const std::vector<Item>& items) {
    const FileHeader& h0 = *items.front().header;
    const auto& o = *items.front().fh.orientation;
    const auto& ps = *items.front().fh.pixel_spacing;
    const Vec3 r = core::normalized({o[0], o[1], o[2]});
    Vec3 c = core::normalized({o[3], o[4], o[5]});
    // Cosines stored with few decimals are a few 1e-6 off perpendicular: rounding, not geometry
    if (std::abs(core::dot(r, c)) < 1e-4) c = core::normalized(c - core::dot(c, r) * r);
    Vec3 n = core::normalized(core::cross(r, c));
    SeriesInfo s = start_series(items);
    double mosaic_dz = 0.0;
    const bool mosaic = collect_slices(items, s, r, c, n, mosaic_dz);
    detail::assemble_time_points(s, n);  // sorted; time points or duplicates (scan_time.cpp)
    const std::size_t count = s.slices.size();

    // Spacing from positions along the normal (SPEC §2), irregular/missing/tilt checks
    Vec3 step = n * (mosaic ? mosaic_dz : h0.meta.slice_thickness_mm.value_or(1.0));
    if (count == 1 && !mosaic) {
        if (!(core::norm(step) > 0)) step = n;
        s.warnings.push_back({WarningKind::SingleSlice, "single slice: slice spacing " +
                                                            fmt(core::norm(step)) +
                                                            " mm from SliceThickness (or 1 mm)"});
    } else if (count >= 2) {
        step = stack_step(s, n, ps, h0.gantry_tilt_deg);
    }
    warn_pixel_padding(s, h0);

    // Geometry: i along a row (row cosine), j down a column, k the slice offset
    core::Geometry& g = s.geometry;
    g.extent = {s.columns, s.rows, static_cast<std::int64_t>(s.slices.size())};
    g.spacing = {ps[1], ps[0], core::norm(step)};
    g.origin = s.slices.front().position;
    g.direction = core::Mat3::from_columns(r, c, core::normalized(step));
    s.orientation = orientation_label(r, c);
    return s;
}

// Colour images and encapsulated documents of one series (and SOP class): one listed entry
// that import refuses with `reason` (SeriesKind ColourImages / Documents).
SeriesInfo listed_series(const std::vector<const FileHeader*>& files) {
    const FileHeader& h0 = *files.front();
    SeriesInfo s;
    s.kind = h0.skip == detail::SkipKind::Colour ? SeriesKind::ColourImages : SeriesKind::Documents;
    const bool stack = h0.skip == detail::SkipKind::None;  // a mosaic without positions
    if (stack) s.kind = SeriesKind::ImageStack;
    s.series_uid = h0.series_uid;
    s.study_uid = h0.study_uid;
    s.sop_class_name = h0.sop_class_name;
    s.meta = h0.meta;
    s.unsupported = stack ? "mosaic without ImagePositionPatient (" +
                                (h0.meta.manufacturer.empty() ? std::string("unknown maker")
                                                              : h0.meta.manufacturer) +
                                "): its slice positions are unknown, not supported"
                          : h0.skip_reason;
    s.orientation = "none";
    std::int64_t frames = 0;
    for (const FileHeader* h : files) {
        s.instance_files.push_back(h->file);
        merge_meta(s.meta, h->meta);
        frames += h->frames;
        if (!h->text_problem.empty() && s.warnings.empty())
            s.warnings.push_back({WarningKind::TextNotConverted,
                                  h->file.filename().string() + ": " + h->text_problem});
    }
    s.files = static_cast<std::int64_t>(files.size());
    if (s.kind != SeriesKind::Documents) {
        s.rows = h0.rows;
        s.columns = h0.columns;
        s.geometry.extent = {h0.columns, h0.rows, frames};
    } else {
        s.geometry.extent = {0, 0, 0};
    }
    return s;
}

std::string bucket_key(const Item& it) {
    const FileHeader& h = *it.header;
    std::string key = h.series_uid + "|" +
                      (h.meta.series_number ? std::to_string(*h.meta.series_number) : "") + "|" +
                      it.fh.frame_type;
    // Echoes, magnitude/phase and GE reversed-polarity volumes are series of their own (as
    // dcm2niix writes them: _e2, _ph, series 1000 + n); a file without geometry is one volume.
    const ImageKeys& k = it.fh.keys;
    if (k.echo) key += "|echo " + fmt(*k.echo, 8);
    if (!k.complex.empty()) key += "|" + k.complex;
    if (k.ge_pepolar_reversed) key += "|pepolar reversed";
    if (!it.fh.position) key += "|" + h.file.string();
    return key;
}

}  // namespace

const char* to_string(WarningKind k) noexcept {
    switch (k) {
        case WarningKind::GantryTilt:
            return "gantry_tilt";
        case WarningKind::IrregularSpacing:
            return "irregular_spacing";
        case WarningKind::MissingSlice:
            return "missing_slice";
        case WarningKind::DuplicatePosition:
            return "duplicate_position";
        case WarningKind::LocalizerSkipped:
            return "localizer_skipped";
        case WarningKind::NonImageSkipped:
            return "non_image_skipped";
        case WarningKind::MixedAcquisition:
            return "mixed_acquisition";
        case WarningKind::BadSlice:
            return "bad_slice";
        case WarningKind::InvalidRescale:
            return "invalid_rescale";
        case WarningKind::NoGeometry:
            return "no_geometry";
        case WarningKind::PixelPadding:
            return "pixel_padding";
        case WarningKind::Mosaic:
            return "mosaic";
        case WarningKind::SingleSlice:
            return "single_slice";
        case WarningKind::JunkHighBits:
            return "junk_high_bits";
        case WarningKind::OffAxisSlice:
            return "off_axis_slice";
        case WarningKind::TextNotConverted:
            return "text_not_converted";
        case WarningKind::UnreadableFileSkipped:
            return "unreadable_file_skipped";
        case WarningKind::TimePoints:
            return "time_points";
        case WarningKind::TimePointShort:
            return "time_point_short";
        case WarningKind::TimePointPositions:
            return "time_point_positions";
        case WarningKind::UnevenTiming:
            return "uneven_timing";
        case WarningKind::PhaseEncodingReversed:
            return "phase_encoding_reversed";
    }
    return "unknown";
}

const char* to_string(PhilipsScaling s) noexcept {
    return s == PhilipsScaling::Float ? "float" : "display";
}

const char* to_string(SeriesKind k) noexcept {
    switch (k) {
        case SeriesKind::ImageStack:
            return "image_stack";
        case SeriesKind::ColourImages:
            return "colour_images";
        case SeriesKind::Documents:
            return "documents";
    }
    return "unknown";
}

// --series as an index or a SeriesInstanceUID; without it the folder must hold one image
// series (colour images and documents, listed by the scan after the image series, are not
// counted: picking one of them fails in import_series as Unsupported).
const SeriesInfo& select_series(const std::vector<SeriesInfo>& all, const ScanReport& report,
                                const std::string& dir, const std::string& which) {
    std::vector<const SeriesInfo*> stacks;
    for (const auto& s : all)
        if (s.kind == SeriesKind::ImageStack) stacks.push_back(&s);
    if (stacks.empty()) {
        // A folder of only bad files fails with the first file's own error
        if (!report.skipped.empty())
            throw Error(report.skipped.front().code, report.skipped.front().reason);
        if (!all.empty() && which.empty()) return all.front();  // refused as Unsupported
        if (all.empty()) throw Error(Errc::InputMissing, dir + ": no DICOM image series found");
    }
    if (which.empty()) {
        if (stacks.size() == 1) return *stacks.front();
        throw Error(Errc::Usage, dir + ": " + std::to_string(stacks.size()) +
                                     " series found; choose one with --series INDEX|UID "
                                     "(see planecast-scan)");
    }
    for (const auto& s : all)
        if (s.series_uid == which) return s;
    if (which.find_first_not_of("0123456789") == std::string::npos) {
        const auto i = std::stoul(which);
        if (i < all.size()) return all[i];
    }
    throw Error(Errc::Usage, dir + ": no series " + which + " (see planecast-scan)");
}

std::string orientation_label(const Vec3& row_cosine, const Vec3& column_cosine) {
    const Vec3 n = core::normalized(core::cross(row_cosine, column_cosine));
    const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
    const double limit = std::cos(10.0 * kPi / 180.0);
    if (az >= limit) return "axial";
    if (ay >= limit) return "coronal";
    if (ax >= limit) return "sagittal";
    return "oblique";
}

namespace detail {
namespace {

// Usable images by bucket (UID + series number + frame type), colour images and documents by
// (kind, SeriesInstanceUID, SOP class), both in first-seen order
struct Sorted {
    std::map<std::string, std::vector<Item>> buckets;
    std::vector<std::string> order;
    std::map<std::string, std::vector<const FileHeader*>> listed;
    std::vector<std::string> listed_order;
};

// Usable images by bucket; skipped files noted
Sorted sort_headers(const std::vector<FileHeader>& headers, ScanReport& report) {
    Sorted out;
    auto bad = [&](const FileHeader& h, const std::string& why) {
        report.skipped.push_back(
            {h.file, h.file.string() + ": " + why, Errc::BadDicom, h.series_uid});
    };
    for (const auto& h : headers) {
        if (h.skip == SkipKind::Colour || h.skip == SkipKind::Document) {
            const std::string key = std::to_string(static_cast<int>(h.skip)) + "|" + h.series_uid +
                                    "|" + h.sop_class_uid + "|" + h.skip_reason;
            if (!out.listed.count(key)) out.listed_order.push_back(key);
            out.listed[key].push_back(&h);
            continue;
        }
        if (h.skip != SkipKind::None) {
            const bool loc = h.skip == SkipKind::Localizer;
            // Valid DICOM planecast does not import (a localizer, a structured report, a
            // DICOMDIR): Unsupported, the reason naming the file (issue 18)
            report.skipped.push_back(
                {h.file, h.file.string() + ": " + h.skip_reason, Errc::Unsupported});
            report.notes.push_back(
                {loc ? WarningKind::LocalizerSkipped : WarningKind::NonImageSkipped,
                 h.file.filename().string() + ": skipped, " + h.skip_reason});
            continue;
        }
        for (std::int32_t f = 0; f < static_cast<std::int32_t>(h.frame_headers.size()); ++f) {
            Item it{&h, f, h.frame_headers[static_cast<std::size_t>(f)]};
            const bool any = it.fh.position || it.fh.orientation || it.fh.pixel_spacing;
            const bool all = it.fh.position && it.fh.orientation && it.fh.pixel_spacing;
            if (!it.fh.position && it.fh.orientation && it.fh.pixel_spacing &&
                (h.mosaic || h.meta.manufacturer.rfind("UIH", 0) == 0)) {
                // UIH mosaics carry no ImagePositionPatient per file: listed, not importable
                const std::string key = "mosaic without position|" + h.series_uid;
                if (!out.listed.count(key)) out.listed_order.push_back(key);
                out.listed[key].push_back(&h);
                break;
            }
            if (any && !all) {
                std::string missing;
                if (!it.fh.position) missing += " ImagePositionPatient";
                if (!it.fh.orientation) missing += " ImageOrientationPatient";
                if (!it.fh.pixel_spacing) missing += " PixelSpacing";
                bad(h, "missing" + missing);
                break;
            }
            if (all) {
                const auto& o = *it.fh.orientation;
                const Vec3 nrm = core::cross({o[0], o[1], o[2]}, {o[3], o[4], o[5]});
                const auto& ps = *it.fh.pixel_spacing;
                if (core::norm(nrm) < 1e-3 || !(ps[0] > 0) || !(ps[1] > 0)) {
                    bad(h, "degenerate ImageOrientationPatient or PixelSpacing");
                    break;
                }
            }
            const std::string key = bucket_key(it);
            if (!out.buckets.count(key)) out.order.push_back(key);
            out.buckets[key].push_back(std::move(it));
        }
    }
    return out;
}

// No geometry at all: unit spacing, identity orientation, explicitly warned
SeriesInfo no_geometry_series(const std::vector<Item>& items) {
    SeriesInfo s;
    const FileHeader& h = *items.front().header;
    s.meta = h.meta;
    s.series_uid = h.series_uid;
    s.study_uid = h.study_uid;
    s.sop_class_name = h.sop_class_name;
    s.rows = h.rows;
    s.columns = h.columns;
    s.files = 1;
    for (const auto& it : items)
        s.slices.push_back({h.file, it.frame, -1, Vec3{0, 0, static_cast<double>(it.frame)},
                            it.fh.slope, it.fh.intercept, it.fh.window_centers, it.fh.window_widths,
                            it.fh.philips_scale_slope, it.fh.keys, false});
    s.geometry.extent = {h.columns, h.rows, static_cast<std::int64_t>(items.size())};
    s.orientation = "unknown";
    s.warnings.push_back({WarningKind::NoGeometry,
                          "no ImagePositionPatient/ImageOrientationPatient/PixelSpacing: "
                          "unit spacing, identity orientation, origin 0 assumed"});
    return s;
}

// Splits one bucket into compatible stacks; stray small stacks of another orientation are
// localizers (SPEC §3), noted and skipped; the other stacks become series.
std::vector<std::vector<Item>> split_stacks(const std::vector<Item>& items, ScanReport& report) {
    std::vector<std::vector<Item>> stacks;
    for (const auto& it : items) {
        auto found = std::find_if(stacks.begin(), stacks.end(),
                                  [&](const auto& st) { return same_stack(st.front(), it); });
        if (found == stacks.end())
            stacks.push_back({it});
        else
            found->push_back(it);
    }
    std::size_t largest = 0, biggest = 0;
    for (std::size_t n = 0; n < stacks.size(); ++n)
        if (stacks[n].size() > largest) largest = stacks[n].size(), biggest = n;
    // A localizer is a small stack whose *orientation* differs from the largest stack's;
    // one that differs only in size or PixelSpacing is a mixed acquisition (docs/dicom.md)
    auto same_orientation = [](const Item& a, const Item& b) {
        for (int i = 0; i < 6; ++i)
            if (!near((*a.fh.orientation)[i], (*b.fh.orientation)[i], 1e-3)) return false;
        return true;
    };
    const Item big = stacks[biggest].front();  // before any stack is moved out
    std::vector<std::vector<Item>> kept;
    for (auto& st : stacks) {
        if (stacks.size() > 1 && st.size() <= 2 && largest >= 3 &&
            !same_orientation(st.front(), big)) {
            for (const auto& it : st) {
                report.skipped.push_back({it.header->file,
                                          "localizer (orientation inconsistent with the stack)",
                                          Errc::Unsupported});
                report.notes.push_back(
                    {WarningKind::LocalizerSkipped, it.header->file.filename().string() +
                                                        ": skipped, orientation inconsistent with "
                                                        "the stack"});
            }
            continue;
        }
        kept.push_back(std::move(st));
    }
    return kept;
}

// Mixed acquisitions: one SeriesInstanceUID became several series (warned); then a
// deterministic order and unique ids ("UID#1", "UID#2"...)
void order_and_name(std::vector<SeriesInfo>& out) {
    std::map<std::string, int> per_uid;
    for (const auto& s : out) ++per_uid[s.series_uid];
    for (auto& s : out) {
        const int n = per_uid[s.series_uid];
        if (n > 1) {
            s.warnings.push_back(
                {WarningKind::MixedAcquisition,
                 "SeriesInstanceUID holds " + std::to_string(n) +
                     " acquisitions (split by series number, frame type, orientation, size, "
                     "echo, magnitude/phase or phase-encoding polarity)",
                 0.0, n, std::nullopt});
        }
    }
    std::stable_sort(out.begin(), out.end(), [](const SeriesInfo& a, const SeriesInfo& b) {
        const int na = a.meta.series_number.value_or(0), nb = b.meta.series_number.value_or(0);
        if (na != nb) return na < nb;
        if (a.series_uid != b.series_uid) return a.series_uid < b.series_uid;
        return a.meta.frame_type < b.meta.frame_type;
    });
    std::map<std::string, int> seen;
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].index = static_cast<int>(i);
        const int k = seen[out[i].series_uid]++;
        if (per_uid[out[i].series_uid] > 1) out[i].series_uid += "#" + std::to_string(k + 1);
    }
}

}  // namespace

std::vector<SeriesInfo> assemble_series(std::vector<FileHeader> headers, ScanReport& report) {
    Sorted sorted = sort_headers(headers, report);
    std::vector<SeriesInfo> out;
    for (const auto& key : sorted.order) {
        const auto& items = sorted.buckets[key];
        if (!items.front().fh.position) {
            out.push_back(no_geometry_series(items));
            continue;
        }
        for (const auto& st : split_stacks(items, report)) out.push_back(build_series(st));
    }
    order_and_name(out);

    // Colour images and documents after every image stack (stack indices stay as they were)
    std::vector<SeriesInfo> extra;
    for (const auto& key : sorted.listed_order) extra.push_back(listed_series(sorted.listed[key]));
    std::stable_sort(extra.begin(), extra.end(), [](const SeriesInfo& a, const SeriesInfo& b) {
        const int na = a.meta.series_number.value_or(0), nb = b.meta.series_number.value_or(0);
        if (na != nb) return na < nb;
        if (a.kind != b.kind) return a.kind < b.kind;
        return a.series_uid < b.series_uid;
    });
    for (auto& s : extra) {
        s.index = static_cast<int>(out.size());
        out.push_back(std::move(s));
    }
    return out;
}

}  // namespace detail

std::vector<SeriesInfo> scan(const fs::path& dir, ScanReport& report, const ScanOptions& options) {
    std::error_code ec;
    if (!fs::exists(dir, ec))
        throw Error(Errc::InputMissing, dir.string() + ": no such file or folder");
    std::vector<fs::path> files;
    if (fs::is_directory(dir, ec)) {
        Walk walk;
        list_files(dir, files, report, 0, walk);
    } else
        files.push_back(dir);
    report.files_seen += static_cast<std::int64_t>(files.size());

    // Read headers in parallel; a bad file becomes one skipped line naming it
    std::vector<std::optional<FileHeader>> headers(files.size());
    std::vector<std::optional<SkippedFile>> failures(files.size());
    core::parallel_for(
        static_cast<std::int64_t>(files.size()), options.threads, [&](std::int64_t i) {
            const auto k = static_cast<std::size_t>(i);
            try {
                headers[k] = detail::read_file_header(files[k]);
            } catch (const detail::HeaderError& e) {
                failures[k] = SkippedFile{files[k], e.what(), e.code(), e.series_uid};
            } catch (const Error& e) {
                failures[k] = SkippedFile{files[k], e.what(), e.code()};
            } catch (const std::exception& e) {
                failures[k] =
                    SkippedFile{files[k], files[k].string() + ": " + e.what(), Errc::BadDicom};
            }
        });
    std::vector<FileHeader> ok;
    for (std::size_t k = 0; k < files.size(); ++k) {
        if (headers[k]) ok.push_back(std::move(*headers[k]));
        if (failures[k]) report.skipped.push_back(std::move(*failures[k]));
    }
    auto series = detail::assemble_series(std::move(ok), report);

    // A series with a bad slice still lists the others and names the bad one; an unreadable
    // file naming no series might have been a slice of any: every image stack names it, so
    // that an import carries it in its warnings (the corrupt corpus' silent skip)
    for (const auto& sk : report.skipped) {
        const bool unreadable = sk.series_uid.empty() && sk.code == Errc::BadDicom;
        if (sk.series_uid.empty() && !unreadable) continue;
        for (auto& s : series) {
            if (s.kind != SeriesKind::ImageStack) continue;
            if (unreadable)
                s.warnings.push_back({WarningKind::UnreadableFileSkipped, sk.reason});
            else if (s.series_uid.compare(0, sk.series_uid.size(), sk.series_uid) == 0)
                s.warnings.push_back({WarningKind::BadSlice, sk.reason});
        }
    }
    return series;
}

}  // namespace planecast::dicom
