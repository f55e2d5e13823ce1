// SPDX-License-Identifier: Apache-2.0 — placeholder, replaced by the volume helpers.
namespace planecast::volume {}
