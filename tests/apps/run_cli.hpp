// Runs the dsvio binary with arguments and captures exit code, stdout and stderr (for CLI tests).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/test_data.hpp"

namespace dsvio::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// args is passed to the shell after the binary: quote paths that may contain spaces.
inline CliResult runDsvio(const std::string& args, const std::string& scratch_name = "cli") {
  const auto dir = scratchDir("cli_io_" + scratch_name);
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(DSVIO_EXE) + " " + args + " >" + out.string() + " 2>" +
                          err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// `dsvio run --print-config` output without the "  # from: <origin>" line endings.
inline std::string withoutOrigins(const std::string& yaml) {
  std::istringstream in(yaml);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const size_t from = line.find("  # from: ");
    out += (from == std::string::npos ? line : line.substr(0, from)) + "\n";
  }
  return out;
}

// A usage or input error as every subcommand reports it: exit 1, one line on stderr
// ("dsvio: error: ..." naming `part`), nothing on stdout.
inline void expectOneLineError(const CliResult& r, const std::string& part) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("dsvio: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace dsvio::test
