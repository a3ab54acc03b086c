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
  dsvio::app::addEvalCommand(app, action);

  CLI11_PARSE(app, argc, argv);
  dsvio::setLogLevel(verbose ? dsvio::LogLevel::kDebug
                             : (quiet ? dsvio::LogLevel::kError : dsvio::LogLevel::kInfo));
  try {
    return action ? action() : 2;
  } catch (const std::exception& e) {  // last line of defence: report, never crash
    std::cerr << "dsvio: error: " << e.what() << "\n";
    return 1;
  }
}
