// dsvio: stereo visual-inertial odometry (DS-VIO) command-line tool, git-style subcommands.
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "bag_input.hpp"
#include "commands.hpp"
#include "core/log.hpp"

#ifdef DSVIO_BAG_HELPER
namespace {

// This dsvio has no ROS1 in it (so that runs on folders map no ROS libraries); a command that reads
// or writes a ROS1 bag is handed, unchanged, to the dsvio-bag built beside it (ROS 2 bags are read
// here). Returns only when there is no ROS1 bag argument or no helper (then the command reports
// that ROS1 bags are unsupported).
void execBagHelperIfNeeded(char** argv) {
  bool bag = false;
  for (char** a = argv + 1; *a != nullptr; ++a) {
    const char* value = nullptr;
    if (std::strcmp(*a, "--bag") == 0) value = a[1] != nullptr ? a[1] : "";
    if (std::strncmp(*a, "--bag=", 6) == 0) value = *a + 6;
    bag = bag || (value != nullptr && !dsvio::app::isRos2Bag(value));
  }
  if (!bag) return;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return;
  const std::string helper = (self.parent_path() / DSVIO_BAG_HELPER).string();
  if (access(helper.c_str(), X_OK) != 0) return;
  execv(helper.c_str(), argv);
  std::cerr << "dsvio: error: cannot run " << helper << ": " << std::strerror(errno) << "\n";
  std::exit(1);
}

}  // namespace
#endif

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // Per-frame buffers (image pyramids, the update's matrices) come back from the heap instead of
  // fresh mmap'd pages: until glibc's adaptive threshold has risen, the first frames pay a page
  // fault per page of each, 2-4x a frame's CPU time (the latency tail). Peak RSS is the
  // same (what is freed is reused).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
#ifdef DSVIO_BAG_HELPER
  execBagHelperIfNeeded(argv);
#endif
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
