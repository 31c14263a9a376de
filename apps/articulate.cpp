// The `articulate` command line. Subcommands are registered here, in one place; their work is
// done in apps/commands/, which never sees CLI11.
#include <exception>
#include <functional>
#include <iostream>

#include <CLI/CLI.hpp>

#include "articulate/core/error.hpp"
#include "commands/commands.hpp"

namespace {

using Action = std::function<int()>;
using namespace articulate::cli;

void add_info(CLI::App& app, Action& action) {
    auto opts = std::make_shared<InfoOptions>();
    auto* cmd = app.add_subcommand(
        "info", "Print what a sequence folder, TUM RGB-D folder, video or trajectory log holds");
    cmd->add_option("input", opts->input, "sequence folder, TUM folder, video file or .log file")
        ->required();
    cmd->add_option("--json", opts->json_out, "also write the summary as JSON to this file");
    cmd->callback([&action, opts] { action = [opts] { return run_info(*opts); }; });
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"articulate: interactive perception of articulated objects.\n"
                 "Finds rigid bodies in RGB-D or RGB video, tracks them and infers the joints "
                 "between them.",
                 "articulate"};
    app.set_version_flag("--version", std::string("articulate ") + ARTICULATE_VERSION);
    app.require_subcommand(1);
    app.fallthrough();

    Action action;
    add_info(app, action);

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help, --version
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        return action ? action() : 2;
    } catch (const articulate::InputError& e) {
        std::cerr << "articulate: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "articulate: failed: " << e.what() << "\n";
        return 1;
    }
}
