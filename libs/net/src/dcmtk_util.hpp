// SPDX-License-Identifier: Apache-2.0 — net/src/dcmtk_util.hpp: what the DCMTK-facing sources
// share: the storage SOP classes and transfer syntaxes we accept, and atomic instance storage.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <dcmtk/config/osconfig.h>  // must come first
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dcmlayer.h>
#include <dcmtk/dcmnet/dimse.h>

#include <planecast/net/net.hpp>

namespace planecast::net::detail {

/// Silences DCMTK's own logger (its messages can quote data elements); we print our own lines.
void quiet_dcmtk();

/// Storage SOP classes planecast decodes: CT, MR, enhanced CT/MR, SC (single and multi-frame)
/// and Encapsulated PDF.
const std::vector<std::string>& storage_sop_classes();
/// Transfer syntaxes planecast decodes, explicit little endian first.
const std::vector<std::string>& transfer_syntaxes();

enum class StoreOutcome { Stored, Duplicate, Invalid, Failed };
struct StoreResult {
    StoreOutcome outcome = StoreOutcome::Failed;
    std::filesystem::path path;  ///< final path (when the UIDs were valid)
    std::string study;           ///< StudyInstanceUID (when valid)
    std::uintmax_t bytes = 0;
    std::string error;  ///< one line, no PHI
};

/// Instances written but not yet durable under their final names: a retrieve (C-GET, WADO-RS)
/// collects them and commit() syncs the file system once, then links every one into place,
/// instead of one fsync per instance on the association's critical path.
class Deferred {
public:
    ~Deferred();
    void add(std::filesystem::path temp, std::filesystem::path final_path);
    /// syncfs, link (no clobber: an existing name is a duplicate), sync the folders. Returns
    /// the number of instances that could not be put in place (each named on stderr).
    int commit();

private:
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> m_items;
};

/// Writes `dataset` as DIR/<study>/<series>/<sop>.dcm: a temporary name beside it, fsync,
/// then a no-clobber link to the final name (an existing instance is a Duplicate, left as is),
/// then the directory is synced. With `deferred`, the synced link is left to commit().
/// `xfer` is the transfer syntax to write (EXS_Unknown = as
/// received). Never throws.
StoreResult store_dataset(const std::filesystem::path& root, DcmDataset& dataset,
                          E_TransferSyntax xfer, Deferred* deferred = nullptr);

/// DIMSE status for a StoreResult.
std::uint16_t dimse_status(const StoreResult& r);
/// The public view of a StoreResult's outcome.
Stored stored_kind(const StoreResult& r);

/// A dcmtls transport layer for `role` from the PEM files; throws Error{Usage} naming the file
/// that cannot be used.
std::unique_ptr<DcmTransportLayer> make_tls(const Tls& tls, T_ASC_NetworkRole role);

}  // namespace planecast::net::detail
