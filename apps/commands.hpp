// Subcommands of the dsvio CLI. Each cmd_<name>.cpp adds its CLI11 subcommand and, when that
// subcommand is chosen, stores in `action` the function main() runs; it returns the exit code.
// Apps decide exit codes: 0 success, 1 bad input or failed run, 2 usage error (CLI11).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace dsvio::app {

using CommandAction = std::function<int()>;

void addAblationCommand(CLI::App& app, CommandAction& action);  // cmd_ablation.cpp
void addCorruptCommand(CLI::App& app, CommandAction& action);   // cmd_corrupt.cpp
void addDemoCommand(CLI::App& app, CommandAction& action);      // cmd_demo.cpp
void addEvalCommand(CLI::App& app, CommandAction& action);      // cmd_eval.cpp
void addInfoCommand(CLI::App& app, CommandAction& action);      // cmd_info.cpp
void addRunCommand(CLI::App& app, CommandAction& action);       // cmd_run.cpp
void addSimCommand(CLI::App& app, CommandAction& action);       // cmd_sim.cpp
void addTrackCommand(CLI::App& app, CommandAction& action);     // cmd_track.cpp

}  // namespace dsvio::app
