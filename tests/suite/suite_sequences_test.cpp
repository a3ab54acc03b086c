// Which sub-folders of a --replay-dir become sequences, of which kind, cached where; and the
// up-front checks of other systems' trajectory folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/test_data.hpp"
#include "suite/suite_run.hpp"
#include "suite/suite_sequences.hpp"

namespace dsvio::suite {
namespace {
namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text = "") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(SuiteSequences, ReplayDirTakesSensorSetsAndUsesImageFoldersAsTheyAre) {
  const fs::path root = test::scratchDir("suite_replay_dir");
  const fs::path dir = root / "sets";
  fs::create_directories(dir / "V2_01_easy" / "mav0" / "imu0");  // a sensor set: replayed
  touch(dir / "MH_01" / "mav0" / "cam0" / "data" / "1.png");     // holds images: as it is
  fs::create_directories(dir / "V1_03.partial" / "mav0");        // an unfinished render
  fs::create_directories(dir / "notes");                         // not a sensor set
  touch(dir / "render.log");
  auto seqs = replaySequences(dir, 7, SuiteInit::kOwn, root / "work");
  ASSERT_TRUE(seqs.isOk()) << seqs.message();
  ASSERT_EQ(seqs->size(), 2u);
  const SuiteSequence& mh = (*seqs)[0];
  const SuiteSequence& v2 = (*seqs)[1];
  EXPECT_EQ(mh.name, "MH_01");
  EXPECT_EQ(mh.key, "MH_01");
  EXPECT_EQ(mh.kind, SequenceKind::kRecorded);
  EXPECT_EQ(mh.dir, dir / "MH_01");
  EXPECT_EQ(v2.name, "V2_01_easy");
  EXPECT_EQ(v2.kind, SequenceKind::kReplay);
  EXPECT_EQ(v2.source, dir / "V2_01_easy");
  EXPECT_EQ(v2.dir, root / "work" / "V2_01_easy_replay_seed7");
  EXPECT_EQ(v2.seed, 7u);
  EXPECT_EQ(v2.init, SuiteInit::kOwn);
  // A recorded folder needs no rendering.
  EXPECT_TRUE(prepareSequence(mh).isOk());
  EXPECT_FALSE(fs::exists(root / "work"));
}

TEST(SuiteSequences, ReplayDirErrorsNameTheFolder) {
  const fs::path root = test::scratchDir("suite_replay_dir_bad");
  auto missing = replaySequences(root / "nope", 1, SuiteInit::kOwn, root / "work");
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.message(), (root / "nope").string() + ": not a folder");
  fs::create_directories(root / "empty" / "a");
  auto empty = replaySequences(root / "empty", 1, SuiteInit::kOwn, root / "work");
  ASSERT_FALSE(empty.isOk());
  EXPECT_NE(empty.message().find((root / "empty").string() + ": no EuRoC sensor set"),
            std::string::npos)
      << empty.message();
}

TEST(SuiteSequences, SimulatedSequencesAreNamedAndCachedPerTrajectoryDurationAndSeed) {
  const auto seqs = simulatedSequences({"/t/euroc_MH_01.txt", "/t/b.txt"}, 2, 7.5, "/w");
  ASSERT_EQ(seqs.size(), 4u);
  EXPECT_EQ(seqs[1].name, "euroc_MH_01_s1");
  EXPECT_EQ(seqs[1].dir, fs::path("/w/euroc_MH_01_7.5s_seed1"));
  EXPECT_EQ(seqs[2].name, "b_s0");
  EXPECT_EQ(seqs[2].init, SuiteInit::kGroundTruth);
}

TEST(SuiteEstimates, BadFoldersAndFilesFailUpFront) {
  const fs::path root = test::scratchDir("suite_estimates_bad");
  SuiteSequence s;
  s.key = "V1_03";
  const std::vector<SuiteSequence> seqs{s};
  auto missing = loadEstimates({{"ov", root / "none"}}, seqs);
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.message(), (root / "none").string() + ": --estimates ov: not a folder");
  fs::create_directories(root / "other");
  touch(root / "other" / "V2_01.txt", "0 0 0 0 0 0 0 1\n");
  auto unnamed = loadEstimates({{"ov", root / "other"}}, seqs);
  ASSERT_FALSE(unnamed.isOk());
  EXPECT_NE(unnamed.message().find("no trajectory named after a sequence"), std::string::npos);
  EXPECT_NE(unnamed.message().find((root / "other" / "V1_03.txt").string()), std::string::npos);
  touch(root / "bad" / "V1_03.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n");
  auto bad = loadEstimates({{"ov", root / "bad"}}, seqs);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.message().rfind((root / "bad" / "V1_03.txt").string(), 0), 0u) << bad.message();
  touch(root / "good" / "V1_03.tum", "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n");
  auto good = loadEstimates({{"ov", root / "good"}}, seqs);
  ASSERT_TRUE(good.isOk()) << good.message();
  ASSERT_EQ((*good)[0][0].size(), 2u);
  EXPECT_EQ((*good)[0][0][1].pose.p_IinG.x(), 1.0);
}

TEST(SuiteConfigurations, GridAndSelection) {
  pipeline::OdometryConfig base, dsvio;
  dsvio.init = pipeline::InitMode::kAuto;
  const auto all = ablationConfigurations(base, dsvio);
  ASSERT_EQ(all.size(), 7u);
  EXPECT_TRUE(all[0].baseline);
  EXPECT_EQ(all[2].name, "dsvio off/keyframe");
  EXPECT_EQ(all[2].config.msckf.clone_policy, estimator::ClonePolicyKind::kKeyframe);
  EXPECT_EQ(all[2].config.init, pipeline::InitMode::kAuto);
  EXPECT_EQ(all[5].config.attitude.mode, pipeline::AttitudeMode::kJoint);
  auto picked = selectConfigurations(all, {"dsvio off/keyframe", "smsckf"});
  ASSERT_TRUE(picked.isOk());
  EXPECT_EQ((*picked)[0].name, "dsvio off/keyframe");
  EXPECT_EQ((*picked)[1].name, "smsckf");
  auto unknown = selectConfigurations(all, {"vins"});
  ASSERT_FALSE(unknown.isOk());
  EXPECT_NE(unknown.message().find("unknown configuration 'vins' (known: smsckf, dsvio off/"),
            std::string::npos)
      << unknown.message();
  EXPECT_FALSE(selectConfigurations(all, {"smsckf", "smsckf"}).isOk());
}

// Without arguments the grid is built from pipeline's presets; "dsvio" names the dsvio preset's
// row.
TEST(SuiteConfigurations, FromThePresets) {
  const auto all = ablationConfigurations();
  ASSERT_EQ(all.size(), 7u);
  EXPECT_EQ(all[0].config.init, pipeline::InitMode::kStatic);
  auto picked = selectConfigurations(all, {"dsvio"});
  ASSERT_TRUE(picked.isOk()) << picked.message();
  EXPECT_EQ((*picked)[0].name, dsvioPresetName());
  EXPECT_EQ((*picked)[0].name, "dsvio off/keyframe");
  EXPECT_EQ((*picked)[0].config.init, pipeline::InitMode::kAuto);
  EXPECT_TRUE((*picked)[0].config.msckf.noise_from_data.enabled);
}

}  // namespace
}  // namespace dsvio::suite
