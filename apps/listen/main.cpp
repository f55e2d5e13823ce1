// SPDX-License-Identifier: Apache-2.0 — apps/listen/main.cpp: planecast-listen, a storage SCP
// writing DIR/<study>/<series>/<SOP UID>.dcm, success only once on disk (docs/net.md).
#include <csignal>
#include <cstdio>
#include <sstream>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/net/net.hpp>

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{
        "Receive DICOM instances (C-STORE) into DIR/<study>/<series>/<SOP UID>.dcm; "
        "--on-study runs once a study has been idle. SIGINT/SIGTERM stop it.",
        "planecast-listen"};
    namespace net = planecast::net;
    net::ListenOptions o;
    std::string out, allow;
    bool json = false;
    cli.add_option("--aet", o.aet, "our AE title")->required();
    cli.add_option("--port", o.port, "TCP port (0 = any free port, printed)")->required();
    cli.add_option("--out", out, "output folder DIR")->required();
    cli.add_option("--bind", o.bind, "IPv4 address to listen on")->capture_default_str();
    cli.add_option("--allow", allow, "calling AE titles accepted, comma separated (default: any)");
    cli.add_option("--on-study", o.on_study,
                   "shell command line (sh -c, by design) run for each complete study; "
                   "{study_dir} becomes the study folder, already quoted: do not quote it");
    cli.add_option("--idle", o.idle_s, "seconds without instances that complete a study")
        ->capture_default_str();
    cli.add_option("--max-associations", o.max_associations, "simultaneous associations")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    cli.add_option("--tls-cert", o.tls.cert, "TLS: our certificate (PEM)");
    cli.add_option("--tls-key", o.tls.key, "TLS: our private key (PEM, unencrypted)");
    cli.add_option("--tls-ca", o.tls.ca,
                   "TLS: trusted CA certificate (PEM); peers must present one it signed");
    cli.add_option("--timeout", o.timeout_s, "network timeout in seconds")->capture_default_str();
    cli.add_flag("--json", json, "print a JSON summary on stdout at exit");
    return planecast::app::run(cli, argc, argv, [&] {
        std::stringstream ss(allow);
        for (std::string a; std::getline(ss, a, ',');)
            if (!a.empty()) o.allow.push_back(a);
        o.out = out;
        o.log_stores = true;
        std::signal(SIGINT, on_signal);
        std::signal(SIGTERM, on_signal);
        std::signal(SIGPIPE, SIG_IGN);
        net::Listener listener(o);
        const int port = listener.open();
        std::fprintf(stderr, "planecast-listen: %s listening on %s:%d\n", o.aet.c_str(),
                     o.bind.c_str(), port);
        listener.serve(&g_stop);
        const net::ListenStats s = listener.stats();
        if (json)
            std::printf(
                "{\"associations\": %llu, \"refused\": %llu, \"stored\": %llu, "
                "\"duplicates\": %llu, \"failed\": %llu, \"bytes\": %llu, "
                "\"on_study_runs\": %llu, \"on_study_failures\": %llu}\n",
                (unsigned long long)s.associations, (unsigned long long)s.refused,
                (unsigned long long)s.stored, (unsigned long long)s.duplicates,
                (unsigned long long)s.failed, (unsigned long long)s.bytes,
                (unsigned long long)s.on_study_runs, (unsigned long long)s.on_study_failures);
        std::fprintf(stderr, "planecast-listen: %llu stored, %llu duplicates, %llu failed\n",
                     (unsigned long long)s.stored, (unsigned long long)s.duplicates,
                     (unsigned long long)s.failed);
        return 0;
    });
}
