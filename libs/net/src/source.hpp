// SPDX-License-Identifier: Apache-2.0 — net/src/source.hpp: an archive seen by fetch(): find
// studies, series and instances, retrieve a series. DIMSE (dimse.cpp) and DICOMweb
// (dicomweb.cpp) implement it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <planecast/net/net.hpp>

namespace planecast::net::detail {

using Sink = std::function<void(Stored, std::uintmax_t bytes)>;

struct SeriesInfo {
    std::string uid, modality;
};

class Source {
public:
    virtual ~Source() = default;
    virtual std::vector<std::string> find_studies(const FetchOptions& o) = 0;
    virtual std::vector<SeriesInfo> find_series(const std::string& study) = 0;
    virtual std::vector<std::string> find_instances(const std::string& study,
                                                    const std::string& series) = 0;
    /// Retrieves the whole series (`sops` empty) or the listed instances into `out`; every
    /// stored (or refused) instance goes to `sink`. Returns the number the archive reported
    /// as failed.
    virtual int retrieve(const std::string& study, const std::string& series,
                         const std::vector<std::string>& sops, const Sink& sink) = 0;
};

std::unique_ptr<Source> make_dimse_source(const FetchOptions& o);
std::unique_ptr<Source> make_dicomweb_source(const FetchOptions& o);

}  // namespace planecast::net::detail
