// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/scene.cpp: strict scene JSON parsing and
// the slice plan (positions, instance numbers) of a phantom study.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <numeric>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/core/json_reader.hpp>
#include <planecast/phantom/scene.hpp>

namespace planecast::phantom {
namespace {

using nlohmann::json;

constexpr std::int64_t kMaxSlices = 20000;      // files per series
constexpr std::int64_t kMaxRowsColumns = 8192;  // DICOM allows 65535; beyond this is absurd

// A JSON object being read, with its key path for messages ("acquisition.padding").
using Node = core::JsonReader<json>;

// An array of distinct slice indices in [0, limit), sorted; empty when absent.
std::vector<int> indices(const Node& n, std::string_view key, std::int64_t limit) {
    if (!n.has(key)) return {};
    const json& v = n.raw(key);
    if (!v.is_array()) n.fail(n.label(key) + "must be an array of slice indices");
    std::set<std::int64_t> seen;
    std::vector<int> out;
    for (const json& e : v) {
        if (!e.is_number_integer() || e.get<std::int64_t>() < 0 || e.get<std::int64_t>() >= limit)
            n.fail(n.label(key) + "must hold slice indices in [0, " + std::to_string(limit) + ")");
        if (!seen.insert(e.get<std::int64_t>()).second)
            n.fail(n.label(key) + "lists slice " + std::to_string(e.get<std::int64_t>()) +
                   " twice");
        out.push_back(static_cast<int>(e.get<std::int64_t>()));
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::optional<TransferSyntax> parse_syntax(std::string_view s) {
    for (auto t :
         {TransferSyntax::ImplicitLittle, TransferSyntax::ExplicitLittle,
          TransferSyntax::ExplicitBig, TransferSyntax::Deflated, TransferSyntax::JpegLossless,
          TransferSyntax::JpegLsLossless, TransferSyntax::Rle})
        if (s == to_string(t)) return t;
    return std::nullopt;
}

// Geometry: extent, spacing, orientation (or tilt) and first position (default: centred).
void read_geometry(const Node& g, Scene& scene, double tilt_deg) {
    g.allow({"extent", "spacing", "orientation", "first_position"});
    if (!g.has("extent") || !g.has("spacing"))
        g.fail("\"geometry\" needs \"extent\" and \"spacing\"");
    const std::vector<double> extent = g.numbers("extent", 3);
    const std::vector<double> spacing = g.numbers("spacing", 3);
    core::Geometry& geo = scene.geometry;
    for (int a = 0; a < 3; ++a) {
        if (extent[a] != std::floor(extent[a]) || !(extent[a] >= 1.0))
            g.fail("\"geometry.extent\" must hold positive integers");
        // Clamp before converting so an absurd value reaches core::validate intact.
        geo.extent[a] = static_cast<std::int64_t>(std::min(extent[a], 1e15));
        if (!(spacing[a] > 0.0))
            g.fail("\"geometry.spacing\" must be positive, got " + std::to_string(spacing[a]));
        geo.spacing[a] = spacing[a];
    }
    // Axes: (row, column, stack). Tilt: the image plane turns about patient x (row), while
    // the IPPs advance along patient z, as Philips tilted data does (GantryDetectorTilt).
    core::Vec3 row{1, 0, 0}, col{0, 1, 0};
    if (g.has("orientation")) {
        if (tilt_deg != 0.0)
            g.fail("\"acquisition.tilt_deg\" and \"geometry.orientation\" are exclusive");
        const std::vector<double> o = g.numbers("orientation", 6);
        row = {o[0], o[1], o[2]};
        col = {o[3], o[4], o[5]};
        if (std::abs(norm(row) - 1.0) > 1e-6 || std::abs(norm(col) - 1.0) > 1e-6 ||
            std::abs(dot(row, col)) > 1e-6)
            g.fail("\"geometry.orientation\" must be two orthogonal unit vectors");
    }
    core::Vec3 stack = cross(row, col);
    if (tilt_deg != 0.0) {
        const double t = tilt_deg * std::numbers::pi / 180.0;
        col = {0.0, std::cos(t), std::sin(t)};
        stack = {0.0, 0.0, 1.0};
    }
    geo.direction = core::Mat3::from_columns(row, col, stack);
    // Absurd extents are refused here, before anything is allocated.
    core::validate(geo, g.what() + ": \"geometry\"");
    if (geo.extent[0] > kMaxRowsColumns || geo.extent[1] > kMaxRowsColumns)
        throw Error(Errc::LimitExceeded, g.what() + ": \"geometry.extent\": rows and columns " +
                                             "are limited to " + std::to_string(kMaxRowsColumns));
    if (geo.extent[2] > kMaxSlices)
        throw Error(Errc::LimitExceeded, g.what() +
                                             ": \"geometry.extent\": slices are limited to " +
                                             std::to_string(kMaxSlices));
    if (g.has("first_position")) {
        const std::vector<double> f = g.numbers("first_position", 3);
        geo.origin = {f[0], f[1], f[2]};
    }
}

}  // namespace

const char* to_string(TransferSyntax t) noexcept {
    switch (t) {
        case TransferSyntax::ImplicitLittle:
            return "implicit-le";
        case TransferSyntax::ExplicitLittle:
            return "explicit-le";
        case TransferSyntax::ExplicitBig:
            return "explicit-be";
        case TransferSyntax::Deflated:
            return "deflate";
        case TransferSyntax::JpegLossless:
            return "jpeg-lossless";
        case TransferSyntax::JpegLsLossless:
            return "jpeg-ls-lossless";
        case TransferSyntax::Rle:
            return "rle";
    }
    return "?";
}

namespace {

// The acquisition's effects after the geometry: slice offsets, missing and duplicate slices,
// file order, noise, thickness, partial volume, padding (`n` slices)
void read_acquisition(const Node& a, Acquisition& acq, std::int64_t n) {
    acq.slice_offsets_mm = a.numbers("slice_offsets_mm", 0);
    if (!acq.slice_offsets_mm.empty()) {
        if (static_cast<std::int64_t>(acq.slice_offsets_mm.size()) != n ||
            acq.slice_offsets_mm.front() != 0.0)
            a.fail("\"acquisition.slice_offsets_mm\" must hold one offset per slice, from 0");
        for (std::size_t k = 1; k < acq.slice_offsets_mm.size(); ++k)
            if (!(acq.slice_offsets_mm[k] > acq.slice_offsets_mm[k - 1]))
                a.fail("\"acquisition.slice_offsets_mm\" must increase strictly");
    }
    acq.missing_slices = indices(a, "missing_slices", n);
    acq.duplicate_slices = indices(a, "duplicate_slices", n);
    if (static_cast<std::int64_t>(acq.missing_slices.size()) >= n)
        a.fail("\"acquisition.missing_slices\" leaves no slice");
    const std::string order = a.string("file_order", "natural");
    if (order == "natural")
        acq.order = FileOrder::Natural;
    else if (order == "reversed")
        acq.order = FileOrder::Reversed;
    else if (order == "shuffled")
        acq.order = FileOrder::Shuffled;
    else
        a.fail("\"acquisition.file_order\" must be natural, reversed or shuffled");
    acq.noise_sd_hu = a.number("noise_sd_hu", 0.0);
    acq.slice_thickness_mm = a.number("slice_thickness_mm", 0.0);
    acq.partial_volume_points = static_cast<int>(a.integer("partial_volume_points", 0));
    if (acq.noise_sd_hu < 0.0 || acq.slice_thickness_mm < 0.0)
        a.fail("\"acquisition\" noise and thickness must not be negative");
    if (acq.partial_volume_points < 0 || acq.partial_volume_points > 8)
        a.fail("\"acquisition.partial_volume_points\" must lie in 0..8");
    if (a.has("padding")) {
        const Node p = a.child("padding");
        p.allow({"fov_mm", "value"});
        acq.padding_fov_mm = p.number("fov_mm", 0.0);
        acq.padding_value = p.number("value", acq.padding_value);
        if (!(acq.padding_fov_mm > 0.0)) p.fail("\"acquisition.padding.fov_mm\" must be > 0");
    }
}

// Dates are written as DA (YYYYMMDD, PS3.5 6.2): refuse what dciodvfy would (issue 18)
void check_date(const Node& node, const char* key, const std::string& v) {
    if (v.empty()) return;
    bool ok = v.size() == 8 && v.find_first_not_of("0123456789") == std::string::npos;
    if (ok) {
        const int y = std::stoi(v.substr(0, 4)), m = std::stoi(v.substr(4, 2)),
                  d = std::stoi(v.substr(6, 2));
        static const int days[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
        const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        ok = m >= 1 && m <= 12 && d >= 1 && d <= days[m - 1] && (m != 2 || d <= 28 || leap);
    }
    if (!ok)
        node.fail(std::string("\"") + key + "\" \"" + v +
                  "\" is not a valid date (YYYYMMDD, e.g. 20240131)");
}

// Identity: patient, study (dates checked), series number and description
void read_identity(const Node& root, Scene& scene) {
    const std::string upper = is_head(scene.anatomy) ? "HEAD" : "HEART";
    Identity& id = scene.identity;
    id.patient_name = "PHANTOM^" + upper;
    id.patient_id = "PC-" + upper;
    id.series_description = scene.name;
    if (root.has("patient")) {
        const Node p = root.child("patient");
        p.allow({"name", "id", "birth_date", "sex"});
        id.patient_name = p.string("name", id.patient_name);
        id.patient_id = p.string("id", id.patient_id);
        id.birth_date = p.string("birth_date", id.birth_date);
        id.sex = p.string("sex", id.sex);
    }
    if (root.has("study")) {
        const Node s = root.child("study");
        s.allow({"date", "time", "accession", "institution", "description", "id"});
        id.study_date = s.string("date", id.study_date);
        id.study_time = s.string("time", id.study_time);
        id.accession = s.string("accession", id.accession);
        id.institution = s.string("institution", id.institution);
        id.study_description = s.string("description", id.study_description);
        id.study_id = s.string("id", id.study_id);
    }
    if (root.has("patient")) check_date(root.child("patient"), "patient.birth_date", id.birth_date);
    if (root.has("study")) check_date(root.child("study"), "study.date", id.study_date);
    if (root.has("series")) {
        const Node s = root.child("series");
        s.allow({"number", "description"});
        id.series_number = static_cast<int>(s.integer("number", 1));
        id.series_description = s.string("description", id.series_description);
        if (id.series_number < 1 || id.series_number > 9000)
            s.fail("\"series.number\" must lie in 1..9000");
    }
}

// Storage: signedness, bits, rescale, transfer syntax, window
void read_storage(const Node& root, Storage& st, Anatomy anatomy) {
    if (is_head(anatomy)) st.window_width = 80.0;
    if (root.has("storage")) {
        const Node s = root.child("storage");
        s.allow({"signed", "bits_stored", "rescale_slope", "rescale_intercept", "transfer_syntax",
                 "window"});
        st.is_signed = s.boolean("signed", st.is_signed);
        st.bits_stored = static_cast<int>(s.integer("bits_stored", st.bits_stored));
        st.slope = s.number("rescale_slope", st.slope);
        st.intercept = s.number("rescale_intercept", st.intercept);
        const std::string ts = s.string("transfer_syntax", to_string(st.syntax));
        const auto syntax = parse_syntax(ts);
        if (!syntax) s.fail("\"storage.transfer_syntax\": unknown transfer syntax \"" + ts + "\"");
        st.syntax = *syntax;
        if (s.has("window")) {
            const std::vector<double> w = s.numbers("window", 2);
            st.window_center = w[0];
            st.window_width = w[1];
            if (!(st.window_width >= 1.0)) s.fail("\"storage.window\" width must be >= 1");
        }
        if (st.bits_stored != 12 && st.bits_stored != 16)
            s.fail("\"storage.bits_stored\" must be 12 or 16");
        if (!(st.slope > 0.0)) s.fail("\"storage.rescale_slope\" must be positive");
    }
}

// The padding value must be a stored value of the storage's type
void check_padding_value(const Node& root, const Acquisition& acq, const Storage& st) {
    if (!(acq.padding_fov_mm > 0.0)) return;
    const double lo = st.is_signed ? -std::ldexp(1.0, st.bits_stored - 1) : 0.0;
    const double hi = st.is_signed ? std::ldexp(1.0, st.bits_stored - 1) - 1.0
                                   : std::ldexp(1.0, st.bits_stored) - 1.0;
    if (acq.padding_value != std::floor(acq.padding_value) || acq.padding_value < lo ||
        acq.padding_value > hi)
        root.fail("\"acquisition.padding.value\" must be a stored value in [" +
                  std::to_string(std::int64_t(lo)) + ", " + std::to_string(std::int64_t(hi)) + "]");
}

// Default first position: the grid is centred on the LPS origin (phantom centre).
void centre_on_origin(Scene& scene) {
    const core::Geometry& geo = scene.geometry;
    const Acquisition& acq = scene.acquisition;
    const std::int64_t n = geo.extent[2];
    const double stack_len =
        acq.slice_offsets_mm.empty() ? geo.spacing[2] * double(n - 1) : acq.slice_offsets_mm.back();
    const core::Vec3 half =
        0.5 * (geo.direction.column(0) * (geo.spacing[0] * double(geo.extent[0] - 1)) +
               geo.direction.column(1) * (geo.spacing[1] * double(geo.extent[1] - 1)) +
               geo.direction.column(2) * stack_len);
    scene.geometry.origin = -half;
}

}  // namespace

Scene parse_scene(std::string_view json_text, const std::string& what, std::string name) {
    json j;
    try {
        j = json::parse(json_text);
    } catch (const json::exception& e) {
        throw Error(Errc::BadInput, what + ": not valid JSON: " + e.what());
    }
    Scene scene;
    scene.name = std::move(name);
    const Node root(j, "", what);
    root.allow({"description", "phantom", "seed", "geometry", "patient", "study", "series",
                "storage", "acquisition", "extras", "enhanced"});

    // Anatomy and seed
    const std::string phantom = root.string("phantom", "");
    const auto anatomy = parse_anatomy(phantom);
    if (!anatomy)
        root.fail(
            "\"phantom\" must be \"head\", \"heart\", \"head-ct\", \"chest-ct\" or \"chest-cta\"");
    scene.anatomy = *anatomy;
    const std::int64_t seed = root.integer("seed", 1);
    if (seed < 0) root.fail("\"seed\" must be a non-negative integer");
    scene.seed = static_cast<std::uint64_t>(seed);
    scene.enhanced = root.boolean("enhanced", false);

    // Acquisition effects (read first: the tilt shapes the geometry)
    Acquisition& acq = scene.acquisition;
    std::optional<Node> acq_node;
    if (root.has("acquisition")) {
        acq_node.emplace(root.child("acquisition"));
        acq_node->allow({"tilt_deg", "slice_offsets_mm", "missing_slices", "duplicate_slices",
                         "file_order", "noise_sd_hu", "slice_thickness_mm", "partial_volume_points",
                         "padding"});
        acq.tilt_deg = acq_node->number("tilt_deg", 0.0);
        if (!(std::abs(acq.tilt_deg) < 45.0))
            root.fail("\"acquisition.tilt_deg\" must lie in (-45, 45)");
    }
    if (!root.has("geometry")) root.fail("missing \"geometry\"");
    read_geometry(root.child("geometry"), scene, acq.tilt_deg);
    const core::Geometry& geo = scene.geometry;
    if (acq_node) read_acquisition(*acq_node, acq, geo.extent[2]);
    if (acq.slice_thickness_mm == 0.0) acq.slice_thickness_mm = geo.spacing[2];

    // Identity, storage, extras
    read_identity(root, scene);
    read_storage(root, scene.storage, scene.anatomy);
    check_padding_value(root, acq, scene.storage);
    if (root.has("extras")) {
        const Node e = root.child("extras");
        e.allow({"localizer", "second_series", "structured_report"});
        scene.extras.localizer = e.boolean("localizer", false);
        scene.extras.second_series = e.boolean("second_series", false);
        scene.extras.structured_report = e.boolean("structured_report", false);
    }

    if (!root.child("geometry").has("first_position")) centre_on_origin(scene);
    scene.canonical_json = scene.name + "\n" + j.dump();
    return scene;
}

Scene read_scene(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(Errc::InputMissing, file.string() + ": cannot read scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(Errc::InputMissing, file.string() + ": cannot read scene file");
    return parse_scene(text.str(), file.filename().string(), file.stem().string());
}

std::vector<Slice> plan_slices(const Scene& scene) {
    const core::Geometry& g = scene.geometry;
    const Acquisition& acq = scene.acquisition;
    const core::Vec3 stack = g.direction.column(2);
    std::vector<Slice> out;
    for (int k = 0; k < static_cast<int>(g.extent[2]); ++k) {
        if (std::binary_search(acq.missing_slices.begin(), acq.missing_slices.end(), k)) continue;
        const double offset = acq.slice_offsets_mm.empty()
                                  ? g.spacing[2] * k
                                  : acq.slice_offsets_mm[static_cast<std::size_t>(k)];
        const Slice s{g.origin + stack * offset, k, 0};
        out.push_back(s);
        if (std::binary_search(acq.duplicate_slices.begin(), acq.duplicate_slices.end(), k))
            out.push_back(s);
    }
    // Instance numbers: natural, reversed, or a seeded Fisher–Yates shuffle (SplitMix64).
    std::vector<int> numbers(out.size());
    std::iota(numbers.begin(), numbers.end(), 1);
    if (acq.order == FileOrder::Reversed) std::reverse(numbers.begin(), numbers.end());
    if (acq.order == FileOrder::Shuffled) {
        std::uint64_t state = scene.seed ^ 0x5eed5eed5eedULL;
        auto next = [&state] {
            std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            return z ^ (z >> 31);
        };
        for (std::size_t i = numbers.size(); i > 1; --i)
            std::swap(numbers[i - 1], numbers[next() % i]);
    }
    for (std::size_t i = 0; i < out.size(); ++i) out[i].instance = numbers[i];
    return out;
}

}  // namespace planecast::phantom
