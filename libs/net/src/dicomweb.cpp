// SPDX-License-Identifier: Apache-2.0 — net/src/dicomweb.cpp: QIDO-RS to find, WADO-RS to
// retrieve (libcurl), with a streaming multipart/related parser: each part is stored as soon as
// its closing boundary arrives, so memory stays at about one instance.
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string_view>

#include "dcmtk_util.hpp"
#include "multipart.hpp"
#include "source.hpp"
#include <curl/curl.h>
#include <dcmtk/dcmdata/dcistrmb.h>
#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net {

namespace {

struct Curl {
    CURL* h = nullptr;
    Curl() {
        static std::once_flag once;
        std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
        h = curl_easy_init();
        if (!h) throw Error(Errc::Internal, "curl_easy_init failed");
    }
    ~Curl() { curl_easy_cleanup(h); }
    Curl(const Curl&) = delete;
    Curl& operator=(const Curl&) = delete;
    std::string escape(const std::string& s) {
        char* e = curl_easy_escape(h, s.c_str(), static_cast<int>(s.size()));
        std::string out = e ? e : "";
        curl_free(e);
        return out;
    }
};

class WebSource : public detail::Source {
public:
    explicit WebSource(const FetchOptions& o) : m_o(o), m_base(o.dicomweb) {
        while (!m_base.empty() && m_base.back() == '/') m_base.pop_back();
    }
    std::vector<std::string> find_studies(const FetchOptions& o) override {
        std::string q = "/studies?includefield=0020000D";
        const auto add = [&](const char* key, const std::string& v) {
            if (!v.empty()) q += std::string("&") + key + "=" + m_curl.escape(v);
        };
        add("StudyInstanceUID", o.study_uid);
        add("AccessionNumber", o.accession);
        add("PatientID", o.patient_id);
        add("StudyDate", o.study_date);
        return uids(qido(q), "0020000D", "study", nullptr);
    }
    std::vector<detail::SeriesInfo> find_series(const std::string& study) override {
        std::vector<std::string> mods;
        const auto u = uids(qido("/studies/" + study + "/series"), "0020000E", "series", &mods);
        std::vector<detail::SeriesInfo> out;
        for (std::size_t i = 0; i < u.size(); ++i) out.push_back({u[i], mods[i]});
        return out;
    }
    std::vector<std::string> find_instances(const std::string& study,
                                            const std::string& series) override {
        return uids(qido("/studies/" + study + "/series/" + series + "/instances"), "00080018",
                    "image", nullptr);
    }
    int retrieve(const std::string& study, const std::string& series,
                 const std::vector<std::string>& sops, const detail::Sink& sink) override {
        const std::string path = "/studies/" + study + "/series/" + series;
        int failed = 0;
        if (sops.empty()) failed += wado(path, sink);
        for (const auto& sop : sops) failed += wado(path + "/instances/" + sop, sink);
        return failed + m_deferred.commit();
    }

private:
    struct Response {
        long status = 0;
        std::string content_type, body;
    };

    // GET base+path; `body` receives the data unless `stream` is given.
    Response get(const std::string& path, const char* accept,
                 const std::function<void(const char*, std::size_t, const std::string&)>* stream) {
        Response r;
        const std::string url = m_base + path;
        CURL* h = m_curl.h;
        curl_easy_reset(h);
        curl_slist* headers =
            curl_slist_append(nullptr, (std::string("Accept: ") + accept).c_str());
        struct Ctx {
            Response* r;
            const std::function<void(const char*, std::size_t, const std::string&)>* stream;
            CURL* h;
        } ctx{&r, stream, h};
        curl_easy_setopt(h, CURLOPT_URL, url.c_str());
        curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
        curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT, static_cast<long>(m_o.timeout_s));
        curl_easy_setopt(h, CURLOPT_LOW_SPEED_LIMIT, 1L);
        curl_easy_setopt(h, CURLOPT_LOW_SPEED_TIME, static_cast<long>(m_o.timeout_s));
        curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);
        curl_easy_setopt(h, CURLOPT_WRITEDATA, &ctx);
        curl_easy_setopt(
            h, CURLOPT_WRITEFUNCTION, +[](char* p, std::size_t, std::size_t n, void* u) {
                auto* c = static_cast<Ctx*>(u);
                if (c->stream) {
                    if (c->r->content_type.empty()) {
                        char* ct = nullptr;
                        curl_easy_getinfo(c->h, CURLINFO_CONTENT_TYPE, &ct);
                        c->r->content_type = ct ? ct : "?";
                    }
                    try {
                        (*c->stream)(p, n, c->r->content_type);
                    } catch (...) {
                        return std::size_t{0};
                    }
                } else {
                    c->r->body.append(p, n);
                }
                return n;
            });
        const CURLcode rc = curl_easy_perform(h);
        curl_slist_free_all(headers);
        curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &r.status);
        if (rc != CURLE_OK && !(rc == CURLE_WRITE_ERROR && r.status >= 400))
            throw Error(Errc::InputMissing, url + ": " + curl_easy_strerror(rc));
        if (r.status >= 400)
            throw Error(Errc::InputMissing, url + ": HTTP " + std::to_string(r.status));
        return r;
    }

    nlohmann::json qido(const std::string& path) {
        const Response r = get(path, "application/dicom+json", nullptr);
        if (r.status == 204 || r.body.empty()) return nlohmann::json::array();
        auto j = nlohmann::json::parse(r.body, nullptr, false);
        if (!j.is_array())
            throw Error(Errc::InputMissing, m_base + path + ": QIDO-RS answer is not a JSON array");
        return j;
    }

    std::vector<std::string> uids(const nlohmann::json& arr, const char* tag, const char* level,
                                  std::vector<std::string>* modalities) {
        std::vector<std::string> out;
        int invalid = 0;
        const auto value = [](const nlohmann::json& obj, const char* t) -> std::string {
            const auto it = obj.find(t);
            if (it == obj.end() || !it->is_object()) return {};
            const auto v = it->find("Value");
            if (v == it->end() || !v->is_array() || v->empty() || !(*v)[0].is_string()) return {};
            return (*v)[0].get<std::string>();
        };
        for (const auto& obj : arr) {
            if (!obj.is_object()) continue;
            const std::string uid = value(obj, tag);
            if (!valid_uid(uid)) {
                ++invalid;
                continue;
            }
            out.push_back(uid);
            if (modalities) modalities->push_back(value(obj, "00080060"));
        }
        if (invalid)
            std::fprintf(stderr, "planecast-fetch: skipped %d %s UID(s) failing the UID grammar\n",
                         invalid, level);
        return out;
    }

    int wado(const std::string& path, const detail::Sink& sink) {
        detail::Multipart mp;
        int failed = 0;
        mp.on_part = [&](std::string_view part) {
            DcmInputBufferStream in;
            in.setBuffer(part.data(), static_cast<offile_off_t>(part.size()));
            in.setEos();
            DcmFileFormat ff;
            ff.transferInit();
            const OFCondition c = ff.read(in, EXS_Unknown, EGL_noChange, DCM_MaxReadLength);
            ff.transferEnd();
            if (c.bad()) {
                ++failed;
                std::fprintf(stderr, "planecast-fetch: %s: a part is not DICOM: %s\n", path.c_str(),
                             c.text());
                sink(Stored::Refused, 0);
                return;
            }
            const detail::StoreResult r =
                detail::store_dataset(m_o.out, *ff.getDataset(), EXS_Unknown, &m_deferred);
            if (!r.error.empty()) std::fprintf(stderr, "planecast-fetch: %s\n", r.error.c_str());
            if (r.outcome == detail::StoreOutcome::Failed ||
                r.outcome == detail::StoreOutcome::Invalid)
                ++failed;
            sink(detail::stored_kind(r), r.bytes);
        };
        const std::function<void(const char*, std::size_t, const std::string&)> stream =
            [&](const char* p, std::size_t n, const std::string& ct) {
                if (!mp.has_boundary()) {
                    const std::string b = detail::boundary_of(ct);
                    if (b.empty()) throw Error(Errc::InputMissing, "no multipart boundary");
                    mp.set_boundary(b);
                }
                mp.feed(p, n);
            };
        get(path, "multipart/related; type=\"application/dicom\"", &stream);
        if (!mp.complete())
            throw Error(Errc::InputMissing,
                        m_base + path + ": WADO-RS answer ended before its closing boundary");
        return failed;
    }

    FetchOptions m_o;
    std::string m_base;
    Curl m_curl;
    detail::Deferred m_deferred;
};

}  // namespace

SendSummary stow_files(const std::string& url_in, const std::vector<std::filesystem::path>& files,
                       int timeout_s) {
    if (files.empty()) return {};
    std::string url = url_in;
    while (!url.empty() && url.back() == '/') url.pop_back();
    url += "/studies";
    // The boundary must not occur in any part; a long random-looking token checked against them.
    std::string boundary = "planecast-stow-boundary-7f3e9c1d5b2a4860";
    std::string body;
    for (const auto& f : files) {
        std::ifstream in(f, std::ios::binary);
        if (!in) throw Error(Errc::InputMissing, f.string() + ": cannot read");
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string data = ss.str();
        if (data.find(boundary) != std::string::npos)
            throw Error(Errc::Internal, f.string() + ": contains the multipart boundary");
        body += "--" + boundary + "\r\nContent-Type: application/dicom\r\n\r\n" + data + "\r\n";
    }
    body += "--" + boundary + "--\r\n";
    Curl curl;
    CURL* h = curl.h;
    const std::string ct =
        "Content-Type: multipart/related; type=\"application/dicom\"; boundary=" + boundary;
    curl_slist* headers = curl_slist_append(nullptr, ct.c_str());
    headers = curl_slist_append(headers, "Accept: application/dicom+json");
    std::string answer;
    curl_easy_setopt(h, CURLOPT_URL, url.c_str());
    curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(h, CURLOPT_POST, 1L);
    curl_easy_setopt(h, CURLOPT_POSTFIELDS, body.data());
    curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
    curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT, static_cast<long>(timeout_s));
    curl_easy_setopt(h, CURLOPT_TIMEOUT, static_cast<long>(timeout_s) * 10);
    curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(h, CURLOPT_WRITEDATA, &answer);
    curl_easy_setopt(
        h, CURLOPT_WRITEFUNCTION, +[](char* p, std::size_t, std::size_t n, void* u) {
            static_cast<std::string*>(u)->append(p, n);
            return n;
        });
    const CURLcode rc = curl_easy_perform(h);
    curl_slist_free_all(headers);
    long status = 0;
    curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
    if (rc != CURLE_OK) throw Error(Errc::InputMissing, url + ": " + curl_easy_strerror(rc));
    // 200: all stored; 202: some failed (FailedSOPSequence 00081198); 4xx/5xx: refused
    int failed = 0;
    const auto j = nlohmann::json::parse(answer, nullptr, false);
    if (j.is_object() && j.contains("00081198") && j["00081198"].contains("Value"))
        failed = static_cast<int>(j["00081198"]["Value"].size());
    if (status != 200 || failed > 0)
        throw Error(Errc::WriteFailed,
                    url + ": STOW-RS answered HTTP " + std::to_string(status) +
                        (failed ? ", " + std::to_string(failed) + " failed" : ""));
    return {static_cast<int>(files.size()), 0};
}

std::unique_ptr<detail::Source> detail::make_dicomweb_source(const FetchOptions& o) {
    return std::make_unique<WebSource>(o);
}

}  // namespace planecast::net
