// SPDX-License-Identifier: Apache-2.0 — net/src/listen.cpp: the storage SCP. One thread per
// association (DcmThreadSCP, as DcmSCPPool's workers), our own accept loop so that the socket
// binds the requested address (DCMTK 3.6.7 binds INADDR_ANY only), an idle monitor and one
// bounded worker for --on-study.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <list>
#include <map>
#include <mutex>
#include <thread>

#include "dcmtk_util.hpp"
#include <arpa/inet.h>
#include <dcmtk/dcmnet/dulstruc.h>
#include <dcmtk/dcmnet/scpthrd.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using detail::StoreOutcome;

namespace {

// --on-study is the user's shell command line by design (docs/net.md): the one shell planecast
// starts. The study folder put into it is always single-quoted here, so its name is never code
std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// Runs `/bin/sh -c command` with no inherited descriptors beyond stdio; returns the exit code.
int run_command(const std::string& command) {
    const pid_t pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        ::close_range(3, ~0U, 0);
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

struct Listener::Impl {
    ListenOptions o;
    T_ASC_Network* net = nullptr;
    std::unique_ptr<DcmTransportLayer> tls;
    DcmSCPConfig cfg;
    int port = 0;
    std::atomic<bool> stopping{false};

    mutable std::mutex mutex;
    ListenStats st;
    struct Study {
        Clock::time_point last;
        bool pending = false;
    };
    std::map<std::string, Study> studies;

    std::mutex job_mutex;
    std::condition_variable job_cv;
    std::deque<std::string> jobs;  // study dirs waiting for --on-study
    static constexpr std::size_t kMaxJobs = 64;

    void note(const detail::StoreResult& r) {
        std::lock_guard lock(mutex);
        switch (r.outcome) {
            case StoreOutcome::Stored:
                ++st.stored;
                st.bytes += r.bytes;
                break;
            case StoreOutcome::Duplicate:
                ++st.duplicates;
                break;
            default:
                ++st.failed;
                break;
        }
        if (r.outcome == StoreOutcome::Stored || r.outcome == StoreOutcome::Duplicate) {
            auto& s = studies[r.study];
            s.last = Clock::now();
            s.pending = r.outcome == StoreOutcome::Stored || s.pending;
        }
    }
    bool allowed(const std::string& aet) {
        if (o.allow.empty()) return true;
        for (const auto& a : o.allow)
            if (a == aet) return true;
        std::lock_guard lock(mutex);
        ++st.refused;
        return false;
    }
};

namespace {

class StoreScp : public DcmThreadSCP {
public:
    explicit StoreScp(Listener::Impl& l) : m_l(l) {}

protected:
    OFBool checkCallingAETitleAccepted(const OFString& callingAE) override {
        m_calling = callingAE.c_str();
        return m_l.allowed(m_calling);
    }
    OFCondition handleIncomingCommand(T_DIMSE_Message* msg,
                                      const DcmPresentationContextInfo& info) override {
        if (msg->CommandField != DIMSE_C_STORE_RQ)
            return DcmThreadSCP::handleIncomingCommand(msg, info);
        T_DIMSE_C_StoreRQ& req = msg->msg.CStoreRQ;
        DcmDataset* raw = nullptr;
        const OFCondition cond = receiveSTORERequest(req, info.presentationContextID, raw);
        std::unique_ptr<DcmDataset> ds(raw);
        if (cond.bad() || !ds) {  // the peer vanished mid-instance: nothing was written
            std::lock_guard lock(m_l.mutex);
            ++m_l.st.failed;
            return cond.bad() ? cond : OFCondition(DIMSE_NULLKEY);
        }
        detail::StoreResult r = detail::store_dataset(m_l.o.out, *ds, EXS_Unknown);
        if (r.outcome != StoreOutcome::Invalid && r.path.stem() != req.AffectedSOPInstanceUID) {
            r.outcome = StoreOutcome::Invalid;  // data set and command disagree
            r.error = "SOP Instance UID differs from the C-STORE request";
        }
        if (!r.error.empty()) std::fprintf(stderr, "planecast-listen: %s\n", r.error.c_str());
        m_l.note(r);
        if (m_l.o.on_instance) m_l.o.on_instance(detail::stored_kind(r), r.bytes);
        ++m_instances;
        return sendSTOREResponse(info.presentationContextID, req, detail::dimse_status(r));
    }
    void notifyAssociationTermination() override {
        if (m_l.o.log_stores && !m_calling.empty())
            std::fprintf(stderr, "planecast-listen: association from %s: %d instances\n",
                         m_calling.c_str(), m_instances);
        m_instances = 0;
    }

private:
    Listener::Impl& m_l;
    std::string m_calling;
    int m_instances = 0;
};

}  // namespace

Listener::Listener(ListenOptions options) : m_impl(std::make_unique<Impl>()) {
    m_impl->o = std::move(options);
    detail::quiet_dcmtk();
    auto& cfg = m_impl->cfg;
    cfg.setAETitle(m_impl->o.aet.c_str());
    cfg.setACSETimeout(m_impl->o.timeout_s);
    cfg.setDIMSETimeout(m_impl->o.timeout_s);
    cfg.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
    cfg.setHostLookupEnabled(OFFalse);
    OFList<OFString> xfers;
    for (const auto& x : detail::transfer_syntaxes()) xfers.push_back(x.c_str());
    OFList<OFString> echo_xfers;
    echo_xfers.push_back(UID_LittleEndianExplicitTransferSyntax);
    echo_xfers.push_back(UID_LittleEndianImplicitTransferSyntax);
    cfg.addPresentationContext(UID_VerificationSOPClass, echo_xfers);
    for (const auto& sop : detail::storage_sop_classes())
        cfg.addPresentationContext(sop.c_str(), xfers);
}

Listener::~Listener() {
    if (m_impl->net) ASC_dropNetwork(&m_impl->net);
    m_impl->tls.reset();
}

int Listener::open() {
    auto& m = *m_impl;
    const std::string where = m.o.bind + ":" + std::to_string(m.o.port);
    // The output folder accepts files before we accept instances (a read-only or missing
    // folder would refuse every C-STORE later; issue 14)
    if (!m.o.out.empty()) {
        std::error_code ec;
        fs::create_directories(m.o.out, ec);
        if (ec || ::access(m.o.out.c_str(), W_OK | X_OK) != 0)
            throw Error(Errc::WriteFailed, m.o.out.string() + ": output folder is not writable (" +
                                               (ec ? ec.message() : std::strerror(errno)) + ")");
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(m.o.port));
    if (::inet_pton(AF_INET, m.o.bind.c_str(), &addr.sin_addr) != 1)
        throw Error(Errc::Usage, "--bind " + m.o.bind + ": not an IPv4 address");
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    if (fd < 0 || ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 64) != 0) {
        const std::string why = std::strerror(errno);
        if (fd >= 0) ::close(fd);
        throw Error(Errc::WriteFailed, "cannot listen on " + where + ": " + why);
    }
    socklen_t len = sizeof addr;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    m.port = ntohs(addr.sin_port);
    // DCMTK's acceptor binds INADDR_ANY; give it an ephemeral port, then put our socket in the
    // place of its listening descriptor before it ever accepts.
    OFCondition cond = ASC_initializeNetwork(NET_ACCEPTOR, 0, m.o.timeout_s, &m.net);
    if (cond.bad()) {
        ::close(fd);
        throw Error(Errc::WriteFailed, "cannot listen on " + where + ": " + cond.text());
    }
    auto* key = reinterpret_cast<PRIVATE_NETWORKKEY*>(m.net->network);
    const int theirs = key->networkSpecific.TCP.listenSocket;
    if (::dup3(fd, theirs, O_CLOEXEC) < 0) {
        ::close(fd);
        throw Error(Errc::WriteFailed, "cannot listen on " + where + ": dup3 failed");
    }
    ::close(fd);
    key->networkSpecific.TCP.port = m.port;
    m.net->acceptorPort = m.port;
    if (m.o.tls.enabled()) {
        m.tls = detail::make_tls(m.o.tls, NET_ACCEPTOR);
        cond = ASC_setTransportLayer(m.net, m.tls.get(), 0);
        if (cond.bad()) throw Error(Errc::Usage, std::string("TLS: ") + cond.text());
    }
    return m.port;
}

namespace {

bool is_stopped(const Listener::Impl& m, const std::atomic<bool>* stop_flag) {
    return m.stopping.load() || (stop_flag && stop_flag->load());
}

// --on-study: one worker drains a bounded queue (the monitor fills it)
void run_on_study_jobs(Listener::Impl& m, const std::atomic<bool>* stop_flag) {
    const auto stopped = [&] { return is_stopped(m, stop_flag); };
    for (;;) {
        std::unique_lock lock(m.job_mutex);
        m.job_cv.wait_for(lock, std::chrono::milliseconds(200),
                          [&] { return !m.jobs.empty() || stopped(); });
        if (m.jobs.empty()) {
            if (stopped()) return;
            continue;
        }
        const std::string dir = m.jobs.front();
        m.jobs.pop_front();
        lock.unlock();
        std::string cmd = m.o.on_study;
        for (std::size_t p; (p = cmd.find("{study_dir}")) != std::string::npos;)
            cmd.replace(p, 11, shell_quote(dir));
        const int rc = run_command(cmd);
        std::lock_guard slock(m.mutex);
        ++m.st.on_study_runs;
        if (rc != 0) {
            ++m.st.on_study_failures;
            std::fprintf(stderr, "planecast-listen: --on-study exited %d for %s\n", rc,
                         fs::path(dir).filename().c_str());
        }
    }
}

// The monitor: studies idle for --idle seconds join the --on-study queue (bounded)
void queue_idle_studies(Listener::Impl& m, const std::atomic<bool>* stop_flag) {
    const auto stopped = [&] { return is_stopped(m, stop_flag); };
    while (!stopped()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (m.o.on_study.empty()) continue;
        const auto now = Clock::now();
        const auto idle = std::chrono::duration<double>(m.o.idle_s);
        std::vector<std::string> ready;
        {
            std::lock_guard lock(m.mutex);
            for (auto& [uid, s] : m.studies)
                if (s.pending && now - s.last >= idle) {
                    s.pending = false;
                    ready.push_back((m.o.out / uid).string());
                }
        }
        std::lock_guard lock(m.job_mutex);
        for (auto& dir : ready) {
            if (m.jobs.size() >= Listener::Impl::kMaxJobs) {
                std::fprintf(stderr, "planecast-listen: --on-study queue full, skipped %s\n",
                             fs::path(dir).filename().c_str());
                continue;
            }
            m.jobs.push_back(std::move(dir));
        }
        m.job_cv.notify_one();
    }
}

// More associations than --max-associations at once: refused as transient, counted
void refuse_busy(Listener::Impl& m, T_ASC_Association* assoc) {
    T_ASC_RejectParameters rej{ASC_RESULT_REJECTEDTRANSIENT,
                               ASC_SOURCE_SERVICEPROVIDER_PRESENTATION_RELATED,
                               ASC_REASON_SP_PRES_LOCALLIMITEXCEEDED};
    ASC_rejectAssociation(assoc, &rej);
    ASC_dropAssociation(assoc);
    ASC_destroyAssociation(&assoc);
    std::lock_guard lock(m.mutex);
    ++m.st.refused;
}

}  // namespace

void Listener::serve(const std::atomic<bool>* stop_flag) {
    auto& m = *m_impl;
    if (!m.net) open();
    const DcmSharedSCPConfig shared(m.cfg);
    const auto stopped = [&] { return is_stopped(m, stop_flag); };
    std::thread worker([&] { run_on_study_jobs(m, stop_flag); });
    std::thread monitor([&] { queue_idle_studies(m, stop_flag); });

    struct Running {
        std::thread thread;
        std::shared_ptr<std::atomic<bool>> done;
    };
    std::list<Running> running;
    while (!stopped()) {
        running.remove_if([](Running& r) {
            if (!r.done->load()) return false;
            r.thread.join();
            return true;
        });
        T_ASC_Association* assoc = nullptr;
        const OFCondition cond = ASC_receiveAssociation(m.net, &assoc, ASC_DEFAULTMAXPDU, nullptr,
                                                        nullptr, m.tls != nullptr, DUL_NOBLOCK, 1);
        if (cond == DUL_NOASSOCIATIONREQUEST) {
            ASC_destroyAssociation(&assoc);
            continue;
        }
        if (cond.bad()) {  // garbage or a truncated request: drop it and keep serving
            if (assoc) {
                ASC_dropAssociation(assoc);
                ASC_destroyAssociation(&assoc);
            }
            continue;
        }
        if (running.size() >= static_cast<std::size_t>(m.o.max_associations)) {
            refuse_busy(m, assoc);
            continue;
        }
        {
            std::lock_guard lock(m.mutex);
            ++m.st.associations;
        }
        auto done = std::make_shared<std::atomic<bool>>(false);
        running.push_back({std::thread([&m, &shared, assoc, done] {
                               StoreScp scp(m);
                               scp.setSharedConfig(shared);
                               scp.run(assoc);
                               done->store(true);
                           }),
                           done});
    }
    for (auto& r : running) r.thread.join();
    m.stopping = true;
    monitor.join();
    worker.join();
}

void Listener::stop() noexcept { m_impl->stopping = true; }

ListenStats Listener::stats() const {
    std::lock_guard lock(m_impl->mutex);
    return m_impl->st;
}

std::vector<std::string> Listener::studies() const {
    std::lock_guard lock(m_impl->mutex);
    std::vector<std::string> v;
    for (const auto& [uid, s] : m_impl->studies) v.push_back((m_impl->o.out / uid).string());
    return v;
}

}  // namespace planecast::net
