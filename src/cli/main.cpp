// The fsdiff command line: a thin front end over libfsdiff.
// Exit codes: 0 success, 1 runtime or input error, 2 usage error,
// 130 interrupted (Ctrl-C; nothing is written).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>

#include "cli/inspect_command.h"
#include "cli/pattern_command.h"
#include "cli/render_command.h"
#include "fsdiff/error.h"
#include "fsdiff/version.h"

namespace {

std::atomic<bool> g_cancel{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_interrupt(int) {
    // A second Ctrl-C kills the process the ordinary way.
    g_cancel.store(true);
    std::signal(SIGINT, SIG_DFL);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"fsdiff: a path tracer for free-space diffraction", "fsdiff"};
    app.set_version_flag("--version", std::string("fsdiff ") + fsdiff::version_string());
    app.require_subcommand(1);
    fsdiff::cli::RenderOptions render_options;
    CLI::App* render = fsdiff::cli::add_render_command(app, render_options);
    fsdiff::cli::PatternOptions pattern_options;
    CLI::App* pattern = fsdiff::cli::add_pattern_command(app, pattern_options);
    fsdiff::cli::InspectOptions inspect_options;
    CLI::App* inspect = fsdiff::cli::add_inspect_command(app, inspect_options);

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --help-all, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "fsdiff: error: %s (see fsdiff --help)\n", e.what());
        return 2;
    }

    std::signal(SIGINT, on_interrupt);
    try {
        if (render->parsed())
            return fsdiff::cli::run_render(render_options, g_cancel);
        if (pattern->parsed())
            return fsdiff::cli::run_pattern(pattern_options, g_cancel);
        if (inspect->parsed())
            return fsdiff::cli::run_inspect(inspect_options);
        return 2;
    } catch (const fsdiff::Cancelled&) {
        std::fprintf(stderr, "\nfsdiff: interrupted; no output was written\n");
        return 130;
    } catch (const fsdiff::Error& e) {
        std::fprintf(stderr, "fsdiff: error: %s\n", e.what());
        return e.kind() == fsdiff::Error::Kind::Usage ? 2 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fsdiff: error: %s\n", e.what());
        return 1;
    }
}
