// SPDX-License-Identifier: Apache-2.0 — planecast/phantom/scene.hpp: a phantom study scene (the
// JSON format of data-synthetic/scenes, docs/phantom.md) and the slices it asks for.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/volume.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

enum class TransferSyntax {
    ImplicitLittle,  ///< "implicit-le"
    ExplicitLittle,  ///< "explicit-le" (default)
    ExplicitBig,     ///< "explicit-be" (retired, still read by every toolkit)
    Deflated,        ///< "deflate"
    JpegLossless,    ///< "jpeg-lossless": process 14, selection value 1
    JpegLsLossless,  ///< "jpeg-ls-lossless"
    Rle,             ///< "rle"
};
const char* to_string(TransferSyntax t) noexcept;

enum class FileOrder { Natural, Reversed, Shuffled };  ///< instance numbers vs. position

/// Identity and dates; all come from the scene, never from the clock (PHI canaries go here).
struct Identity {
    std::string patient_name, patient_id, birth_date = "19700101", sex = "O";
    std::string study_date = "20240101", study_time = "120000", accession = "PC000001";
    std::string institution = "planecast synthetic", study_description, study_id = "1";
    std::string series_description;
    int series_number = 1;
};

/// How values are stored: stored = round((HU − intercept) / slope), clamped to BitsStored.
struct Storage {
    bool is_signed = true;
    int bits_stored = 16;  ///< 12 or 16 (BitsAllocated is always 16)
    double slope = 1.0, intercept = 0.0;
    TransferSyntax syntax = TransferSyntax::ExplicitLittle;
    double window_center = 40.0, window_width = 400.0;  ///< HU
};

/// The acquisition effects a scene asks for; everything absent is simply not simulated.
struct Acquisition {
    double tilt_deg = 0.0;  ///< gantry tilt about patient x; IPPs still advance along z
    std::vector<double> slice_offsets_mm;  ///< irregular: offsets of each slice from the first
    std::vector<int> missing_slices;       ///< grid slices not written
    std::vector<int> duplicate_slices;     ///< grid slices written twice (same position)
    FileOrder order = FileOrder::Natural;
    double noise_sd_hu = 0.0;         ///< seeded Gaussian noise added in HU
    double slice_thickness_mm = 0.0;  ///< SliceThickness; 0 = the slice spacing
    int partial_volume_points = 0;    ///< >0: average over the thickness with N GL points
    double padding_fov_mm = 0.0;      ///< >0: PixelPaddingValue outside this circular FOV
    double padding_value = -2000.0;   ///< stored value (not HU) written as padding
};

/// Other objects written into the same folder.
struct Extras {
    bool localizer = false;          ///< a coronal ORIGINAL\PRIMARY\LOCALIZER image
    bool second_series = false;      ///< a thick-slice second series, every other slice
    bool structured_report = false;  ///< a Basic Text SR
};

struct Scene {
    std::string name;  ///< the scene file's stem, e.g. "head-small"
    Anatomy anatomy = Anatomy::Head;
    /// The declared grid: columns of direction are (row cosine, column cosine, stack axis);
    /// a tilted scene's stack axis is patient z, so the grid is sheared.
    core::Geometry geometry;
    Identity identity;
    Storage storage;
    Acquisition acquisition;
    Extras extras;
    bool enhanced = false;  ///< one Enhanced CT multi-frame file instead of one per slice
    std::uint64_t seed = 1;
    std::string canonical_json;  ///< normalised scene text: what UIDs are derived from
};

/// Parses a scene; strict: an unknown key is an error naming its path ("acquisition.tilts").
/// Throws Error{BadInput} (or LimitExceeded for absurd extents), messages start with `what`.
Scene parse_scene(std::string_view json_text, const std::string& what, std::string name);
/// Reads and parses a scene file; Error{InputMissing} when it cannot be read.
Scene read_scene(const std::filesystem::path& file);

/// One image the scene writes, in file order.
struct Slice {
    core::Vec3 position;  ///< ImagePositionPatient, LPS mm
    int grid_index = 0;   ///< k in the declared grid
    int instance = 1;     ///< InstanceNumber (1-based); file names follow it
};

/// The slices of the main series: positions, grid indices and instance numbers, with missing,
/// duplicate, irregular, reversed and shuffled (seeded) applied. Ordered by position.
std::vector<Slice> plan_slices(const Scene& scene);

}  // namespace planecast::phantom
