// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/anatomy_registry.cpp: phantom names,
// and the anatomical phantoms' models and plaques, built once on first use.
#include <vector>

#include "anatomy.hpp"

#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

std::optional<Anatomy> parse_anatomy(std::string_view name) noexcept {
    for (Anatomy a :
         {Anatomy::Head, Anatomy::Heart, Anatomy::HeadCt, Anatomy::ChestCt, Anatomy::ChestCta})
        if (name == to_string(a)) return a;
    return std::nullopt;
}

const char* to_string(Anatomy a) noexcept {
    switch (a) {
        case Anatomy::Head:
            return "head";
        case Anatomy::Heart:
            return "heart";
        case Anatomy::HeadCt:
            return "head-ct";
        case Anatomy::ChestCt:
            return "chest-ct";
        case Anatomy::ChestCta:
            return "chest-cta";
    }
    return "?";
}

bool is_head(Anatomy a) noexcept { return a == Anatomy::Head || a == Anatomy::HeadCt; }

namespace {
struct Anatomical {
    Model model;
    std::vector<Plaque> plaques;
};
const Anatomical* anatomical(Anatomy a) {
    static const Anatomical head{anatomy::make_head_ct(), {}};
    static const Anatomical chest = [] {
        Anatomical x;
        x.model = anatomy::make_chest(false, x.plaques);
        return x;
    }();
    static const Anatomical chest_cta = [] {
        Anatomical x;
        x.model = anatomy::make_chest(true, x.plaques);
        return x;
    }();
    switch (a) {
        case Anatomy::HeadCt:
            return &head;
        case Anatomy::ChestCt:
            return &chest;
        case Anatomy::ChestCta:
            return &chest_cta;
        default:
            return nullptr;
    }
}
}  // namespace

const Model* model(Anatomy a) {
    const Anatomical* x = anatomical(a);
    return x ? &x->model : nullptr;
}

std::span<const Plaque> plaques(Anatomy a) {
    const Anatomical* x = anatomical(a);
    return x ? std::span<const Plaque>(x->plaques) : std::span<const Plaque>();
}

}  // namespace planecast::phantom
