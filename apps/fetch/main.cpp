// SPDX-License-Identifier: Apache-2.0 — apps/fetch/main.cpp: planecast-fetch, a study from an
// archive (C-FIND + C-GET/C-MOVE, or QIDO-RS + WADO-RS) into DIR/<study>/<series>/ (docs/net.md).
#include <cstdio>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/net/net.hpp>

int main(int argc, char** argv) {
    CLI::App cli{
        "Fetch studies from a DICOM archive into DIR/<study>/<series>/<SOP UID>.dcm; "
        "instances already present are skipped. No patient attribute is printed.",
        "planecast-fetch"};
    namespace net = planecast::net;
    net::FetchOptions o;
    std::string from, method = "get", out;
    bool json = false, quiet = false;
    auto* dimse = cli.add_option("--from", from, "archive as AET@HOST:PORT (DIMSE)");
    auto* web = cli.add_option("--dicomweb", o.dicomweb, "DICOMweb base URL (QIDO-RS/WADO-RS)");
    dimse->excludes(web);
    cli.add_option("--aet", o.aet, "our AE title (and C-MOVE destination)")->capture_default_str();
    cli.add_option("--study", o.study_uid, "StudyInstanceUID");
    cli.add_option("--accession", o.accession, "AccessionNumber");
    cli.add_option("--patient-id", o.patient_id, "PatientID (never printed)");
    cli.add_option("--study-date", o.study_date, "StudyDate or range YYYYMMDD-YYYYMMDD");
    cli.add_option("--modality", o.modality, "only series of this modality, e.g. CT");
    cli.add_option("--out", out, "output folder DIR")->required();
    cli.add_option("--method", method, "get or move (DIMSE)")
        ->check(CLI::IsMember({"get", "move"}))
        ->capture_default_str();
    cli.add_option("--port", o.move_port, "port of our storage SCP for --method move");
    cli.add_option("--tls-cert", o.tls.cert, "TLS: our certificate (PEM)");
    cli.add_option("--tls-key", o.tls.key, "TLS: our private key (PEM, unencrypted)");
    cli.add_option("--tls-ca", o.tls.ca,
                   "TLS: trusted CA certificate (PEM); peers must present one it signed");
    cli.add_option("--timeout", o.timeout_s, "network timeout in seconds")->capture_default_str();
    cli.add_flag("--json", json, "print a JSON summary on stdout");
    cli.add_flag("--quiet", quiet, "no progress lines on stderr");
    return planecast::app::run(cli, argc, argv, [&] {
        using planecast::Errc;
        using planecast::Error;
        if (from.empty() && o.dicomweb.empty())
            throw Error(Errc::Usage, "one of --from or --dicomweb is required");
        if (!from.empty()) o.from = net::parse_peer(from);
        o.method = method == "move" ? net::Method::Move : net::Method::Get;
        if (o.method == net::Method::Move && o.move_port <= 0)
            throw Error(Errc::Usage, "--method move needs --port P");
        o.out = out;
        o.progress = !quiet;
        const net::FetchSummary s = net::fetch(o);
        if (json) {
            std::fputs(net::to_json(s).c_str(), stdout);
        } else {
            std::printf(
                "%d studies, %d series: %d instances received, %d already present, "
                "%d failed, %.1f MB in %.2f s\n",
                s.studies, s.series, s.instances_received, s.instances_skipped, s.failures,
                static_cast<double>(s.bytes) / 1e6, s.seconds);
        }
        const int missing = s.instances_found - s.instances_received - s.instances_skipped;
        if (s.failures > 0 || missing > 0)
            throw Error(Errc::InputMissing, std::to_string(s.failures) + " instances failed, " +
                                                std::to_string(missing > 0 ? missing : 0) +
                                                " missing after the retrieve");
        return 0;
    });
}
