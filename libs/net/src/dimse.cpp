// SPDX-License-Identifier: Apache-2.0 — net/src/dimse.cpp: the DIMSE side: C-ECHO, C-FIND at
// study/series/image level, C-GET (storage sub-operations received in the same association),
// C-MOVE to our own Listener, and C-STORE of files (DcmStorageSCU).
#include <cstdio>
#include <thread>

#include "dcmtk_util.hpp"
#include "source.hpp"
#include <dcmtk/dcmnet/dstorscu.h>
#include <dcmtk/dcmnet/scu.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net {

namespace fs = std::filesystem;

namespace {

std::string where(const Peer& p) { return p.aet + "@" + p.host + ":" + std::to_string(p.port); }

void configure(DcmSCU& scu, const Peer& to, const std::string& our_aet, int timeout_s) {
    detail::quiet_dcmtk();
    scu.setAETitle(our_aet.c_str());
    scu.setPeerHostName(to.host.c_str());
    scu.setPeerPort(static_cast<Uint16>(to.port));
    scu.setPeerAETitle(to.aet.c_str());
    scu.setACSETimeout(static_cast<Uint32>(timeout_s));
    scu.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
    scu.setDIMSETimeout(static_cast<Uint32>(timeout_s));
    scu.setConnectionTimeout(timeout_s);
}

// Opens the association (over TLS when `tls` is given; it must outlive the association).
template <class Scu>  // one of ours: they make DcmSCU::useSecureConnection public
void connect(Scu& scu, const Peer& to, DcmTransportLayer* tls = nullptr) {
    OFCondition c = scu.initNetwork();
    if (c.good() && tls) c = scu.useSecureConnection(tls);
    if (c.good()) c = scu.negotiateAssociation();
    if (c.bad())
        throw Error(Errc::InputMissing,
                    "cannot open an association with " + where(to) + ": " + c.text());
}

OFList<OFString> of_list(const std::vector<std::string>& v) {
    OFList<OFString> l;
    for (const auto& s : v) l.push_back(s.c_str());
    return l;
}

OFList<OFString> basic_xfers() {
    OFList<OFString> l;
    l.push_back(UID_LittleEndianExplicitTransferSyntax);
    l.push_back(UID_LittleEndianImplicitTransferSyntax);
    return l;
}

std::string status_hex(Uint16 s) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%04X", s);
    return buf;
}

// A C-GET requestor that stores each sub-operation's instance atomically.
class GetScu : public DcmSCU {
public:
    using DcmSCU::useSecureConnection;
    fs::path out;
    const detail::Sink* sink = nullptr;
    detail::Deferred deferred;

protected:
    OFCondition handleSTORERequest(const T_ASC_PresentationContextID, DcmDataset* incoming, OFBool&,
                                   Uint16& status) override {
        std::unique_ptr<DcmDataset> ds(incoming);
        if (!ds) return DIMSE_NULLKEY;
        const detail::StoreResult r = detail::store_dataset(out, *ds, EXS_Unknown, &deferred);
        if (!r.error.empty()) std::fprintf(stderr, "planecast-fetch: %s\n", r.error.c_str());
        status = detail::dimse_status(r);
        if (sink && *sink) (*sink)(detail::stored_kind(r), r.bytes);
        return EC_Normal;
    }
};

class DimseSource : public detail::Source {
public:
    explicit DimseSource(const FetchOptions& o) : m_o(o) {
        configure(m_scu, o.from, o.aet, o.timeout_s);
        m_scu.out = o.out;
        m_scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel, basic_xfers());
        if (o.method == Method::Get) {
            m_scu.addPresentationContext(UID_GETStudyRootQueryRetrieveInformationModel,
                                         basic_xfers());
            for (const auto& sop : detail::storage_sop_classes())
                m_scu.addPresentationContext(sop.c_str(), of_list(detail::transfer_syntaxes()),
                                             ASC_SC_ROLE_SCP);
        } else {
            m_scu.addPresentationContext(UID_MOVEStudyRootQueryRetrieveInformationModel,
                                         basic_xfers());
            ListenOptions lo;
            lo.aet = o.aet;
            lo.port = o.move_port;
            lo.bind = (o.from.host == "127.0.0.1" || o.from.host == "localhost") ? "127.0.0.1"
                                                                                 : "0.0.0.0";
            lo.out = o.out;
            lo.allow = {o.from.aet};
            lo.on_study.clear();
            lo.timeout_s = o.timeout_s;
            lo.tls = o.tls;
            lo.on_instance = [this](Stored s, std::uintmax_t b) {
                if (m_sink && *m_sink) (*m_sink)(s, b);
            };
            m_listener = std::make_unique<Listener>(lo);
            m_listener->open();
            m_serve = std::thread([this] { m_listener->serve(); });
        }
        try {
            if (o.tls.enabled()) m_tls = detail::make_tls(o.tls, NET_REQUESTOR);
            connect(m_scu, o.from, m_tls.get());
        } catch (...) {
            stop_listener();
            throw;
        }
    }
    ~DimseSource() override {
        m_scu.releaseAssociation();
        stop_listener();
    }
    void stop_listener() {
        if (!m_listener) return;
        m_listener->stop();
        if (m_serve.joinable()) m_serve.join();
    }

    std::vector<std::string> find_studies(const FetchOptions& o) override {
        DcmDataset q;
        q.putAndInsertString(DCM_QueryRetrieveLevel, "STUDY");
        q.putAndInsertString(DCM_StudyInstanceUID, o.study_uid.c_str());
        q.putAndInsertString(DCM_AccessionNumber, o.accession.c_str());
        q.putAndInsertString(DCM_PatientID, o.patient_id.c_str());
        q.putAndInsertString(DCM_StudyDate, o.study_date.c_str());
        return find(q, DCM_StudyInstanceUID, "study", nullptr);
    }
    std::vector<detail::SeriesInfo> find_series(const std::string& study) override {
        DcmDataset q;
        q.putAndInsertString(DCM_QueryRetrieveLevel, "SERIES");
        q.putAndInsertString(DCM_StudyInstanceUID, study.c_str());
        q.putAndInsertString(DCM_SeriesInstanceUID, "");
        q.putAndInsertString(DCM_Modality, "");
        std::vector<std::string> modalities;
        const auto uids = find(q, DCM_SeriesInstanceUID, "series", &modalities);
        std::vector<detail::SeriesInfo> out;
        for (std::size_t i = 0; i < uids.size(); ++i) out.push_back({uids[i], modalities[i]});
        return out;
    }
    std::vector<std::string> find_instances(const std::string& study,
                                            const std::string& series) override {
        DcmDataset q;
        q.putAndInsertString(DCM_QueryRetrieveLevel, "IMAGE");
        q.putAndInsertString(DCM_StudyInstanceUID, study.c_str());
        q.putAndInsertString(DCM_SeriesInstanceUID, series.c_str());
        q.putAndInsertString(DCM_SOPInstanceUID, "");
        return find(q, DCM_SOPInstanceUID, "image", nullptr);
    }
    int retrieve(const std::string& study, const std::string& series,
                 const std::vector<std::string>& sops, const detail::Sink& sink) override {
        int failed = 0;
        m_scu.sink = &sink;
        m_sink = &sink;
        const auto one = [&](const std::string* sop) {
            DcmDataset q;
            q.putAndInsertString(DCM_QueryRetrieveLevel, sop ? "IMAGE" : "SERIES");
            q.putAndInsertString(DCM_StudyInstanceUID, study.c_str());
            q.putAndInsertString(DCM_SeriesInstanceUID, series.c_str());
            if (sop) q.putAndInsertString(DCM_SOPInstanceUID, sop->c_str());
            failed += request(q);
        };
        if (sops.empty()) one(nullptr);
        for (const auto& sop : sops) one(&sop);
        failed += m_scu.deferred.commit();  // C-GET: durable in one sync per series
        m_scu.sink = nullptr;
        m_sink = nullptr;
        return failed;
    }

private:
    std::vector<std::string> find(DcmDataset& q, const DcmTagKey& key, const char* level,
                                  std::vector<std::string>* modalities) {
        const auto pc =
            m_scu.findPresentationContextID(UID_FINDStudyRootQueryRetrieveInformationModel, "");
        if (pc == 0) throw Error(Errc::InputMissing, where(m_o.from) + " did not accept C-FIND");
        OFList<QRResponse*> responses;
        const OFCondition c = m_scu.sendFINDRequest(pc, &q, &responses);
        std::vector<std::string> uids;
        Uint16 final_status = 0;
        int invalid = 0;
        for (QRResponse* r : responses) {
            if (r->m_dataset) {
                OFString v, m;
                r->m_dataset->findAndGetOFString(key, v);
                r->m_dataset->findAndGetOFString(DCM_Modality, m);
                if (valid_uid(v.c_str())) {
                    uids.push_back(v.c_str());
                    if (modalities) modalities->push_back(m.c_str());
                } else {
                    ++invalid;
                }
            }
            if (!DICOM_PENDING_STATUS(r->m_status)) final_status = r->m_status;
            delete r;
        }
        if (c.bad())
            throw Error(Errc::InputMissing, std::string("C-FIND at ") + level + " level on " +
                                                where(m_o.from) + ": " + c.text());
        if (final_status != STATUS_Success)
            throw Error(Errc::InputMissing, std::string("C-FIND at ") + level + " level on " +
                                                where(m_o.from) + ": status " +
                                                status_hex(final_status));
        if (invalid)
            std::fprintf(stderr, "planecast-fetch: skipped %d %s UID(s) failing the UID grammar\n",
                         invalid, level);
        return uids;
    }
    int request(DcmDataset& q) {
        const bool get = m_o.method == Method::Get;
        const char* model = get ? UID_GETStudyRootQueryRetrieveInformationModel
                                : UID_MOVEStudyRootQueryRetrieveInformationModel;
        const auto pc = m_scu.findPresentationContextID(model, "");
        if (pc == 0)
            throw Error(Errc::InputMissing,
                        where(m_o.from) + " did not accept " + (get ? "C-GET" : "C-MOVE"));
        OFList<RetrieveResponse*> responses;
        const OFCondition c = get ? m_scu.sendCGETRequest(pc, &q, &responses)
                                  : m_scu.sendMOVERequest(pc, m_o.aet.c_str(), &q, &responses);
        int failed = 0;
        Uint16 final_status = 0;
        for (RetrieveResponse* r : responses) {
            if (!DICOM_PENDING_STATUS(r->m_status)) {
                final_status = r->m_status;
                failed = r->m_numberOfFailedSubops;
            }
            delete r;
        }
        const char* what = get ? "C-GET" : "C-MOVE";
        if (c.bad())
            throw Error(Errc::InputMissing,
                        std::string(what) + " from " + where(m_o.from) + ": " + c.text());
        if (final_status != STATUS_Success && failed == 0 && (final_status & 0xF000) != 0xB000)
            throw Error(Errc::InputMissing, std::string(what) + " from " + where(m_o.from) +
                                                ": status " + status_hex(final_status));
        return failed;
    }

    FetchOptions m_o;
    std::unique_ptr<DcmTransportLayer> m_tls;  // outlives m_scu's association
    GetScu m_scu;
    std::unique_ptr<Listener> m_listener;
    std::thread m_serve;
    const detail::Sink* m_sink = nullptr;
};

// Counts each instance's C-STORE response.
class SendScu : public DcmStorageSCU {
public:
    using DcmSCU::useSecureConnection;
    SendSummary summary;

protected:
    void notifySOPInstanceSent(const TransferEntry& e) override {
        if (e.RequestSent && e.ResponseStatusCode == STATUS_Success)
            ++summary.sent;
        else
            ++summary.failed;
    }
};

class EchoScu : public DcmSCU {
public:
    using DcmSCU::useSecureConnection;
};

}  // namespace

std::unique_ptr<detail::Source> detail::make_dimse_source(const FetchOptions& o) {
    return std::make_unique<DimseSource>(o);
}

bool echo(const Peer& to, const std::string& our_aet, int timeout_s, const Tls& tls) {
    const auto layer = tls.enabled() ? detail::make_tls(tls, NET_REQUESTOR) : nullptr;
    EchoScu scu;
    configure(scu, to, our_aet, timeout_s);
    scu.addPresentationContext(UID_VerificationSOPClass, basic_xfers());
    if (scu.initNetwork().bad()) return false;
    if (layer && scu.useSecureConnection(layer.get()).bad()) return false;
    if (scu.negotiateAssociation().bad()) return false;
    const bool ok = scu.sendECHORequest(0).good();
    scu.releaseAssociation();
    return ok;
}

SendSummary send_files(const Peer& to, const std::string& our_aet,
                       const std::vector<fs::path>& files, int timeout_s, const Tls& tls) {
    const auto layer = tls.enabled() ? detail::make_tls(tls, NET_REQUESTOR) : nullptr;
    SendScu scu;
    configure(scu, to, our_aet, timeout_s);
    for (const auto& f : files) {
        const OFCondition c = scu.addDicomFile(f.c_str(), ERM_fileOnly, OFFalse);
        if (c.bad()) throw Error(Errc::BadDicom, f.string() + ": cannot send: " + c.text());
    }
    if (files.empty()) return {};
    OFCondition c = scu.addPresentationContexts();
    if (c.bad()) throw Error(Errc::Internal, std::string("presentation contexts: ") + c.text());
    connect(scu, to, layer.get());
    c = scu.sendSOPInstances();
    scu.releaseAssociation();
    if (c.bad()) throw Error(Errc::WriteFailed, "C-STORE to " + where(to) + ": " + c.text());
    if (scu.summary.failed > 0)
        throw Error(Errc::WriteFailed, "C-STORE to " + where(to) + ": " +
                                           std::to_string(scu.summary.failed) + " of " +
                                           std::to_string(files.size()) + " refused");
    return scu.summary;
}

}  // namespace planecast::net
