// SPDX-License-Identifier: Apache-2.0 — planecast/app/app.hpp: the one main() wrapper every app
// uses: CLI11 parsing, --help (exit 0), one-line errors, documented exit codes (docs/apps.md).
#pragma once

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include <planecast/core/error.hpp>

namespace planecast::app {

/// Parses argv into `cli`, then runs `body()`; returns the process exit code. Errors print
/// "NAME: message" on one line to stderr. A usage error also prints a hint to --help.
template <class Body>
int run(CLI::App& cli, int argc, char** argv, Body&& body) {
    const std::string name = cli.get_name();
    try {
        try {
            cli.parse(argc, argv);
        } catch (const CLI::CallForHelp&) {
            std::fputs(cli.help().c_str(), stdout);
            return 0;
        } catch (const CLI::ParseError& e) {
            std::fprintf(stderr, "%s: %s (see --help)\n", name.c_str(), e.what());
            return static_cast<int>(Errc::Usage);
        }
        return body();
    } catch (const Error& e) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
        return static_cast<int>(e.code());
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "%s: out of memory\n", name.c_str());
        return static_cast<int>(Errc::LimitExceeded);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: internal error: %s\n", name.c_str(), e.what());
        return static_cast<int>(Errc::Internal);
    }
}

}  // namespace planecast::app
