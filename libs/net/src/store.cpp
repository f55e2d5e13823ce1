// SPDX-License-Identifier: Apache-2.0 — net/src/store.cpp: atomic, no-clobber instance storage
// shared by the storage SCP, C-GET and WADO-RS (SPEC §12: acknowledged only once on disk).
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "dcmtk_util.hpp"
#include <dcmtk/oflog/oflog.h>
#include <fcntl.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net::detail {

namespace fs = std::filesystem;

void quiet_dcmtk() {
    static std::once_flag once;
    std::call_once(once, [] { OFLog::configure(OFLogger::OFF_LOG_LEVEL); });
}

const std::vector<std::string>& storage_sop_classes() {
    static const std::vector<std::string> v = {
        UID_CTImageStorage,
        UID_EnhancedCTImageStorage,
        UID_MRImageStorage,
        UID_EnhancedMRImageStorage,
        UID_SecondaryCaptureImageStorage,
        UID_MultiframeGrayscaleByteSecondaryCaptureImageStorage,
        UID_MultiframeGrayscaleWordSecondaryCaptureImageStorage,
        UID_MultiframeTrueColorSecondaryCaptureImageStorage,
        UID_EncapsulatedPDFStorage,
    };
    return v;
}

const std::vector<std::string>& transfer_syntaxes() {
    static const std::vector<std::string> v = {
        UID_LittleEndianExplicitTransferSyntax,
        UID_LittleEndianImplicitTransferSyntax,
        UID_BigEndianExplicitTransferSyntax,
        UID_DeflatedExplicitVRLittleEndianTransferSyntax,
        UID_JPEGProcess14SV1TransferSyntax,
        UID_JPEGProcess14TransferSyntax,
        UID_JPEGProcess1TransferSyntax,
        UID_JPEGProcess2_4TransferSyntax,
        UID_JPEGLSLosslessTransferSyntax,
        UID_JPEGLSLossyTransferSyntax,
        UID_RLELosslessTransferSyntax,
        UID_JPEG2000LosslessOnlyTransferSyntax,
        UID_JPEG2000TransferSyntax,
    };
    return v;
}

namespace {

std::string get(DcmDataset& ds, const DcmTagKey& key) {
    OFString v;
    if (ds.findAndGetOFString(key, v).bad()) return {};
    return v.c_str();
}

// fsync a path opened read-only (file or directory); false on error.
bool sync_path(const fs::path& p) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool ok = ::fsync(fd) == 0;
    return ::close(fd) == 0 && ok;
}

std::atomic<unsigned> g_counter{0};

}  // namespace

Deferred::~Deferred() {
    std::error_code ec;
    for (const auto& [temp, final_path] : m_items) fs::remove(temp, ec);
}

void Deferred::add(fs::path temp, fs::path final_path) {
    m_items.emplace_back(std::move(temp), std::move(final_path));
}

int Deferred::commit() {
    if (m_items.empty()) return 0;
    int failed = 0;
    const int fd = ::open(m_items.front().first.parent_path().c_str(), O_RDONLY | O_CLOEXEC);
    const bool synced = fd >= 0 && ::syncfs(fd) == 0;
    if (fd >= 0) ::close(fd);
    std::vector<fs::path> dirs;
    std::error_code ec;
    for (const auto& [temp, final_path] : m_items) {
        if (!synced) {
            ++failed;
        } else if (::link(temp.c_str(), final_path.c_str()) != 0 && errno != EEXIST) {
            std::fprintf(stderr, "planecast-fetch: %s: cannot link: %s\n",
                         final_path.filename().c_str(), std::strerror(errno));
            ++failed;
        }
        fs::remove(temp, ec);
        if (dirs.empty() || dirs.back() != final_path.parent_path())
            dirs.push_back(final_path.parent_path());
    }
    if (!synced) std::fprintf(stderr, "planecast-fetch: cannot sync the output file system\n");
    for (const auto& d : dirs)
        if (!sync_path(d)) ++failed;
    m_items.clear();
    return failed;
}

StoreResult store_dataset(const fs::path& root, DcmDataset& ds, E_TransferSyntax xfer,
                          Deferred* deferred) {
    StoreResult r;
    const std::string study = get(ds, DCM_StudyInstanceUID);
    const std::string series = get(ds, DCM_SeriesInstanceUID);
    const std::string sop = get(ds, DCM_SOPInstanceUID);
    try {
        r.path = instance_path(root, study, series, sop);
    } catch (const Error& e) {
        r.outcome = StoreOutcome::Invalid;
        r.error = e.what();
        return r;
    }
    r.study = study;
    std::error_code ec;
    if (fs::exists(r.path, ec)) {
        r.outcome = StoreOutcome::Duplicate;
        return r;
    }
    const fs::path dir = r.path.parent_path();
    fs::create_directories(dir, ec);
    if (ec) {
        r.error = dir.string() + ": cannot create folder: " + ec.message();
        return r;
    }
    const fs::path temp = dir / ("." + sop + ".tmp-" + std::to_string(::getpid()) + "-" +
                                 std::to_string(g_counter.fetch_add(1)));
    DcmFileFormat ff(&ds);  // copies the data set; the meta header is generated on save
    const E_TransferSyntax write_xfer = xfer == EXS_Unknown ? ds.getOriginalXfer() : xfer;
    OFCondition cond = ff.saveFile(temp.c_str(), write_xfer);
    if (cond.bad() || (!deferred && !sync_path(temp))) {
        const int err = errno;
        r.error = r.path.filename().string() + ": cannot write: " +
                  (cond.bad() ? std::string(cond.text()) : std::string(std::strerror(err)));
        fs::remove(temp, ec);
        return r;
    }
    r.bytes = fs::file_size(temp, ec);
    if (deferred) {
        deferred->add(temp, r.path);
        r.outcome = StoreOutcome::Stored;
        return r;
    }
    // link(2) never replaces an existing name: two associations racing on one instance leave
    // exactly one file and the loser reports a duplicate.
    if (::link(temp.c_str(), r.path.c_str()) != 0) {
        const int err = errno;
        fs::remove(temp, ec);
        if (err == EEXIST) {
            r.outcome = StoreOutcome::Duplicate;
            r.bytes = 0;
            return r;
        }
        r.error = r.path.filename().string() + ": cannot link: " + std::strerror(err);
        return r;
    }
    fs::remove(temp, ec);
    if (!sync_path(dir)) {
        r.error = dir.string() + ": cannot sync folder";
        fs::remove(r.path, ec);
        return r;
    }
    r.outcome = StoreOutcome::Stored;
    return r;
}

std::uint16_t dimse_status(const StoreResult& r) {
    switch (r.outcome) {
        case StoreOutcome::Stored:
        case StoreOutcome::Duplicate:
            return STATUS_Success;
        case StoreOutcome::Invalid:
            return STATUS_STORE_Error_CannotUnderstand;
        case StoreOutcome::Failed:
            return STATUS_STORE_Refused_OutOfResources;
    }
    return STATUS_STORE_Refused_OutOfResources;
}

Stored stored_kind(const StoreResult& r) {
    switch (r.outcome) {
        case StoreOutcome::Stored:
            return Stored::New;
        case StoreOutcome::Duplicate:
            return Stored::Duplicate;
        default:
            return Stored::Refused;
    }
}

}  // namespace planecast::net::detail
