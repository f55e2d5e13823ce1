// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/anatomy.hpp: builders of the anatomical
// phantoms (anatomy_head.cpp, anatomy_chest.cpp) as painted Models, and their plaques.
#pragma once

#include <vector>

#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom::anatomy {

Model make_head_ct();
/// The chest; `cta` fills the chambers, aorta, pulmonary and coronary arteries with contrast.
/// The plaques are painted last, in the order of `plaques` (filled here).
Model make_chest(bool cta, std::vector<Plaque>& plaques);

}  // namespace planecast::phantom::anatomy
