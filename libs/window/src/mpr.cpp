// SPDX-License-Identifier: Apache-2.0 — libs/window/src/mpr.cpp: planes through a gridded volume
// (on-grid cuts for patient-axis views, trilinear sampling otherwise), windowing and montages.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include <planecast/core/error.hpp>
#include <planecast/window/mpr.hpp>

namespace planecast::window {
namespace {

using core::Vec3;

// Largest image a view may produce (pixels), refused before allocating.
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 26;
constexpr double kEps = 1e-6;

// Reference axes of the three patient-axis views (docs/window.md, radiological convention)
struct Frame {
    Vec3 n, u, v;
};
constexpr Frame kAxial{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
constexpr Frame kCoronal{{0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
constexpr Frame kSagittal{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};

const Frame& frame_of(ViewKind k) noexcept {
    switch (k) {
        case ViewKind::Coronal:
            return kCoronal;
        case ViewKind::Sagittal:
            return kSagittal;
        default:
            return kAxial;
    }
}

const char* kind_name(ViewKind k) noexcept {
    switch (k) {
        case ViewKind::Axial:
            return "axial";
        case ViewKind::Coronal:
            return "coronal";
        case ViewKind::Sagittal:
            return "sagittal";
        case ViewKind::Oblique:
            return "oblique";
        case ViewKind::Acquired:
            return "acquired";
    }
    return "axial";
}

// The patient axis (0 = x, 1 = y, 2 = z) a unit reference vector points along.
int patient_axis(Vec3 a) noexcept {
    return std::abs(a.x) > 0.5 ? 0 : (std::abs(a.y) > 0.5 ? 1 : 2);
}

double parse_double(std::string_view s, const std::string& what) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
        throw Error(Errc::Usage, what + ": \"" + std::string(s) + "\" is not a number");
    return v;
}

// Voxel reads for either voxel type, as float.
struct Voxels {
    const std::int16_t* i16 = nullptr;
    const float* f32 = nullptr;
    std::int64_t ex = 1, exy = 1;

    explicit Voxels(const core::Volume& vol) {
        const auto& e = vol.geometry().extent;
        ex = e[0];
        exy = e[0] * e[1];
        if (vol.type() == core::VoxelType::Int16)
            i16 = vol.int16().data();
        else
            f32 = vol.float32().data();
    }
    float at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
        const std::int64_t idx = k * exy + j * ex + i;
        return i16 != nullptr ? static_cast<float>(i16[idx]) : f32[idx];
    }
};

// One axis of a separable linear resampling: sample positions → (i0, i1, f).
struct Tap {
    std::int64_t i0, i1;
    float f;
};
Tap tap(double x, std::int64_t extent) noexcept {
    x = std::clamp(x, 0.0, static_cast<double>(extent - 1));
    const auto i0 = static_cast<std::int64_t>(std::floor(x));
    const std::int64_t i1 = std::min(i0 + 1, extent - 1);
    return {i0, i1, static_cast<float>(x - static_cast<double>(i0))};
}

}  // namespace

// ---- Parsing -------------------------------------------------------------------------------

View parse_view(std::string_view text) {
    if (text == "axial") return {ViewKind::Axial, kAxial.n};
    if (text == "coronal") return {ViewKind::Coronal, kCoronal.n};
    if (text == "sagittal") return {ViewKind::Sagittal, kSagittal.n};
    if (text == "acquired") return {ViewKind::Acquired, kAxial.n};
    constexpr std::string_view kOblique = "oblique:";
    if (text.substr(0, kOblique.size()) == kOblique) {
        std::string_view rest = text.substr(kOblique.size());
        std::array<double, 3> n{};
        for (int i = 0; i < 3; ++i) {
            const std::size_t comma = rest.find(',');
            if ((i < 2) != (comma != std::string_view::npos))
                throw Error(Errc::Usage, "--view " + std::string(text) +
                                             ": expected oblique:NX,NY,NZ (three numbers)");
            n[static_cast<std::size_t>(i)] =
                parse_double(rest.substr(0, comma), "--view " + std::string(text));
            rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
        }
        const Vec3 normal{n[0], n[1], n[2]};
        if (!(core::norm(normal) > 0.0))
            throw Error(Errc::Usage, "--view " + std::string(text) + ": the normal is zero");
        return {ViewKind::Oblique, normal};
    }
    throw Error(Errc::Usage, "--view " + std::string(text) +
                                 ": expected axial, coronal, sagittal, oblique:NX,NY,NZ or "
                                 "acquired");
}

std::string to_string(const View& v) {
    if (v.kind != ViewKind::Oblique) return kind_name(v.kind);
    return "oblique:" + std::to_string(v.normal.x) + "," + std::to_string(v.normal.y) + "," +
           std::to_string(v.normal.z);
}

SliceSelect parse_slice(std::string_view text) {
    if (text == "mid") return {SliceSelect::Mode::Mid, 0.0};
    std::string_view s = text;
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    if (s.size() > 2 && s.substr(s.size() - 2) == "mm")
        return {SliceSelect::Mode::Mm, parse_double(s.substr(0, s.size() - 2), "--slice")};
    std::int64_t index = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), index);
    if (ec != std::errc() || ptr != s.data() + s.size())
        throw Error(Errc::Usage, "--slice " + std::string(text) +
                                     ": expected mid, an index (e.g. 12) or millimetres (-35mm)");
    return {SliceSelect::Mode::Index, static_cast<double>(index)};
}

// ---- Mpr ------------------------------------------------------------------------------------

namespace {

// The plane's unit LPS axes and, on the grid, which index axis each view axis is
struct PlaneAxes {
    Vec3 normal, u, v;  // normal, image right, image down
    bool on_grid = false;
    int axis_u = 0, axis_v = 1, axis_n = 2;
    bool flip_u = false, flip_v = false;
};

// In-plane axes: those of the view, or of the closest patient-axis view for oblique (`f`
// becomes that view's frame)
PlaneAxes view_axes(const View& view, Frame& f) {
    PlaneAxes axes;
    if (view.kind == ViewKind::Oblique) {
        const Vec3 n = core::normalized(view.normal);
        const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
        f = az >= ay && az >= ax ? kAxial : (ay >= ax ? kCoronal : kSagittal);
        axes.u = core::normalized(f.u - core::dot(f.u, n) * n);
        const Vec3 v = f.v - core::dot(f.v, n) * n - core::dot(f.v, axes.u) * axes.u;
        axes.v = core::normalized(v);
        axes.normal = n;
    } else {
        axes.normal = f.n;
        axes.u = f.u;
        axes.v = f.v;
    }
    return axes;
}

// The stored slices as stored: index axes 0, 1 along image right/down, unflipped, planes along
// index axis 2 positioned along the slice normal (column 0 × column 1)
PlaneAxes acquired_axes(const core::Geometry& g) {
    PlaneAxes axes;
    axes.u = core::normalized(g.direction.column(0));
    axes.v = core::normalized(g.direction.column(1));
    const Vec3 n = core::cross(axes.u, axes.v);
    axes.normal =
        core::norm(n) > 0.0 ? core::normalized(n) : core::normalized(g.direction.column(2));
    axes.on_grid = true;
    return axes;
}

// On the grid when each view axis is one index axis (a signed permutation direction)
void permutation_axes(const core::Geometry& g, const Frame& f, PlaneAxes& axes) {
    std::array<int, 3> axis_of{-1, -1, -1};  // patient axis → index axis
    std::array<double, 3> sign_of{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        const Vec3 col = g.direction.column(a);
        for (int p = 0; p < 3; ++p)
            if (std::abs(std::abs(col[p]) - 1.0) < kEps) {
                axis_of[static_cast<std::size_t>(p)] = a;
                sign_of[static_cast<std::size_t>(p)] = col[p] > 0 ? 1.0 : -1.0;
            }
    }
    axes.on_grid = axis_of[0] >= 0 && axis_of[1] >= 0 && axis_of[2] >= 0;
    if (axes.on_grid) {
        const auto pu = static_cast<std::size_t>(patient_axis(f.u));
        const auto pv = static_cast<std::size_t>(patient_axis(f.v));
        const auto pn = static_cast<std::size_t>(patient_axis(f.n));
        axes.axis_u = axis_of[pu];
        axes.axis_v = axis_of[pv];
        axes.axis_n = axis_of[pn];
        axes.flip_u = sign_of[pu] * f.u[static_cast<int>(pu)] < 0;
        axes.flip_v = sign_of[pv] * f.v[static_cast<int>(pv)] < 0;
    }
}

// The planes and pixels of a view: plane count and spacing, pixel size, image size, origins
struct PlaneLayout {
    double pixel_mm = 1.0, width_d = 1.0, height_d = 1.0;
    std::int64_t count = 1;
    double step_n = 1.0, n0 = 0.0, u0 = 0.0, v0 = 0.0;
};

// On the grid: the grid's own planes, pixels of the finer in-plane spacing
// (stored: the acquired view, every stored pixel once, not squared)
PlaneLayout grid_layout(const core::Geometry& g, const PlaneAxes& axes, bool stored) {
    PlaneLayout l;
    const double su = g.spacing[axes.axis_u], sv = g.spacing[axes.axis_v];
    l.pixel_mm = stored ? su : std::min(su, sv);
    const auto span = [&](int axis, double s) {
        const double len = static_cast<double>(g.extent[static_cast<std::size_t>(axis)] - 1);
        return s == l.pixel_mm ? len : std::floor(len * s / l.pixel_mm + kEps);
    };
    l.width_d = stored ? static_cast<double>(g.extent[0]) : span(axes.axis_u, su) + 1;
    l.height_d = stored ? static_cast<double>(g.extent[1]) : span(axes.axis_v, sv) + 1;
    l.count = g.extent[static_cast<std::size_t>(axes.axis_n)];
    // n·p of plane k = n·origin + k·spacing·(n·direction column)
    l.step_n = g.spacing[axes.axis_n] * core::dot(axes.normal, g.direction.column(axes.axis_n));
    l.n0 = core::dot(axes.normal, g.origin);
    return l;
}

// Otherwise planes spaced by the finest spacing, centred on the volume
PlaneLayout bounding_layout(const core::Geometry& g, const PlaneAxes& axes) {
    PlaneLayout l;
    l.pixel_mm = std::min({g.spacing.x, g.spacing.y, g.spacing.z});
    const core::Affine to_p = g.index_to_patient();
    double lo[3] = {std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (int c = 0; c < 8; ++c) {
        const Vec3 idx{(c & 1) ? static_cast<double>(g.extent[0] - 1) : 0.0,
                       (c & 2) ? static_cast<double>(g.extent[1] - 1) : 0.0,
                       (c & 4) ? static_cast<double>(g.extent[2] - 1) : 0.0};
        const Vec3 p = to_p.apply(idx);
        const double d[3] = {core::dot(p, axes.normal), core::dot(p, axes.u), core::dot(p, axes.v)};
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], d[a]);
            hi[a] = std::max(hi[a], d[a]);
        }
    }
    const auto count = [&](int a) { return std::floor((hi[a] - lo[a]) / l.pixel_mm + kEps); };
    l.count = static_cast<std::int64_t>(count(0)) + 1;
    l.width_d = count(1) + 1;
    l.height_d = count(2) + 1;
    l.step_n = l.pixel_mm;
    l.n0 = (lo[0] + hi[0]) / 2 - static_cast<double>(l.count - 1) / 2 * l.pixel_mm;
    l.u0 = (lo[1] + hi[1]) / 2 - (l.width_d - 1) / 2 * l.pixel_mm;
    l.v0 = (lo[2] + hi[2]) / 2 - (l.height_d - 1) / 2 * l.pixel_mm;
    return l;
}

}  // namespace

Mpr::Mpr(const core::Volume& volume, const View& view, const std::string& what,
         const std::vector<core::Vec3>& positions)
    : m_volume(&volume), m_what(what) {
    const core::Geometry& g = volume.geometry();
    core::validate(g, what);
    // A sheared stack (gantry tilt) is cut in physical space by the patient-axis views; the
    // acquired view shows its stored slices
    const bool sheared = !g.is_orthonormal(1e-4);
    m_stored = view.kind == ViewKind::Acquired;
    Frame f = frame_of(view.kind);
    PlaneAxes a = m_stored ? acquired_axes(g) : view_axes(view, f);
    if (!m_stored && view.kind != ViewKind::Oblique && !sheared) permutation_axes(g, f, a);
    const PlaneLayout l = a.on_grid ? grid_layout(g, a, m_stored) : bounding_layout(g, a);
    m_normal = a.normal;
    m_u = a.u;
    m_v = a.v;
    m_on_grid = a.on_grid;
    m_axis_u = a.axis_u;
    m_axis_v = a.axis_v;
    m_axis_n = a.axis_n;
    m_flip_u = a.flip_u;
    m_flip_v = a.flip_v;
    m_pixel_mm = l.pixel_mm;
    m_width_d = l.width_d;
    m_height_d = l.height_d;
    m_count = l.count;
    m_step_n = l.step_n;
    m_n0 = l.n0;
    m_u0 = l.u0;
    m_v0 = l.v0;
    if (m_width_d * m_height_d > static_cast<double>(kMaxPixels))
        throw Error(Errc::LimitExceeded, what + ": a " + to_string(view) + " plane would be " +
                                             std::to_string(m_width_d) + " x " +
                                             std::to_string(m_height_d) + " pixels");
    m_width = static_cast<int>(m_width_d);
    m_height = static_cast<int>(m_height_d);
    m_view_name = to_string(view);
    if (m_stored && positions.size() == static_cast<std::size_t>(m_count))
        for (const Vec3& p : positions) m_slice_mm.push_back(core::dot(m_normal, p));
}

double Mpr::plane_mm(double index) const noexcept {
    if (m_slice_mm.empty()) return m_n0 + index * m_step_n;
    const double x = std::clamp(index, 0.0, static_cast<double>(m_slice_mm.size() - 1));
    const auto k0 = static_cast<std::size_t>(std::floor(x));
    const std::size_t k1 = std::min(k0 + 1, m_slice_mm.size() - 1);
    return m_slice_mm[k0] + (x - static_cast<double>(k0)) * (m_slice_mm[k1] - m_slice_mm[k0]);
}

double Mpr::resolve(const SliceSelect& s) const {
    const double last = static_cast<double>(m_count - 1);
    const std::string range = " (the " + m_view_name + " view has planes 0.." +
                              std::to_string(m_count - 1) + ", " +
                              std::to_string(std::min(plane_mm(0), plane_mm(last))) + ".." +
                              std::to_string(std::max(plane_mm(0), plane_mm(last))) + " mm)";
    switch (s.mode) {
        case SliceSelect::Mode::Mid:
            return m_on_grid ? static_cast<double>(m_count / 2) : last / 2;
        case SliceSelect::Mode::Index:
            if (s.value < 0 || s.value > last || s.value != std::floor(s.value))
                throw Error(Errc::Usage, m_what + ": slice " +
                                             std::to_string(std::lround(s.value)) +
                                             " is outside the volume" + range);
            return s.value;
        case SliceSelect::Mode::Mm: {
            if (m_stored) {
                // A stored slice, never a blend: the nearest within a quarter slice spacing
                const std::int64_t k = std::clamp<std::int64_t>(
                    std::llround((s.value - m_n0) / m_step_n), 0, m_count - 1);
                std::int64_t best = k;
                for (std::int64_t i = 0; i < m_count; ++i)
                    if (std::abs(plane_mm(double(i)) - s.value) <
                        std::abs(plane_mm(double(best)) - s.value))
                        best = i;
                if (std::abs(plane_mm(double(best)) - s.value) > 0.25 * std::abs(m_step_n) + kEps)
                    throw Error(Errc::Usage, m_what + ": no acquired slice at " +
                                                 std::to_string(s.value) + " mm" + range);
                return static_cast<double>(best);
            }
            double index = (s.value - m_n0) / m_step_n;
            if (std::abs(index - std::round(index)) < kEps) index = std::round(index);
            if (index < -kEps || index > last + kEps)
                throw Error(Errc::Usage, m_what + ": slice at " + std::to_string(s.value) +
                                             " mm is outside the volume" + range);
            return std::clamp(index, 0.0, last);
        }
    }
    return 0.0;
}

std::vector<float> Mpr::sample(double index) const {
    const core::Geometry& g = m_volume->geometry();
    const Voxels vox(*m_volume);
    std::vector<float> out(static_cast<std::size_t>(m_width) * static_cast<std::size_t>(m_height));

    if (m_on_grid) {
        // Separable taps: image column → index along axis u, row → along v, planes along n
        const std::int64_t eu = g.extent[static_cast<std::size_t>(m_axis_u)];
        const std::int64_t ev = g.extent[static_cast<std::size_t>(m_axis_v)];
        const std::int64_t en = g.extent[static_cast<std::size_t>(m_axis_n)];
        const double ru = m_stored ? 1.0 : m_pixel_mm / g.spacing[m_axis_u];
        const double rv = m_stored ? 1.0 : m_pixel_mm / g.spacing[m_axis_v];
        const auto position = [](int c, double ratio, std::int64_t e, bool flip) {
            const double x = ratio == 1.0 ? static_cast<double>(c) : c * ratio;
            return flip ? static_cast<double>(e - 1) - x : x;
        };
        std::vector<Tap> tu(static_cast<std::size_t>(m_width)),
            tv(static_cast<std::size_t>(m_height));
        for (int c = 0; c < m_width; ++c)
            tu[static_cast<std::size_t>(c)] = tap(position(c, ru, eu, m_flip_u), eu);
        for (int r = 0; r < m_height; ++r)
            tv[static_cast<std::size_t>(r)] = tap(position(r, rv, ev, m_flip_v), ev);
        const Tap tn = tap(index, en);

        std::array<std::int64_t, 3> idx{};
        const auto read = [&](std::int64_t iu, std::int64_t iv, std::int64_t in) {
            idx[static_cast<std::size_t>(m_axis_u)] = iu;
            idx[static_cast<std::size_t>(m_axis_v)] = iv;
            idx[static_cast<std::size_t>(m_axis_n)] = in;
            return vox.at(idx[0], idx[1], idx[2]);
        };
        const auto bilinear = [&](const Tap& a, const Tap& b, std::int64_t in) {
            const float v00 = read(a.i0, b.i0, in);
            if (a.f == 0.0f && b.f == 0.0f) return v00;  // on a voxel: exact
            const float v10 = read(a.i1, b.i0, in), v01 = read(a.i0, b.i1, in),
                        v11 = read(a.i1, b.i1, in);
            const float top = v00 + a.f * (v10 - v00);
            const float bottom = v01 + a.f * (v11 - v01);
            return top + b.f * (bottom - top);
        };
        for (int r = 0; r < m_height; ++r)
            for (int c = 0; c < m_width; ++c) {
                const Tap& a = tu[static_cast<std::size_t>(c)];
                const Tap& b = tv[static_cast<std::size_t>(r)];
                float value = bilinear(a, b, tn.i0);
                if (tn.f != 0.0f) value += tn.f * (bilinear(a, b, tn.i1) - value);
                out[static_cast<std::size_t>(r) * static_cast<std::size_t>(m_width) +
                    static_cast<std::size_t>(c)] = value;
            }
        return out;
    }

    // Trilinear sampling of plane points mapped to continuous index space
    const core::Affine to_index = g.patient_to_index();
    const double dn = plane_mm(index);
    const Vec3 base = dn * m_normal + m_u0 * m_u + m_v0 * m_v;
    const Vec3 du = to_index.apply_vector(m_pixel_mm * m_u);
    const Vec3 dv = to_index.apply_vector(m_pixel_mm * m_v);
    const Vec3 i0 = to_index.apply(base);
    const double lim[3] = {static_cast<double>(g.extent[0] - 1),
                           static_cast<double>(g.extent[1] - 1),
                           static_cast<double>(g.extent[2] - 1)};
    for (int r = 0; r < m_height; ++r)
        for (int c = 0; c < m_width; ++c) {
            const Vec3 p = i0 + static_cast<double>(c) * du + static_cast<double>(r) * dv;
            float value = std::numeric_limits<float>::quiet_NaN();
            if (p.x >= -kEps && p.y >= -kEps && p.z >= -kEps && p.x <= lim[0] + kEps &&
                p.y <= lim[1] + kEps && p.z <= lim[2] + kEps) {
                const Tap a = tap(p.x, g.extent[0]), b = tap(p.y, g.extent[1]),
                          d = tap(p.z, g.extent[2]);
                const auto plane = [&](std::int64_t k) {
                    const float v00 = vox.at(a.i0, b.i0, k), v10 = vox.at(a.i1, b.i0, k);
                    const float v01 = vox.at(a.i0, b.i1, k), v11 = vox.at(a.i1, b.i1, k);
                    const float top = v00 + a.f * (v10 - v00);
                    const float bottom = v01 + a.f * (v11 - v01);
                    return top + b.f * (bottom - top);
                };
                const float lo = plane(d.i0);
                value = d.f == 0.0f ? lo : lo + d.f * (plane(d.i1) - lo);
            }
            out[static_cast<std::size_t>(r) * static_cast<std::size_t>(m_width) +
                static_cast<std::size_t>(c)] = value;
        }
    return out;
}

// ---- Windowed images --------------------------------------------------------------------------

GreyImage window_plane(const std::vector<float>& hu, int width, int height, const VoiWindow& w,
                       std::uint32_t out_max) {
    check_window(w, "window");
    GreyImage im;
    im.width = width;
    im.height = height;
    im.pixels.resize(hu.size());
    for (std::size_t i = 0; i < hu.size(); ++i)
        im.pixels[i] = static_cast<std::uint16_t>(voi_quantized(w, hu[i], out_max));
    return im;
}

GreyImage render_view(const Mpr& mpr, double index, const VoiWindow& w, std::uint32_t out_max) {
    return window_plane(mpr.sample(index), mpr.width(), mpr.height(), w, out_max);
}

std::vector<double> montage_indices(const Mpr& mpr, int n) {
    if (n < 1) throw Error(Errc::Usage, "--montage " + std::to_string(n) + ": must be >= 1");
    const auto count = static_cast<double>(mpr.plane_count());
    std::vector<double> out;
    for (int i = 0; i < n; ++i) {
        // Centre of the i-th of n equal bins over [0, count): evenly spaced, ends excluded
        double x = (i + 0.5) * count / n - 0.5;
        x = std::clamp(x, 0.0, count - 1);
        out.push_back(mpr.on_grid() ? std::round(x) : x);
    }
    return out;
}

GreyImage render_montage(const Mpr& mpr, int n, const VoiWindow& w, std::uint32_t out_max) {
    const auto indices = montage_indices(mpr, n);
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int rows = (n + cols - 1) / cols;
    const std::int64_t pixels = static_cast<std::int64_t>(cols) * mpr.width() * rows * mpr.height();
    if (pixels > kMaxPixels)
        throw Error(Errc::LimitExceeded, "--montage " + std::to_string(n) +
                                             ": the montage would be " + std::to_string(pixels) +
                                             " pixels");
    GreyImage im;
    im.width = cols * mpr.width();
    im.height = rows * mpr.height();
    im.pixels.assign(static_cast<std::size_t>(pixels), 0);
    for (int t = 0; t < n; ++t) {
        const GreyImage tile = render_view(mpr, indices[static_cast<std::size_t>(t)], w, out_max);
        const int x0 = (t % cols) * mpr.width(), y0 = (t / cols) * mpr.height();
        for (int r = 0; r < tile.height; ++r)
            std::copy_n(tile.pixels.begin() + static_cast<std::ptrdiff_t>(r) * tile.width,
                        tile.width,
                        im.pixels.begin() + (static_cast<std::ptrdiff_t>(y0 + r) * im.width + x0));
    }
    return im;
}

}  // namespace planecast::window
