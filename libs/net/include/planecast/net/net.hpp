// SPDX-License-Identifier: Apache-2.0 — planecast/net/net.hpp: DICOM networking (SPEC §12):
// fetch a study from an archive (C-FIND + C-GET/C-MOVE, or QIDO-RS + WADO-RS), receive
// instances as a storage SCP, send files back (C-STORE). DCMTK and libcurl stay behind this
// header (docs/net.md).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::net {

/// True when `uid` follows the UID grammar of PS3.5 §9.1: 1–64 characters, components of
/// digits separated by single dots, no leading zero in a multi-digit component. Only such
/// UIDs ever become path components.
bool valid_uid(std::string_view uid) noexcept;

/// A DICOM application entity: `AET@HOST:PORT`.
struct Peer {
    std::string aet;
    std::string host;
    int port = 0;
};
/// Parses `AET@HOST:PORT`; throws Error{Usage} naming the text on a malformed value.
Peer parse_peer(const std::string& text);

/// Where a received instance goes: DIR/<StudyInstanceUID>/<SeriesInstanceUID>/<SOP UID>.dcm.
/// Throws Error{BadDicom} when a UID fails valid_uid(), before any path is built.
std::filesystem::path instance_path(const std::filesystem::path& root, const std::string& study,
                                    const std::string& series, const std::string& sop);

/// TLS for DIMSE (DCMTK dcmtls, OpenSSL; BCP 195 profile). PEM files. With `ca`, the peer
/// must present a certificate it signed; without, the peer's certificate is not checked.
struct Tls {
    std::string cert, key, ca;
    bool enabled() const noexcept { return !cert.empty() || !key.empty() || !ca.empty(); }
};

// ---------------------------------------------------------------------------------------------
// Fetch

enum class Method { Get, Move };

struct FetchOptions {
    Peer from;                      ///< DIMSE archive (unused with dicomweb)
    std::string dicomweb;           ///< base URL of a DICOMweb service; empty = DIMSE
    std::string aet = "PLANECAST";  ///< our calling AE title (and the C-MOVE destination)
    std::string study_uid, accession, patient_id, study_date, modality;  ///< query keys
    std::filesystem::path out;                                           ///< DIR
    Method method = Method::Get;
    int move_port = 0;     ///< port of our own storage SCP for C-MOVE
    int timeout_s = 30;    ///< network (ACSE/DIMSE, HTTP) timeout
    bool progress = true;  ///< progress lines on stderr
    Tls tls;               ///< DIMSE over TLS when enabled
};

struct FetchSummary {
    int studies = 0, series = 0;
    int instances_found = 0;     ///< reported by the archive's image-level query
    int instances_received = 0;  ///< written by this run
    int instances_skipped = 0;   ///< already present under DIR (by SOP Instance UID)
    int failures = 0;            ///< instances the archive could not send or we could not store
    std::uintmax_t bytes = 0;    ///< bytes written
    double seconds = 0;
    std::vector<std::string> study_dirs;  ///< DIR/<study> for every study found
};

/// Finds the studies matching the keys, then each study's series (and instances), and
/// retrieves what is not yet under `out`. Throws Error{InputMissing} with one line when the
/// archive cannot be reached or refuses, Error{BadInput} when nothing matches.
FetchSummary fetch(const FetchOptions& options);
std::string to_json(const FetchSummary& summary);

// ---------------------------------------------------------------------------------------------
// Listen

/// What became of one received instance.
enum class Stored { New, Duplicate, Refused };

struct ListenOptions {
    std::string aet = "PLANECAST";
    std::string bind = "127.0.0.1";
    int port = 0;
    std::filesystem::path out;
    std::vector<std::string> allow;  ///< calling AETs accepted; empty = any
    std::string on_study;            ///< shell command, `{study_dir}` replaced (quoted)
    double idle_s = 30;              ///< a study is complete after this long without instances
    int max_associations = 8;
    int timeout_s = 30;       ///< ACSE/DIMSE timeout
    bool log_stores = false;  ///< one stderr line per association (never PHI)
    Tls tls;                  ///< accept TLS associations only, when enabled
    /// Called (from an association thread) after each instance, once the status is known.
    std::function<void(Stored, std::uintmax_t bytes)> on_instance;
};

struct ListenStats {
    std::uint64_t associations = 0, refused = 0, stored = 0, duplicates = 0, failed = 0;
    std::uint64_t on_study_runs = 0, on_study_failures = 0;
    std::uint64_t bytes = 0;  ///< written
};

/// A storage SCP: every association on its own thread (at most max_associations at a time);
/// success status only once the instance is on disk under its final name.
class Listener {
public:
    explicit Listener(ListenOptions options);
    ~Listener();
    Listener(const Listener&) = delete;
    Listener& operator=(const Listener&) = delete;

    /// Binds (throws Error{WriteFailed} naming the address when it cannot) and returns the port.
    int open();
    /// Serves until stop() (or `*stop_flag` becomes true); then waits for running
    /// associations and on-study commands.
    void serve(const std::atomic<bool>* stop_flag = nullptr);
    void stop() noexcept;
    ListenStats stats() const;
    /// Studies (DIR/<study>) that got at least one instance so far.
    std::vector<std::string> studies() const;

    struct Impl;  ///< opaque (DCMTK lives there)

private:
    std::unique_ptr<Impl> m_impl;
};

// ---------------------------------------------------------------------------------------------
// Send

struct SendSummary {
    int sent = 0, failed = 0;
};
/// C-STOREs the DICOM files to `to` in one association; throws Error{InputMissing} with one
/// line when the peer cannot be reached, Error{WriteFailed} when any instance was refused.
SendSummary send_files(const Peer& to, const std::string& our_aet,
                       const std::vector<std::filesystem::path>& files, int timeout_s = 30,
                       const Tls& tls = {});

/// STOW-RS: POSTs the DICOM files to `url`/studies as one multipart/related request; throws
/// Error{InputMissing} when the service cannot be reached, Error{WriteFailed} naming the HTTP
/// status when it refuses (any failed instance included).
SendSummary stow_files(const std::string& url, const std::vector<std::filesystem::path>& files,
                       int timeout_s = 30);

/// C-ECHO; true when the peer answered with success.
bool echo(const Peer& to, const std::string& our_aet, int timeout_s = 10, const Tls& tls = {});

}  // namespace planecast::net
