// SPDX-License-Identifier: Apache-2.0 — net/src/tls.cpp: DIMSE over TLS with DCMTK's dcmtls.
#include "dcmtk_util.hpp"
#include <dcmtk/dcmtls/tlslayer.h>

#include <planecast/core/error.hpp>

namespace planecast::net::detail {

std::unique_ptr<DcmTransportLayer> make_tls(const Tls& tls, T_ASC_NetworkRole role) {
    auto layer = std::make_unique<DcmTLSTransportLayer>(role, nullptr, OFTrue);
    const auto check = [](OFCondition c, const std::string& what) {
        if (c.bad()) throw Error(Errc::Usage, what + ": " + c.text());
    };
    check(layer->setTLSProfile(TSP_Profile_BCP195), "TLS profile");
    check(layer->activateCipherSuites(), "TLS cipher suites");
    if (tls.cert.empty() != tls.key.empty())
        throw Error(Errc::Usage, "--tls-cert and --tls-key go together");
    if (!tls.cert.empty()) {
        check(layer->setPrivateKeyFile(tls.key.c_str(), DCF_Filetype_PEM), tls.key);
        check(layer->setCertificateFile(tls.cert.c_str(), DCF_Filetype_PEM), tls.cert);
        if (!layer->checkPrivateKeyMatchesCertificate())
            throw Error(Errc::Usage, tls.key + ": does not match " + tls.cert);
    } else if (role == NET_ACCEPTOR) {
        throw Error(Errc::Usage, "a TLS listener needs --tls-cert and --tls-key");
    }
    if (!tls.ca.empty()) {
        check(layer->addTrustedCertificateFile(tls.ca.c_str(), DCF_Filetype_PEM), tls.ca);
        layer->setCertificateVerification(DCV_requireCertificate);
    } else {
        layer->setCertificateVerification(DCV_ignoreCertificate);
    }
    return layer;
}

}  // namespace planecast::net::detail
