// SPDX-License-Identifier: Apache-2.0 — libs/scene/src/scene.cpp: strict render-scene parsing.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/core/json_reader.hpp>
#include <planecast/scene/scene.hpp>

namespace planecast::scene {
namespace {

using nlohmann::json;

// A JSON object being read, with its key path for messages ("effects.clip.box").
using Node = core::JsonReader<json>;

// Line and column (1-based) of a byte offset, for parse errors.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t byte) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
        if (text[i] == '\n')
            ++line, col = 1;
        else
            ++col;
    }
    return {line, col};
}

constexpr double kMinZoom = 1e-3, kMaxZoom = 1e3;

CameraSpec parse_camera(const Node& n) {
    n.allow({"view", "azimuth", "elevation", "distance", "zoom", "projection", "fov", "eye",
             "target", "up", "half_height"});
    CameraSpec c;
    c.projection = n.choice(
        "projection", render::Projection::Perspective,
        [](std::string_view s) -> std::optional<render::Projection> {
            if (s == "perspective") return render::Projection::Perspective;
            if (s == "orthographic") return render::Projection::Orthographic;
            return std::nullopt;
        },
        "perspective, orthographic");
    c.fov_y_deg = n.number("fov", 30.0);
    if (!(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0)) n.fail("\"camera.fov\" must be in (0, 180)");
    c.zoom = n.number("zoom", 1.0);
    // Bounded so the zoomed field of view stays inside (0, 180) degrees (and finite)
    if (!(c.zoom >= kMinZoom && c.zoom <= kMaxZoom)) {
        std::ostringstream m;
        m << "\"camera.zoom\" must be in [0.001, 1000], got " << c.zoom;
        n.fail(m.str());
    }
    c.distance_mm = n.number("distance", 0.0);
    if (c.distance_mm < 0.0) n.fail("\"camera.distance\" must be >= 0");
    const bool lookat = n.has("eye") || n.has("target");
    if (n.has("view") && lookat) n.fail("\"camera\" takes either \"view\" or \"eye\"/\"target\"");
    if (lookat) {
        if (!n.has("eye") || !n.has("target"))
            n.fail("\"camera\" look-at needs both \"eye\" and \"target\"");
        if (n.has("azimuth") || n.has("elevation") || n.has("distance") || n.has("zoom"))
            n.fail("\"camera\" look-at takes no azimuth/elevation/distance/zoom");
        c.view.reset();
        c.eye = n.vec3("eye", {});
        c.target = n.vec3("target", {});
        c.up = n.vec3("up", {0, 0, 1});
        const core::Vec3 forward = c.target - c.eye;
        if (!(core::norm(forward) > 0.0))
            n.fail("\"camera.eye\" and \"camera.target\" are the same point");
        if (!(core::norm(core::cross(forward, c.up)) >
              1e-9 * core::norm(forward) * core::norm(c.up))) {
            if (n.has("up"))
                n.fail("\"camera.up\" is parallel to the view direction (target - eye) or zero");
            // The default +S is parallel to a top-down (or bottom-up) look: anterior up (-P), as
            // the superior and inferior views use
            c.up = {0, -1, 0};
        }
        c.half_height_mm = n.number("half_height", 0.0);
        if (c.half_height_mm < 0.0) n.fail("\"camera.half_height\" must be >= 0");
    } else {
        c.view = n.choice("view", render::PatientView::Anterior, render::parse_patient_view,
                          "anterior, posterior, left, right, superior, inferior");
        if (n.has("up") || n.has("half_height"))
            n.fail("\"camera\" view takes no \"up\"/\"half_height\" (use zoom)");
        c.azimuth_deg = n.number("azimuth", 0.0);
        c.elevation_deg = n.number("elevation", 0.0);
    }
    return c;
}

void parse_effects(const Node& n, Scene& sc) {
    n.allow({"shading", "gradient_opacity", "early_termination", "empty_space_skipping", "jitter",
             "clip"});
    render::Effects& fx = sc.settings.effects;
    if (n.has("shading")) {
        const json& v = n.raw("shading");
        if (v.is_boolean()) {
            fx.shading = v.get<bool>();
        } else {
            const Node s = n.child("shading");
            s.allow({"ambient", "diffuse", "specular", "power"});
            fx.shading = true;
            sc.tf.shading.ambient = s.number("ambient", sc.tf.shading.ambient);
            sc.tf.shading.diffuse = s.number("diffuse", sc.tf.shading.diffuse);
            sc.tf.shading.specular = s.number("specular", sc.tf.shading.specular);
            sc.tf.shading.power = s.number("power", sc.tf.shading.power);
            if (sc.tf.shading.power < 0 || sc.tf.shading.ambient < 0 || sc.tf.shading.diffuse < 0 ||
                sc.tf.shading.specular < 0)
                n.fail("\"effects.shading\" coefficients must be >= 0");
        }
    }
    fx.gradient_opacity = n.boolean("gradient_opacity", false);
    if (fx.gradient_opacity && sc.tf.gradient_opacity_is_constant()) {
        fx.gradient_opacity = false;  // a constant factor of 1: no gradient is computed
        sc.notes.push_back("gradient_opacity: the transfer function's is constant 1; ignored");
    }
    if (n.has("early_termination")) {
        const json& v = n.raw("early_termination");
        if (v.is_boolean()) {
            if (v.get<bool>()) fx.early_termination = 0.99;
        } else {
            const double t = n.number("early_termination", 0.99);
            if (!(t > 0.0 && t <= 1.0)) n.fail("\"effects.early_termination\" must be in (0, 1]");
            fx.early_termination = t;
        }
    }
    fx.empty_space_skipping = n.boolean("empty_space_skipping", false);
    if (n.has("jitter")) {
        const json& v = n.raw("jitter");
        if (v.is_boolean()) {
            if (v.get<bool>()) fx.jitter_seed = 1;
        } else {
            const Node j = n.child("jitter");
            j.allow({"seed"});
            const std::int64_t seed = j.integer("seed", 1);
            if (seed < 0) n.fail("\"effects.jitter.seed\" must be >= 0");
            fx.jitter_seed = static_cast<std::uint64_t>(seed);
        }
    }
    if (n.has("clip")) {
        const Node c = n.child("clip");
        c.allow({"box", "planes"});
        if (c.has("box")) {
            const Node b = c.child("box");
            b.allow({"min", "max"});
            if (!b.has("min") || !b.has("max")) n.fail("\"effects.clip.box\" needs min and max");
            fx.clip_box = render::ClipBox{b.vec3("min", {}), b.vec3("max", {})};
            for (int a = 0; a < 3; ++a)
                if (!(fx.clip_box->min[a] <= fx.clip_box->max[a]))
                    n.fail("\"effects.clip.box\" min must not exceed max");
        }
        if (c.has("planes")) {
            const json& arr = c.raw("planes");
            if (!arr.is_array()) n.fail("\"effects.clip.planes\" must be an array");
            for (std::size_t i = 0; i < arr.size(); ++i) {
                if (!arr[i].is_object()) n.fail("\"effects.clip.planes\" entries must be objects");
                const Node p = n.child("clip").child_at("planes", i);
                p.allow({"point", "normal"});
                if (!p.has("point") || !p.has("normal"))
                    n.fail("\"effects.clip.planes[" + std::to_string(i) +
                           "]\" needs point and normal");
                const core::Vec3 nrm = p.vec3("normal", {});
                if (!(core::norm(nrm) > 0.0))
                    n.fail("\"effects.clip.planes[" + std::to_string(i) + "].normal\" is zero");
                fx.clip_planes.push_back({p.vec3("point", {}), core::normalized(nrm)});
            }
        }
    }
}

// The scene text as JSON; a syntax error names the line and column
json parse_json(std::string_view text, std::string_view source) {
    json j;
    try {
        j = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        const auto [line, col] = line_column(text, e.byte > 0 ? e.byte - 1 : 0);
        std::string what = e.what();
        if (const auto p = what.find("parse error"); p != std::string::npos) what = what.substr(p);
        throw Error(Errc::BadInput, std::string(source) + ": line " + std::to_string(line) +
                                        ", column " + std::to_string(col) + ": malformed JSON (" +
                                        what + ")");
    } catch (const json::exception& e) {  // e.g. out_of_range.406: a number beyond double
        throw Error(Errc::BadInput, std::string(source) + ": malformed JSON (" + e.what() + ")");
    }
    return j;
}

// Transfer function: a preset name or an inline TF (docs/transfer-functions.md)
window::TransferFunction read_transfer_function(const Node& n, std::string_view source) {
    if (!n.has("transfer_function")) n.fail("missing key \"transfer_function\"");
    const json& tfj = n.raw("transfer_function");
    if (tfj.is_string()) {
        const auto tf = window::tf_preset(tfj.get<std::string>());
        if (!tf) {
            std::string names;
            for (const auto& s : window::tf_preset_names())
                names += (names.empty() ? "" : ", ") + s;
            n.fail("\"transfer_function\" has unknown preset \"" + tfj.get<std::string>() +
                   "\" (presets: " + names + ")");
        }
        return *tf;
    }
    if (!tfj.is_object()) n.fail("\"transfer_function\" must be a preset name or an object");
    return window::parse_tf_json(tfj.dump(), std::string(source) + ": transfer_function");
}

// Image size (within the renderer's limits) and background colour
void read_image(const Node& n, render::RenderSettings& s, std::string_view source) {
    const Node im = n.child("image");
    im.allow({"width", "height", "background"});
    const std::int64_t w = im.integer("width", 512), h = im.integer("height", 512);
    if (w < 1 || h < 1) n.fail("\"image\" width and height must be positive");
    if (w > render::kMaxImageSide || h > render::kMaxImageSide || w * h > render::kMaxImagePixels)
        throw Error(Errc::LimitExceeded, std::string(source) + ": image " + std::to_string(w) +
                                             "x" + std::to_string(h) +
                                             " exceeds the limit (16384 per side, 2^28 pixels)");
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    if (im.has("background")) {
        const json& b = im.raw("background");
        if (!b.is_array() || (b.size() != 3 && b.size() != 4))
            n.fail("\"image.background\" must be [r, g, b] or [r, g, b, a] in [0, 1]");
        for (std::size_t i = 0; i < b.size(); ++i) {
            if (!b[i].is_number() || !(b[i].get<double>() >= 0.0 && b[i].get<double>() <= 1.0))
                n.fail("\"image.background\" values must be numbers in [0, 1]");
            s.background[i] = b[i].get<double>();
        }
        if (b.size() == 3) s.background[3] = 1.0;
    }
}

// Classification, sampler and its plane options, mode, step and threads
void read_sampling(const Node& n, render::RenderSettings& s) {
    s.classification = n.choice("classification", render::Classification::Post,
                                render::parse_classification, "post, pre, preintegrated");
    s.sampler = n.choice("sampler", render::SamplerKind::Trilinear, render::parse_sampler,
                         "trilinear, plane, tricubic");
    s.plane_interp = n.choice("plane_interp", render::PlaneInterp::Bilinear,
                              render::parse_plane_interp, "bilinear, paper");
    s.plane_family = n.choice("plane_family", render::PlaneFamily::Most, render::parse_plane_family,
                              "most, fewest, x, y, z");
    const std::int64_t stride = n.integer("plane_stride", 1);
    if (stride < 1 || stride > render::kMaxPlaneStride)
        n.fail("\"plane_stride\" must be in [1, " + std::to_string(render::kMaxPlaneStride) + "]");
    s.plane_stride = static_cast<int>(stride);
    s.mode = n.choice("mode", render::Mode::Composite, render::parse_mode,
                      "composite, mip, minip, average");
    if (n.has("step")) {
        const json& st = n.raw("step");
        const auto mode = st.is_string() ? render::parse_step_mode(st.get<std::string>())
                                         : std::optional<render::StepMode>{};
        if (mode && *mode != render::StepMode::Millimetres) {
            s.step_mode = *mode;
        } else if (st.is_number()) {
            s.step_mm = st.get<double>();
            if (!(s.step_mm > 0.0)) n.fail("\"step\" must be > 0 mm (got " + st.dump() + ")");
        } else {
            n.fail("\"step\" must be a number of mm, \"crossings\" or \"knots\"");
        }
    }
    const std::int64_t threads = n.integer("threads", 0);
    if (threads < 0 || threads > 1024) n.fail("\"threads\" must be in [0, 1024]");
    s.threads = static_cast<int>(threads);
}

}  // namespace

Scene parse_scene(std::string_view text, std::string_view source,
                  const std::filesystem::path& base_dir) {
    const json j = parse_json(text, source);
    const Node n(j, "", std::string(source));
    n.allow({"volume", "camera", "image", "transfer_function", "classification", "sampler",
             "plane_interp", "plane_family", "plane_stride", "step", "mode", "effects", "threads",
             "mask"});
    Scene sc;
    // Volume: a gridded volume file, relative to the scene's directory
    if (!n.has("volume")) n.fail("missing key \"volume\"");
    const std::string vol = n.string("volume", "");
    if (vol.empty()) n.fail("\"volume\" must not be empty");
    sc.volume =
        std::filesystem::path(vol).is_absolute() ? std::filesystem::path(vol) : base_dir / vol;
    sc.tf = read_transfer_function(n, source);
    if (n.has("mask")) {
        sc.mask = n.string("mask", "");
        if (sc.mask == "none") sc.mask.clear();
        if (!sc.mask.empty() && sc.mask != "body")
            n.fail("\"mask\" must be \"body\" or \"none\", got \"" + sc.mask + "\"");
    }
    if (n.has("camera")) sc.camera = parse_camera(n.child("camera"));
    render::RenderSettings& s = sc.settings;
    if (n.has("image")) read_image(n, s, source);
    read_sampling(n, s);
    if (n.has("effects")) parse_effects(n.child("effects"), sc);
    if (s.step_mode != render::StepMode::Millimetres && s.sampler != render::SamplerKind::Plane)
        n.fail(std::string("\"step\": \"") + render::to_string(s.step_mode) +
               "\" needs \"sampler\": \"plane\"");
    try {
        render::validate(s);
    } catch (const Error& e) {
        throw Error(e.code(), std::string(source) + ": " + e.what());
    }
    return sc;
}

render::Camera resolve_camera(const CameraSpec& c, const core::Geometry& g) {
    if (c.view)
        return render::patient_view_camera(g, *c.view, c.azimuth_deg, c.elevation_deg, c.projection,
                                           c.fov_y_deg, c.distance_mm, c.zoom);
    render::Camera cam;
    cam.eye = c.eye;
    cam.target = c.target;
    cam.up = c.up;
    cam.projection = c.projection;
    cam.fov_y_deg = c.fov_y_deg;
    cam.half_height_mm =
        c.half_height_mm > 0.0
            ? c.half_height_mm
            : core::norm(c.target - c.eye) * std::tan(0.5 * c.fov_y_deg * 3.14159265358979 / 180.0);
    return cam;
}

std::string read_scene_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(Errc::InputMissing, path.string() + ": no such scene file");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in && !in.eof()) throw Error(Errc::InputMissing, path.string() + ": cannot read");
    return ss.str();
}

std::string scene_json(const std::string& volume, const std::string& tf, const std::string& sampler,
                       int size, double step_mm, bool shading) {
    std::ostringstream o;
    const std::string tf_value = !tf.empty() && tf.front() == '{' ? tf : "\"" + tf + "\"";
    o << "{\n  \"volume\": \"" << volume << "\",\n  \"transfer_function\": " << tf_value << ",\n"
      << "  \"camera\": {\"view\": \"anterior\", \"azimuth\": 30, \"elevation\": 20},\n"
      << "  \"image\": {\"width\": " << size << ", \"height\": " << size << "},\n"
      << "  \"sampler\": \"" << sampler << "\",\n  \"step\": " << step_mm << ",\n"
      << "  \"effects\": {" << (shading ? "\"shading\": true, " : "")
      << "\"early_termination\": 0.99}\n}\n";
    return o.str();
}

}  // namespace planecast::scene
