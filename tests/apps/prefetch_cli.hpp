// What the prefetch CLI tests share: a run's TUM bytes at a given read-ahead depth.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"

namespace dsvio::test {

// The TUM file of `dsvio run ARGS --prefetch DEPTH`.
inline std::string runWithPrefetch(const std::string& args, int depth,
                                   const std::filesystem::path& dir) {
  const std::filesystem::path traj = dir / ("traj_p" + std::to_string(depth) + ".txt");
  const std::filesystem::path json = dir / ("stats_p" + std::to_string(depth) + ".json");
  const CliResult r = runDsvio(args + " --prefetch " + std::to_string(depth) + " --output '" +
                                   traj.string() + "' --json '" + json.string() + "'",
                               dir.filename().string() + std::to_string(depth));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j.at("prefetch").get<int>(), depth);
  return slurp(traj);
}

}  // namespace dsvio::test
