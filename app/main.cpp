// jamfarm: the one command-line program. Each subcommand lives in its own file.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"jamfarm: the jamming phase diagram of frictional grains"};
  app.require_subcommand(1);
  app.set_version_flag("--version", JAMFARM_VERSION);
  jamfarm::app::add_bench_command(app);
  jamfarm::app::add_run_one_command(app);
  jamfarm::app::add_campaign_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "jamfarm: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
