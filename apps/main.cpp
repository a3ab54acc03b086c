// dsvio: stereo visual-inertial odometry (DS-VIO) command-line tool, git-style subcommands.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "core/log.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dsvio: stereo visual-inertial odometry (DS-VIO dual-stage EKF)"};
  app.require_subcommand(1);
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages to stderr");
  app.add_flag("-q,--quiet", quiet, "Log errors only");

  dsvio::app::CommandAction action;
  // Subcommands register here, one line each.
  dsvio::app::addAblationCommand(app, action);
  dsvio::app::addCorruptCommand(app, action);
  dsvio::app::addDemoCommand(app, action);
  dsvio::app::addEvalCommand(app, action);
  dsvio::app::addInfoCommand(app, action);
  dsvio::app::addRunCommand(app, action);
  dsvio::app::addSimCommand(app, action);
  dsvio::app::addTrackCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help/--version print and succeed; every real usage error exits 2 (CLI11's own codes vary).
    return app.exit(e) == 0 ? 0 : 2;
  }
  dsvio::setLogLevel(verbose ? dsvio::LogLevel::kDebug
                             : (quiet ? dsvio::LogLevel::kError : dsvio::LogLevel::kInfo));
  try {
    return action ? action() : 2;
  } catch (const std::exception& e) {  // last line of defence: report, never crash
    std::cerr << "dsvio: error: " << e.what() << "\n";
    return 1;
  }
}
