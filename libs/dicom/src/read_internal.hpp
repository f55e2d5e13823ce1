// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/read_internal.hpp: the per-file header
// record shared by scan (grouping, geometry) and import (decoding). Not public API; DCMTK-free.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/dicom/series.hpp>

class DcmDataset;

namespace planecast::dicom::detail {

/// Geometry and rescale of one frame (classic files have one; enhanced files one per frame).
struct FrameHeader {
    std::optional<core::Vec3> position;                  ///< ImagePositionPatient
    std::optional<std::array<double, 6>> orientation;    ///< ImageOrientationPatient
    std::optional<std::array<double, 2>> pixel_spacing;  ///< row spacing, column spacing (mm)
    double slope = 1.0, intercept = 0.0;
    bool slope_invalid = false;                         ///< slope was 0 or non-finite
    std::string frame_type;                             ///< enhanced FrameType ("" otherwise)
    std::vector<double> window_centers, window_widths;  ///< this frame's own VOI windows
    std::optional<double> philips_scale_slope;          ///< (2005,100E) MRScaleSlope, > 0
    ImageKeys keys;  ///< what tells it from other images at its position (read_keys.cpp)
};

/// Why a readable file is not part of any series (not an error).
/// Colour and Document files are listed as ColourImages/Documents series, the others skipped.
enum class SkipKind { None, NonImage, Localizer, Colour, Document };

/// Everything scan and import need from one file, read without loading pixel data.
struct FileHeader {
    std::filesystem::path file;
    SeriesMetadata meta;  ///< this file's metadata (transfer_syntaxes has one UID)
    std::string series_uid, sop_class_uid, transfer_syntax_uid, transfer_syntax_name;
    std::string study_uid;       ///< StudyInstanceUID
    std::string sop_class_name;  ///< readable SOP class name ("Secondary Capture Image Storage")
    std::int64_t rows = 0, columns = 0, frames = 1;
    int samples_per_pixel = 1, bits_allocated = 16, bits_stored = 16, high_bit = 15;
    int pixel_representation = 0;
    bool enhanced = false;
    bool mosaic = false;    ///< ImageType contains MOSAIC
    int mosaic_images = 0;  ///< NumberOfImagesInMosaic (CSA or 0019,100A), 0 unknown
    std::optional<core::Vec3> csa_slice_normal;
    std::optional<double> spacing_between_slices, gantry_tilt_deg;
    std::optional<std::int64_t> pixel_padding;  ///< PixelPaddingValue as a stored value
    std::vector<FrameHeader> frame_headers;     ///< size() == frames
    SkipKind skip = SkipKind::None;
    std::string skip_reason;
    std::string text_problem;  ///< non-empty: some text could not be converted to UTF-8 (why)
};

/// An Error raised after the file's SeriesInstanceUID was read (so the series can say so).
class HeaderError : public Error {
public:
    HeaderError(Errc code, const std::string& message, std::string uid)
        : Error(code, message), series_uid(std::move(uid)) {}
    std::string series_uid;
};

/// Reads one file's header. Throws Error{BadDicom} (unreadable, not DICOM, missing Rows/
/// Columns, PixelData shorter than Rows × Columns × frames), Error{LimitExceeded} (absurd
/// dimensions), each naming the file. Non-image files return with `skip` set.
FileHeader read_file_header(const std::filesystem::path& file);

/// Fills every frame header's `keys` (time, dimension index, diffusion, echo, complex
/// component, GE epi_pepolar polarity); called after the frame geometry is read.
void read_image_keys(DcmDataset& ds, FileHeader& h);

/// Numbers and LPS positions in scan messages: `precision` significant digits; "(x, y, z)".
std::string fmt(double v, int precision = 4);
std::string fmt(const core::Vec3& v);

/// Groups the slices of one stack into time points when positions repeat (scan_time.cpp):
/// sorts, drops true duplicates (same position and key, warned) and fills time_points,
/// time_key, warnings and `unsupported` for shapes it refuses. `n` is the slice normal.
void assemble_time_points(SeriesInfo& s, const core::Vec3& n);

/// Decodes the requested frames of a file (any supported transfer syntax) and calls
/// `sink(frame, values, rows, columns)` with the frame's stored values, masked to BitsStored
/// and sign-extended (layout read from the file itself). Returns how many stored words had
/// bits set outside BitsStored/HighBit (junk, masked off). Throws Error{BadDicom|Unsupported}
/// naming the file.
using FrameSink =
    std::function<void(std::int32_t, const std::int32_t*, std::int64_t, std::int64_t)>;
std::int64_t decode_frames(const std::filesystem::path& file,
                           const std::vector<std::int32_t>& frames, const FrameSink& sink);

/// JPEG 2000 codestream (J2K or JP2) → int32 samples; throws Error{BadDicom} naming `what`.
std::vector<std::int32_t> decode_j2k(const std::uint8_t* data, std::size_t size, std::int64_t rows,
                                     std::int64_t columns, const std::string& what);

/// Silences DCMTK's own stderr logging (once); problems are reported per file instead.
void quiet_dcmtk_log();

/// Registers DCMTK's JPEG, JPEG-LS and RLE decoders once (thread-safe).
void register_read_codecs();

/// Builds the series (grouping, splitting, sorting, checks) from parsed headers.
std::vector<SeriesInfo> assemble_series(std::vector<FileHeader> headers, ScanReport& report);

}  // namespace planecast::dicom::detail
