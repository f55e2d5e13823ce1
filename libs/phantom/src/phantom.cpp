// SPDX-License-Identifier: Apache-2.0 — PLACEHOLDER until the phantom shapes land (helper A).
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

std::optional<Anatomy> parse_anatomy(std::string_view name) noexcept {
    if (name == "head") return Anatomy::Head;
    if (name == "heart") return Anatomy::Heart;
    return std::nullopt;
}
const char* to_string(Anatomy a) noexcept { return a == Anatomy::Head ? "head" : "heart"; }
double hu_at(Anatomy, core::Vec3) noexcept { return -1000.0; }
core::Volume sample(Anatomy a, const core::Geometry& g) {
    core::Volume v = core::Volume::make_float(g);
    const core::Affine m = g.index_to_patient();
    for (std::int64_t k = 0; k < g.extent[2]; ++k)
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i)
                v.set(i, j, k, hu_at(a, m.apply({double(i), double(j), double(k)})));
    return v;
}

}  // namespace planecast::phantom
