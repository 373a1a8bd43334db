#pragma once
// The subcommands of the jamfarm program; each adds itself to the CLI11 app and
// runs from its callback. Errors are thrown as exceptions with a message that
// names what was wrong; main prints them and exits non-zero.
#include <CLI/CLI.hpp>

namespace jamfarm::app {

void add_bench_command(CLI::App& app);
void add_run_one_command(CLI::App& app);
void add_campaign_commands(CLI::App& app);

}  // namespace jamfarm::app
