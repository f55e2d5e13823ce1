// SPDX-License-Identifier: Apache-2.0 — libs/window/src/request.cpp: planecast-window's request
// checks, the windowed plane or montage and the preset listing (planecast/window/request.hpp).
#include <algorithm>
#include <cstdio>
#include <locale>
#include <sstream>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/window/file_window.hpp>
#include <planecast/window/request.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::window {

VoiWindow parse_width_level(const std::string& text) {
    const auto comma = text.find(',');
    double w = 0, l = 0;
    std::istringstream ws(text.substr(0, comma)),
        ls(comma == std::string::npos ? std::string() : text.substr(comma + 1));
    ws.imbue(std::locale::classic());
    ls.imbue(std::locale::classic());
    if (comma == std::string::npos || !(ws >> w) || !(ls >> l) || !(ws >> std::ws).eof() ||
        !(ls >> std::ws).eof())
        throw Error(Errc::Usage, "--window " + text + ": expected W,L (e.g. 80,40)");
    return {l, w, VoiFunction::Linear};
}

CheckedRequest check_request(const WindowRequest& r, const WindowPresets& presets) {
    CheckedRequest c;
    c.flags = r;
    if (r.bits != 8 && r.bits != 16)
        throw Error(Errc::Usage, "--bits " + std::to_string(r.bits) + ": must be 8 or 16");
    if (r.montage && *r.montage < 1)
        throw Error(Errc::Usage, "--montage " + std::to_string(*r.montage) + ": must be >= 1");
    const auto func = parse_voi_function(r.function);
    if (!func)
        throw Error(Errc::Usage,
                    "--function " + r.function + ": expected linear, linear-exact or sigmoid");
    c.function = *func;
    c.view = parse_view(r.view);
    c.slice = parse_slice(r.slice);
    // planecast-window's flags exclude each other already (CLI11); the Python module's may not
    if (int(bool(r.preset)) + int(bool(r.wl)) + int(bool(r.wl_values)) + int(bool(r.file_window)) >
        1)
        throw Error(Errc::Usage, "only one of preset, window or file_window may be given");
    if (r.preset) {
        const auto& p = presets.get(*r.preset);
        c.window = {p.level, p.width, *func};
        c.label = "preset " + p.name;
    } else if (r.wl) {
        c.window = parse_width_level(*r.wl);
        c.window.function = *func;
        c.label = "--window " + *r.wl;
    } else if (r.wl_values) {
        c.window = {(*r.wl_values)[1], (*r.wl_values)[0], *func};
        char text[96];  // the label is the flag's text, "--window W,L"
        std::snprintf(text, sizeof text, "--window %g,%g", c.window.width, c.window.center);
        c.label = text;
    } else if (!r.file_window) {
        throw Error(Errc::Usage, "one of --preset, --window or --file-window is required");
    }
    if (!r.file_window) check_window(c.window, c.label);
    return c;
}

WindowedImage window_image(const core::Volume& volume, const StoredWindows& stored,
                           const CheckedRequest& c, const std::string& what) {
    const WindowRequest& r = c.flags;
    VoiWindow window = c.window;
    std::string window_note;
    WindowedImage out;
    std::size_t file_index = 0;
    if (r.file_window) {
        const int given = *r.file_window;
        const std::size_t index = static_cast<std::size_t>(std::max(0, given));
        if (!stored.dicom)
            throw Error(Errc::Usage, what +
                                         ": --file-window needs a DICOM series folder "
                                         "(a volume file carries no window)");
        const std::size_t n = std::min(stored.centers.size(), stored.widths.size());
        if (n == 0)
            throw Error(Errc::BadInput, what + ": the series has no WindowCenter/WindowWidth");
        if (given < 0 || index >= n)
            throw Error(Errc::Usage, what + ": --file-window " + std::to_string(given) +
                                         ": the file has " + std::to_string(n) + " window(s), 0.." +
                                         std::to_string(n - 1));
        window = {stored.centers[index], stored.widths[index], c.function};
        file_index = index;
    }
    const bool acquired = c.view.kind == ViewKind::Acquired;
    const Mpr mpr(volume, c.view, what,
                  acquired ? stored.slice_positions : std::vector<core::Vec3>{});
    if (r.file_window) {
        // One acquired slice: its own file's window, as every viewer shows it (the acquired
        // view's plane K is stored slice K); a montage or another plane: the first slice's, and
        // said so when the slices differ
        const double at = mpr.resolve(c.slice);
        const bool stored_slice = acquired && stored.slice_positions.size() ==
                                                  static_cast<std::size_t>(mpr.plane_count());
        const int k = r.montage ? -1
                      : stored_slice
                          ? static_cast<int>(at)
                          : acquired_slice(volume.geometry(), stored.slice_positions, mpr, at);
        const FileWindowChoice fw =
            choose_file_window(stored.slice_centers, stored.slice_widths, file_index, k, window);
        window = fw.window;
        check_window(window, what + ": file window " + std::to_string(file_index) + " of slice " +
                                 std::to_string(fw.slice));
        window_note = fw.note;
        if (fw.slices_differ && k < 0) {
            char note[256];
            std::snprintf(note, sizeof note,
                          "slices store different windows; this %s uses slice %zu's file window "
                          "%zu (W=%g L=%g)",
                          r.montage ? "montage" : "plane", fw.slice, file_index, window.width,
                          window.center);
            out.note = note;
        }
    }
    const std::uint32_t out_max = r.bits == 8 ? 255u : 65535u;
    std::string where;
    if (r.montage) {
        out.grey = render_montage(mpr, *r.montage, window, out_max);
        where = "montage " + std::to_string(*r.montage);
    } else {
        const double index = mpr.resolve(c.slice);
        out.grey = render_view(mpr, index, window, out_max);
        where =
            "plane " + std::to_string(index) + " (" + std::to_string(mpr.plane_mm(index)) + " mm)";
    }
    char params[320];
    std::snprintf(params, sizeof params, "view=%s %s W=%g L=%g function=%s pixel=%gmm%s%s",
                  to_string(c.view).c_str(), where.c_str(), window.width, window.center,
                  to_string(window.function), mpr.pixel_mm(), window_note.empty() ? "" : " ",
                  window_note.c_str());
    out.params = params;
    return out;
}

std::string presets_listing(const WindowPresets& presets, bool json) {
    if (json) {
        nlohmann::json j;
        for (const auto& p : presets.all())
            j["window_presets"].push_back({{"name", p.name},
                                           {"group", p.group},
                                           {"width", p.width},
                                           {"level", p.level},
                                           {"source", p.source}});
        j["transfer_function_presets"] = tf_preset_names();
        return j.dump(2) + "\n";
    }
    const auto row = [](const char* name, const char* group, const std::string& w,
                        const std::string& l, const std::string& source) {
        const int n =
            std::snprintf(nullptr, 0, "%-18s %-8s %7s %7s  ", name, group, w.c_str(), l.c_str());
        std::string s(static_cast<std::size_t>(n) + 1, '\0');
        std::snprintf(s.data(), s.size(), "%-18s %-8s %7s %7s  ", name, group, w.c_str(),
                      l.c_str());
        s.pop_back();
        return s + source + "\n";
    };
    const auto g = [](double v) {
        char b[64];
        std::snprintf(b, sizeof b, "%g", v);
        return std::string(b);
    };
    std::string s = row("window preset", "group", "W", "L", "source");
    for (const auto& p : presets.all())
        s += row(p.name.c_str(), p.group.c_str(), g(p.width), g(p.level), p.source);
    s += "\ntransfer-function presets (planecast-render):";
    for (const auto& n : tf_preset_names()) s += " " + n;
    return s + "\n";
}

}  // namespace planecast::window
