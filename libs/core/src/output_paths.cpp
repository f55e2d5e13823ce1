// SPDX-License-Identifier: Apache-2.0 — outputs that would overwrite inputs or each other.
#include <system_error>

#include <planecast/core/error.hpp>
#include <planecast/core/output_paths.hpp>

namespace planecast::core {
namespace {

namespace fs = std::filesystem;

fs::path resolved(const fs::path& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) r = fs::absolute(p, ec).lexically_normal();
    return r;
}

std::string show(const fs::path& p) { return p.string(); }

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
    if (resolved(a) == resolved(b)) return true;
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

bool is_within(const fs::path& inner, const fs::path& outer) {
    if (same_file(inner, outer)) return true;
    const fs::path i = resolved(inner), o = resolved(outer);
    auto ii = i.begin();
    for (auto oi = o.begin(); oi != o.end(); ++oi, ++ii) {
        if (oi->empty()) continue;  // a trailing separator
        if (ii == i.end() || *ii != *oi) return false;
    }
    return true;
}

void check_output_paths(const std::vector<fs::path>& inputs,
                        const std::vector<OutputPath>& outputs) {
    std::error_code ec;
    for (std::size_t n = 0; n < outputs.size(); ++n) {
        const OutputPath& o = outputs[n];
        if (o.path.empty()) continue;
        const bool exists = fs::exists(o.path, ec);
        if (!o.folder && exists && fs::is_directory(o.path, ec))
            throw Error(Errc::WriteFailed,
                        show(o.path) + ": " + o.flag + " names an existing folder, not a file");
        for (const fs::path& in : inputs) {
            if (in.empty()) continue;
            const bool in_folder = fs::is_directory(in, ec);
            if (same_file(o.path, in))
                throw Error(Errc::Usage, show(o.path) + ": " + o.flag + " is the input " +
                                             show(in) + "; inputs are never modified");
            if (in_folder && exists && is_within(o.path, in))
                throw Error(Errc::Usage, show(o.path) + ": " + o.flag +
                                             " is a file inside the input folder " + show(in) +
                                             "; inputs are never modified");
            if (o.folder && is_within(in, o.path))
                throw Error(Errc::Usage, show(o.path) + ": " + o.flag +
                                             " is a folder holding the input " + show(in) +
                                             "; inputs are never modified");
        }
        for (std::size_t m = 0; m < n; ++m) {
            const OutputPath& p = outputs[m];
            if (p.path.empty()) continue;
            if (same_file(o.path, p.path) || (p.folder && is_within(o.path, p.path)) ||
                (o.folder && is_within(p.path, o.path)))
                throw Error(Errc::Usage, show(o.path) + ": " + o.flag + " and " + p.flag +
                                             " name the same file (" + show(p.path) +
                                             "); each output needs its own path");
        }
    }
}

}  // namespace planecast::core
