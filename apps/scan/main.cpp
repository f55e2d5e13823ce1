// SPDX-License-Identifier: Apache-2.0 — apps/scan/main.cpp: planecast-scan DIR [--json]: one row
// per series and one line per skipped file, no PHI. Flags and exit codes: docs/dicom.md.
#include <cstdio>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>

int main(int argc, char** argv) {
    CLI::App cli{"List the DICOM series in a folder: geometry, transfer syntaxes, warnings.",
                 "planecast-scan"};
    std::string dir;
    bool json = false;
    int threads = 0;
    cli.add_option("DIR", dir, "folder (searched recursively) or one file")->required();
    cli.add_flag("--json", json, "print a JSON document instead of the table");
    cli.add_option("--threads", threads, "header-reading threads (0 = all cores)");
    return planecast::app::run(cli, argc, argv, [&] {
        namespace dicom = planecast::dicom;
        dicom::ScanReport report;
        const auto series = dicom::scan(dir, report, {threads});
        const std::string text =
            json ? dicom::scan_json(series, report) : dicom::scan_table(series, report);
        std::fputs(text.c_str(), stdout);
        if (series.empty() && report.files_seen == 0)
            throw planecast::Error(planecast::Errc::InputMissing, dir + ": no files found");
        return 0;
    });
}
