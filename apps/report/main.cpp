// SPDX-License-Identifier: Apache-2.0 — apps/report/main.cpp: planecast-report, one command from
// a DICOM folder to a de-identified study report (docs/report.md).
#include <cstdio>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>
#include <planecast/report/options.hpp>
#include <planecast/report/report.hpp>

using planecast::Errc;
using planecast::Error;
namespace report = planecast::report;

int main(int argc, char** argv) {
    CLI::App cli{
        "Write a self-contained, de-identified study report (HTML, optional PDF and DICOM) for a "
        "DICOM folder: scan, import, resample, window montages, volume renders with both "
        "samplers, accuracy against time. Research use only.",
        "planecast-report"};
    report::ReportOptions o;
    std::string dicom_dir, out, dicom_out, region = "auto", steps = "1,0.5,0.25";
    int series = -1;
    bool no_bench = false, no_mask = false;
    cli.add_option("DICOM_DIR", dicom_dir, "folder of DICOM files (searched recursively)")
        ->required();
    cli.add_option("--out", out, "output folder (written atomically)")->required();
    cli.add_option("--region", region, "head, heart or auto (from the series' tags)")
        ->capture_default_str();
    cli.add_flag("--pdf", o.pdf, "also write report.pdf (headless Chromium)");
    cli.add_option("--dicom-out", dicom_out,
                   "folder for the renders as Secondary Capture and the PDF as Encapsulated PDF "
                   "(implies --pdf)");
    cli.add_flag("--force", o.force,
                 "write into an existing non-empty folder that is not a previous report (files "
                 "of the same names are replaced, others kept)");
    cli.add_flag("--show-phi", o.show_phi,
                 "show the patient identity in the report and copy it into the DICOM outputs")
        ->excludes(cli.add_flag("--deidentify", o.deidentify,
                                "DICOM outputs by the PS3.15 Basic Profile: new study UID"));
    cli.add_option("--series", series, "scan index of the series to report (default: largest CT)");
    cli.add_option("--study", o.study,
                   "the study to report when the folder holds several: KEY (PC-...) or "
                   "StudyInstanceUID");
    cli.add_option("--size", o.render_size, "volume render size in pixels")->capture_default_str();
    cli.add_option("--planes", o.montage_planes, "planes per window montage")
        ->capture_default_str();
    cli.add_option("--bench-size", o.bench_size, "bench image size in pixels")
        ->capture_default_str();
    cli.add_option("--bench-steps", steps, "bench steps in mm, comma separated")
        ->capture_default_str();
    cli.add_option("--bench-repeat", o.bench_repeat, "timed renders per bench point")
        ->capture_default_str();
    cli.add_flag("--no-bench", no_bench, "leave out the accuracy/time sweep");
    cli.add_flag("--no-mask", no_mask,
                 "render the volume as is (default: without the table and headrest, the body "
                 "mask of docs/report.md)");
    cli.add_option("--chromium", o.chromium,
                   "Chromium for the PDF: a name on PATH or a path (run directly, no shell)")
        ->capture_default_str();
    cli.add_option("--threads", o.threads, "threads (0 = all cores)")->capture_default_str();
    std::string send, send_aet = "PLANECAST", stow;
    cli.add_option("--send", send, "C-STORE the --dicom-out files to AET@HOST:PORT afterwards");
    cli.add_option("--stow", stow, "STOW-RS the --dicom-out files to this DICOMweb URL afterwards");
    cli.add_option("--send-aet", send_aet, "our AE title for --send")->capture_default_str();
    return planecast::app::run(cli, argc, argv, [&] {
        o.region = report::region_option(region);
        o.dicom_dir = dicom_dir;
        o.out_dir = out;
        if (!dicom_out.empty()) o.dicom_out = dicom_out;
        if (cli.count("--series") > 0) o.series = series;
        o.bench = !no_bench;
        o.body_mask = !no_mask;
        o.bench_steps = report::parse_bench_steps(steps);
        planecast::net::Peer peer;  // --send: checked before the (long) report is made
        if (!send.empty()) peer = planecast::net::parse_peer(send);
        if ((!send.empty() || !stow.empty()) && dicom_out.empty())
            throw Error(Errc::Usage, "--send and --stow need --dicom-out");
        if (o.deidentify && dicom_out.empty())
            throw Error(Errc::Usage, "--deidentify needs --dicom-out");
        const report::ReportResult res = report::make_report(o);
        // Summary on stdout: the key, never a patient attribute
        std::fputs(report::summary_text(res, out, dicom_out).c_str(), stdout);
        std::vector<std::filesystem::path> files;
        for (const auto& name : res.dicom_outputs) files.push_back(o.dicom_out.value() / name);
        if (!send.empty()) {
            const auto sent = planecast::net::send_files(peer, send_aet, files);
            std::printf("sent %d DICOM files to %s\n", sent.sent, send.c_str());
        }
        if (!stow.empty()) {
            const auto sent = planecast::net::stow_files(stow, files);
            std::printf("stored %d DICOM files with STOW-RS at %s\n", sent.sent, stow.c_str());
        }
        return 0;
    });
}
