// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/series.hpp: scan a folder of DICOM files
// into series, and import one series as an oriented stack with its true geometry (SPEC §2, §3).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <planecast/core/error.hpp>
#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::dicom {

/// What is odd about a series or a file. Warnings are data carried with the series, never
/// crashes; the numbers in Warning say how odd (units per kind below).
enum class WarningKind {
    GantryTilt,         ///< value = tilt angle in degrees between slice offset and normal
    IrregularSpacing,   ///< a step deviates > 1 % from the median; value = step mm, position
    MissingSlice,       ///< a gap of ≈ n median steps; value = gap mm, count = slices missing
    DuplicatePosition,  ///< two slices at one position; position = where (the later is dropped)
    LocalizerSkipped,   ///< a localizer/scout (ImageType or inconsistent orientation) left out
    NonImageSkipped,    ///< SR, RT, presentation state, DICOMDIR or no PixelData left out
    MixedAcquisition,   ///< one SeriesInstanceUID split by orientation/size/spacing/frame type
    BadSlice,           ///< a file of the series could not be used; message names it
    InvalidRescale,     ///< RescaleSlope 0 or non-finite; slope 1 used
    NoGeometry,         ///< no IPP/IOP/PixelSpacing: unit spacing, identity orientation used
    PixelPadding,       ///< PixelPaddingValue present; padded voxels mapped to value (HU)
    Mosaic,             ///< Siemens mosaic de-mosaiced (count = tiles) or not supported
    SingleSlice,        ///< one slice: slice spacing from SliceThickness (or 1 mm)
    JunkHighBits,       ///< bits set outside BitsStored were masked off; count = samples
    OffAxisSlice,       ///< a slice > 0.1 pixel off the stack's line; value = mm; not importable
    TextNotConverted,   ///< text not convertible to UTF-8 per SpecificCharacterSet: U+FFFD shown
    UnreadableFileSkipped,  ///< a file of the folder naming no series was unreadable; names it
    TimePoints,             ///< 4-D: count = time points, message = key and times (issue 31)
    TimePointShort,         ///< a time point lacks a slice the others have; not importable
    TimePointPositions,     ///< time points at different positions; not importable
    UnevenTiming,           ///< intervals between time points differ > 5 %; value = interval s
    PhaseEncodingReversed,  ///< GE epi_pepolar reversed volumes: rows flipped (as dcm2niix)
};
const char* to_string(WarningKind k) noexcept;

/// One structured warning. `value`, `count` and `position` are set where the kind says so.
struct Warning {
    Warning(WarningKind k, std::string msg, double v = 0.0, std::int64_t n = 0,
            std::optional<core::Vec3> where = std::nullopt)
        : kind(k), message(std::move(msg)), value(v), count(n), position(where) {}
    WarningKind kind;
    std::string message;                 ///< one line, no PHI
    double value = 0.0;                  ///< degrees, mm or HU depending on kind
    std::int64_t count = 0;              ///< slices missing, tiles, files
    std::optional<core::Vec3> position;  ///< LPS mm where it happens (gap start, duplicate)
};

/// A file the scan did not use, and why (one line naming the file).
struct SkippedFile {
    SkippedFile(std::filesystem::path f, std::string why, Errc c = Errc::BadDicom,
                std::string uid = {})
        : file(std::move(f)), reason(std::move(why)), code(c), series_uid(std::move(uid)) {}
    std::filesystem::path file;
    std::string reason;
    Errc code = Errc::BadDicom;  ///< the error an import of this file alone would raise
    std::string series_uid;      ///< when known: the series it belonged to (gets a BadSlice)
};

/// Files skipped and study-level notes (localizers, non-image objects).
struct ScanReport {
    std::vector<SkippedFile> skipped;
    std::vector<Warning> notes;
    std::int64_t files_seen = 0;
};

/// De-identified acquisition metadata (no patient name/ID/birth date/accession/institution/
/// dates). Strings are empty and numbers nullopt when the file does not carry them.
struct SeriesMetadata {
    std::string modality, description, manufacturer, model, convolution_kernel, body_part;
    std::string sop_class_uid, image_type, frame_type, photometric;
    std::optional<double> kvp, slice_thickness_mm;
    std::optional<int> series_number;
    std::vector<double> window_centers, window_widths;
    double rescale_slope = 1.0, rescale_intercept = 0.0;  ///< first slice's (per-frame may vary)
    std::vector<std::string> transfer_syntaxes;           ///< UIDs seen in the series
    int bits_allocated = 16, bits_stored = 16, pixel_representation = 0;
    std::optional<double> pixel_padding_value;
    /// PixelPaddingRangeLimit: with it, every stored value between it and PixelPaddingValue
    /// (inclusive) is padding (PS3.3 C.7.5.1.1.2).
    std::optional<double> pixel_padding_range_limit;
    /// CT dose and exposure attributes of the series' first file (issue 30, docs/report.md
    /// "Dose"): nullopt / empty when the file does not carry them, never estimated.
    std::optional<double> ctdivol_mgy;       ///< CTDIvol (0018,9345), mGy
    std::string ctdi_phantom_code;           ///< CTDIPhantomTypeCodeSequence (0018,9346) value
    std::string ctdi_phantom;                ///< its code meaning
    std::optional<double> exposure_mas;      ///< Exposure (0018,1152) or ExposureInuAs / 1000
    std::optional<double> tube_current_ma;   ///< XRayTubeCurrent (0018,1151), mA
    std::optional<double> exposure_time_ms;  ///< ExposureTime (0018,1150), ms
    std::string exposure_modulation;         ///< ExposureModulationType (0018,9323)
    std::string contrast_agent;              ///< ContrastBolusAgent (0018,0010)
    std::string irradiation_event_uid;       ///< IrradiationEventUID (0008,3010)
    std::optional<double> reconstruction_diameter_mm;  ///< ReconstructionDiameter (0018,1100)
    std::optional<double> table_height_mm;             ///< TableHeight (0018,1130)
};

/// What tells images at one position apart (issue 31; docs/dicom.md "Time points"): the
/// temporal tags in the documented order, the Enhanced dimension index, diffusion, echo and
/// complex component. Unset = the image does not carry it.
struct ImageKeys {
    std::optional<double> temporal_position_index;       ///< (0020,9128), also Frame Content
    std::optional<double> temporal_position_identifier;  ///< (0020,0100)
    std::optional<double> trigger_time_ms;        ///< (0018,1060) / NominalCardiacTriggerDelayTime
    std::optional<double> cardiac_phase_percent;  ///< NominalPercentageOfCardiacPhase (0020,9241)
    std::optional<double> cardiac_phase_number;   ///< Philips (2001,1008) Phase Number
    std::optional<double> acquisition_time_s;     ///< (0008,0032) / FrameAcquisitionDateTime, s
    std::optional<double> content_time_s;         ///< (0008,0033), seconds of the day
    std::vector<std::int64_t> dimension_index;    ///< Enhanced: non-spatial DimensionIndexValues
    std::optional<double> b_value;                ///< DiffusionBValue (0018,9087)
    std::optional<core::Vec3> gradient;           ///< DiffusionGradientOrientation (0018,9089)
    std::optional<double> echo;  ///< EchoNumbers (0018,0086) or EffectiveEchoTime (enhanced)
    std::string complex;         ///< "", "MAGNITUDE", "PHASE", "REAL", "IMAGINARY"
    std::optional<std::int64_t> instance_number;
    bool ge_pepolar_reversed = false;  ///< GE epi_pepolar volume acquired with reversed polarity
};

/// One 2-D image of a series: a frame of a file, or a tile of a Siemens mosaic.
struct SliceRef {
    std::filesystem::path file;
    std::int32_t frame = 0;               ///< 0-based frame number within the file
    std::int32_t tile = -1;               ///< mosaic tile index, -1 when not a mosaic
    core::Vec3 position;                  ///< LPS mm of its first pixel
    double slope = 1.0, intercept = 0.0;  ///< rescale to HU / real-world value
    /// This image's own WindowCenter/WindowWidth values (its file's, or its frame's Frame VOI
    /// LUT); slices of one series may differ (a viewer shows each with its own).
    std::vector<double> window_centers, window_widths;
    /// Philips MR private MRScaleSlope (2005,100E) when present (> 0): the precise-float scale
    /// ImportOptions::philips_scaling Float applies.
    std::optional<double> philips_scale_slope;
    ImageKeys keys;          ///< temporal and other repeated-position keys
    bool flip_rows = false;  ///< decode with the rows reversed (GE epi_pepolar reversed)
};

/// One volume of a 4-D series (issue 31): its slices (sorted as SeriesInfo::slices) and when.
struct TimePoint {
    std::vector<SliceRef> slices;
    std::optional<double> time_s;         ///< from the first time point (acquisition time ...)
    std::optional<double> phase_percent;  ///< % of the R-R interval (cardiac)
    std::optional<double> b_value;        ///< diffusion volumes
    std::optional<core::Vec3> gradient;
    std::string label;  ///< the key's value, e.g. "TemporalPositionIdentifier 3"
};

/// What a series entry of scan() holds. Only ImageStack entries can become a volume; the
/// others are listed so that a folder's whole study shows (e.g. planecast-report's Secondary
/// Capture renders and Encapsulated PDF), always with `unsupported` set and `slices` empty.
enum class SeriesKind {
    ImageStack,    ///< scalar (grey-scale) images: importable unless `unsupported` says why not
    ColourImages,  ///< SamplesPerPixel > 1 (RGB Secondary Capture, dose pages): never a volume
    Documents,     ///< Encapsulated Document objects (PDF, CDA, STL ...): not images at all
};
const char* to_string(SeriesKind k) noexcept;

/// A series as found by scan(): slices sorted along the slice normal, geometry from positions.
struct SeriesInfo {
    int index = 0;           ///< 0-based position in scan()'s result
    std::string series_uid;  ///< SeriesInstanceUID, plus "#n" when split
    std::string study_uid;   ///< StudyInstanceUID of the first file ("" when absent)
    SeriesKind kind = SeriesKind::ImageStack;
    std::string sop_class_name;  ///< e.g. "Secondary Capture Image Storage" (or the UID)
    /// ColourImages/Documents only: the files listed (their `slices` stay empty).
    std::vector<std::filesystem::path> instance_files;
    std::int64_t rows = 0, columns = 0;
    std::vector<SliceRef> slices;  ///< sorted by position on the slice normal
    core::Geometry geometry;       ///< i = along a row, j = down the columns, k = slice offset
    std::string orientation;       ///< "axial", "coronal", "sagittal" or "oblique"
    std::int64_t files = 0;        ///< distinct files contributing
    SeriesMetadata meta;
    std::vector<Warning> warnings;
    std::string unsupported;  ///< non-empty: import refuses (Errc::Unsupported) with this
    /// 4-D series (issue 31): empty for one volume; else >= 2 time points in time order, and
    /// `slices` is time point 0's. `time_key` names the tag that tells them apart.
    std::vector<TimePoint> time_points;
    std::string time_key;

    /// True when import_series() may be tried (an image stack with no known refusal).
    bool importable() const noexcept {
        return kind == SeriesKind::ImageStack && unsupported.empty();
    }
};

/// Options for scan(); 0 threads = core::default_thread_count().
struct ScanOptions {
    int threads = 0;
};

/// Walks `dir` (recursively; a single file is accepted too), groups files by SeriesInstanceUID,
/// splits by orientation/size/spacing/frame type, skips localizers and non-image objects with a
/// note, sorts and checks each series. Unreadable/bad files go to `report.skipped`. Colour
/// images and encapsulated documents become ColourImages/Documents entries (not importable),
/// placed after every ImageStack entry so that image-stack indices do not depend on them.
/// Throws Error{InputMissing} when `dir` does not exist or cannot be listed.
std::vector<SeriesInfo> scan(const std::filesystem::path& dir, ScanReport& report,
                             const ScanOptions& options = {});

/// The series a command-line tool works on: `which` is a scan index or a SeriesInstanceUID;
/// empty, the folder must hold exactly one image stack (colour images and documents are not
/// counted). Throws Error{Usage} (several stacks and no choice, no such series) or, for a
/// folder of bad files only, the first file's own error. `dir` names the folder in messages.
const SeriesInfo& select_series(const std::vector<SeriesInfo>& all, const ScanReport& report,
                                const std::string& dir, const std::string& which);

/// A decoded series: HU (CT) or real-world values (MR) as int16 where they fit, float32
/// otherwise, with the series' geometry, metadata and warnings (including decode warnings).
struct ImportedSeries {
    core::Volume volume;
    SeriesMetadata meta;
    std::vector<Warning> warnings;
    std::string series_uid;
    std::string orientation;
    /// LPS mm of every slice's voxel (0,0) in k order (ImagePositionPatient): the true positions
    /// of an unevenly spaced stack, for volume::stack_from_positions() and the sidecar.
    std::vector<core::Vec3> slice_positions;
    /// Every slice's own file windows in k order (SliceRef::window_centers / window_widths).
    std::vector<std::vector<double>> slice_window_centers, slice_window_widths;
    /// The Philips scaling applied: "display" or "float"; empty when the series has no Philips
    /// private scale (then the public rescale is the only one).
    std::string philips_scaling;
    /// 4-D import (ImportOptions::time_point kAllTimePoints of a 4-D series): `volume` holds
    /// `time_points.size()` volumes of `time_geometry` one after another (time slowest), its own
    /// geometry's extent[2] being slices × time points. Empty otherwise; `time_point` is the one
    /// imported (-1 = all) and `time_points` describe every volume in `volume` (or the chosen one).
    std::vector<TimePoint> time_points;  ///< slices left empty (positions above)
    core::Geometry time_geometry;
    int time_point = 0;
    std::string time_key;
};

/// Philips MR values: Display = the public rescale (RescaleSlope/Intercept, what the scanner
/// displays; the default), Float = Philips' precise floating-point value (stored · RS + RI) /
/// (RS · SS) with SS the private MRScaleSlope (2005,100E), as dcm2niix writes by default.
enum class PhilipsScaling { Display, Float };
const char* to_string(PhilipsScaling s) noexcept;

struct ImportOptions {
    int threads = 0;              ///< 0 = default
    double padding_hu = -1024.0;  ///< value for PixelPaddingValue voxels
    PhilipsScaling philips_scaling = PhilipsScaling::Display;
    /// 4-D series: the time point imported (0-based), or kAllTimePoints; ignored for 3-D.
    int time_point = 0;
};
inline constexpr int kAllTimePoints = -1;

/// Time point `t` (0-based) of a 4-D import (every time point in `volume`) copied out as one
/// 3-D volume with time_geometry; a 3-D import (t must be 0) is copied as it is. Throws
/// Error{Usage} naming the series for a t out of range.
core::Volume time_point_volume(const ImportedSeries& imported, int t);

/// `--time-point` text: "all", an index "N" (0-based), or a cardiac phase "75%" (the time point
/// nearest that % R-R). Throws Error{Usage} naming the value when it names none of `series`.
int parse_time_point(const std::string& text, const SeriesInfo& series);

/// Decodes every slice of `series` in parallel. Throws Error{BadDicom} naming the file for
/// corrupt/short pixel data, Error{Unsupported} naming the transfer syntax (or the file and
/// reason of a series that is not importable()), Error{LimitExceeded} before allocating an
/// absurd extent.
ImportedSeries import_series(const SeriesInfo& series, const ImportOptions& options = {});

/// Orientation label of a slice normal: axial/coronal/sagittal when within 10° of an axis.
std::string orientation_label(const core::Vec3& row_cosine, const core::Vec3& column_cosine);

}  // namespace planecast::dicom
