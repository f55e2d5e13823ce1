// SPDX-License-Identifier: Apache-2.0 — net/src/fetch.cpp: fetch(): query, skip what is already
// on disk (by SOP Instance UID), retrieve the rest, report progress and a summary.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "source.hpp"
#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net {

namespace fs = std::filesystem;

FetchSummary fetch(const FetchOptions& o) {
    if (o.out.empty()) throw Error(Errc::Usage, "--out is required");
    if (o.study_uid.empty() && o.accession.empty() && o.patient_id.empty())
        throw Error(Errc::Usage, "one of --study, --accession or --patient-id is required");
    if (!o.study_uid.empty() && !valid_uid(o.study_uid))
        throw Error(Errc::Usage, "--study \"" + o.study_uid + "\" fails the UID grammar");
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) throw Error(Errc::WriteFailed, o.out.string() + ": cannot create: " + ec.message());

    const auto t0 = std::chrono::steady_clock::now();
    const auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    FetchSummary s;
    auto src = o.dicomweb.empty() ? detail::make_dimse_source(o) : detail::make_dicomweb_source(o);
    const std::string from =
        o.dicomweb.empty() ? o.from.aet + "@" + o.from.host + ":" + std::to_string(o.from.port)
                           : o.dicomweb;
    const auto studies = src->find_studies(o);
    if (studies.empty()) throw Error(Errc::BadInput, "no study on " + from + " matches the query");
    s.studies = static_cast<int>(studies.size());
    for (std::size_t si = 0; si < studies.size(); ++si) {
        const std::string& study = studies[si];
        s.study_dirs.push_back((o.out / study).string());
        auto series = src->find_series(study);
        if (!o.modality.empty())
            std::erase_if(series, [&](const auto& x) { return x.modality != o.modality; });
        for (std::size_t k = 0; k < series.size(); ++k) {
            const auto& se = series[k];
            ++s.series;
            const auto sops = src->find_instances(study, se.uid);
            s.instances_found += static_cast<int>(sops.size());
            std::vector<std::string> missing;
            for (const auto& sop : sops)
                if (!fs::exists(instance_path(o.out, study, se.uid, sop), ec))
                    missing.push_back(sop);
            s.instances_skipped += static_cast<int>(sops.size() - missing.size());
            if (missing.empty()) continue;
            int refused = 0, got = 0;
            std::uintmax_t bytes = 0;
            const auto ts = std::chrono::steady_clock::now();
            const detail::Sink sink = [&](Stored st, std::uintmax_t b) {
                if (st == Stored::New) {
                    ++got;
                    bytes += b;
                } else if (st == Stored::Duplicate) {
                    ++s.instances_skipped;
                } else {
                    ++refused;
                }
            };
            const bool all = missing.size() == sops.size();
            int failed = 0;
            try {
                failed =
                    src->retrieve(study, se.uid, all ? std::vector<std::string>{} : missing, sink);
            } catch (const Error& e) {
                // One line naming what arrived: the instances now whole on disk (a broken
                // DICOMweb stream keeps none of its series: they are put in place only after the
                // closing boundary; C-GET/C-MOVE keep every instance completely received)
                std::size_t kept = 0;
                for (const auto& sop : missing)
                    kept += fs::exists(instance_path(o.out, study, se.uid, sop), ec) ? 1 : 0;
                throw Error(e.code(),
                            std::string(e.what()) + "; study " + std::to_string(si + 1) + "/" +
                                std::to_string(studies.size()) + " series " +
                                std::to_string(k + 1) + "/" + std::to_string(series.size()) + ": " +
                                std::to_string(kept) + " of " + std::to_string(missing.size()) +
                                " missing instances arrived whole and were kept (" +
                                std::to_string(sops.size() - missing.size()) +
                                " already on disk); a rerun fetches the rest");
            }
            s.instances_received += got;
            s.bytes += bytes;
            s.failures += std::max(failed, refused);
            if (o.progress) {
                const double dt =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
                std::fprintf(stderr,
                             "planecast-fetch: study %zu/%zu series %zu/%zu (%s): %d of %zu "
                             "instances, %.1f MB, %.1f MB/s\n",
                             si + 1, studies.size(), k + 1, series.size(),
                             se.modality.empty() ? "?" : se.modality.c_str(), got, missing.size(),
                             static_cast<double>(bytes) / 1e6,
                             dt > 0 ? static_cast<double>(bytes) / 1e6 / dt : 0.0);
            }
        }
    }
    s.seconds = seconds();
    return s;
}

std::string to_json(const FetchSummary& s) {
    nlohmann::ordered_json j;
    j["studies"] = s.studies;
    j["series"] = s.series;
    j["instances_found"] = s.instances_found;
    j["instances_received"] = s.instances_received;
    j["instances_skipped"] = s.instances_skipped;
    j["failures"] = s.failures;
    j["bytes"] = s.bytes;
    j["seconds"] = s.seconds;
    j["mb_per_s"] = s.seconds > 0 ? static_cast<double>(s.bytes) / 1e6 / s.seconds : 0.0;
    j["study_dirs"] = s.study_dirs;
    return j.dump(2) + "\n";
}

}  // namespace planecast::net
