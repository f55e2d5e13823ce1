// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/stack_file.cpp: a volume file and its
// slice offsets (or positions) as a Stack (planecast/volume/stack_file.hpp).
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/volume/stack_file.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::volume {

Stack read_stack(const std::filesystem::path& path, const std::filesystem::path& offsets_file) {
    Stack stack;
    auto file = read_volume_file(path);
    stack.volume = std::move(file.volume);
    if (offsets_file.empty()) {
        stack.slice_offsets_mm = std::move(file.slice_offsets_mm);
        return stack;
    }
    const std::string name = offsets_file.string();
    std::ifstream f(offsets_file);
    if (!f) throw Error(Errc::InputMissing, name + ": cannot open for reading");
    nlohmann::json j;
    try {
        f >> j;
        if (j.is_object() && j.contains("slice_positions_lps_mm")) {
            std::vector<core::Vec3> positions;
            for (const auto& p : j.at("slice_positions_lps_mm"))
                positions.push_back(
                    {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
            return stack_from_positions(std::move(stack.volume), positions);
        }
        const auto& a = j.is_object() ? j.at("slice_offsets_mm") : j;
        stack.slice_offsets_mm = a.get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
        throw Error(Errc::BadInput, name +
                                        ": expected a JSON array of slice offsets or "
                                        "\"slice_offsets_mm\" / \"slice_positions_lps_mm\" (" +
                                        std::string(e.what()) + ")");
    }
    return stack;
}

}  // namespace planecast::volume
