// Fault SPEC parsing: every kind with its START/DURATION/VALUE forms, and one-line errors.
#include <gtest/gtest.h>

#include "faults/faults_spec.hpp"

namespace dsvio::faults {
namespace {

TEST(FaultSpec, ParsesKindsStartDurationAndValue) {
  const auto f = parseFaultSpec(
      "drop_frames@12,drop_frames@3.5:1,imu_gap@20:0.3,nan_imu@25,brightness@30=0.4,"
      "truncate_csv@9=cam1,drop_right@4=file,jitter@1:2=3.5");
  ASSERT_TRUE(f.isOk()) << f.message();
  ASSERT_EQ(f->size(), 8u);
  EXPECT_EQ((*f)[0].kind, FaultKind::kDropFrames);
  EXPECT_DOUBLE_EQ((*f)[0].start_s, 12.0);
  EXPECT_FALSE((*f)[0].duration_s.has_value());
  EXPECT_DOUBLE_EQ((*f)[1].start_s, 3.5);
  EXPECT_DOUBLE_EQ(*(*f)[1].duration_s, 1.0);
  EXPECT_EQ((*f)[2].kind, FaultKind::kImuGap);
  EXPECT_DOUBLE_EQ(*(*f)[2].duration_s, 0.3);
  EXPECT_EQ((*f)[3].kind, FaultKind::kNanImu);
  EXPECT_EQ((*f)[4].kind, FaultKind::kBrightness);
  EXPECT_EQ((*f)[4].value, "0.4");
  EXPECT_EQ((*f)[5].value, "cam1");
  EXPECT_EQ((*f)[6].value, "file");
  EXPECT_EQ((*f)[7].kind, FaultKind::kJitter);
  EXPECT_EQ((*f)[7].value, "3.5");
  EXPECT_EQ((*f)[7].text, "jitter@1:2=3.5");
}

TEST(FaultSpec, EveryKindNameRoundTrips) {
  for (const char* name :
       {"drop_frames", "drop_right", "imu_dup", "imu_swap", "jitter", "nan_imu", "inf_imu", "black",
        "saturate", "truncate_png", "corrupt_png", "truncate_csv"}) {
    const auto f = parseFaultSpec(std::string(name) + "@1");
    ASSERT_TRUE(f.isOk()) << name << ": " << f.message();
    EXPECT_EQ(toString(f->front().kind), name);
  }
  EXPECT_EQ(toString(parseFaultSpec("imu_gap@1:0.1")->front().kind), "imu_gap");
  EXPECT_EQ(toString(parseFaultSpec("brightness@1=2")->front().kind), "brightness");
}

void expectError(const std::string& spec, const std::string& part) {
  const auto f = parseFaultSpec(spec);
  ASSERT_FALSE(f.isOk()) << spec;
  EXPECT_NE(f.message().find(part), std::string::npos) << f.message();
  EXPECT_EQ(f.message().find('\n'), std::string::npos) << f.message();
}

TEST(FaultSpec, ErrorsNameTheFaultAndTheProblem) {
  expectError("", "empty fault list");
  expectError("drop_frames@1,,black@2", "empty fault");
  expectError("drop_frame@1", "unknown kind 'drop_frame'");
  expectError("black", "KIND@START");
  expectError("black@x", "START 'x'");
  expectError("black@-1", "START '-1'");
  expectError("black@1:0", "DURATION '0'");
  expectError("black@1:nan", "DURATION 'nan'");
  expectError("imu_gap@3", "imu_gap needs a DURATION");
  expectError("black@1=2", "takes no =VALUE");
  expectError("brightness@1", "needs a factor");
  expectError("brightness@1=-2", "needs a factor");
  expectError("jitter@1:1=30", "(0, 25) ms");
  expectError("truncate_csv@1=gt", "=imu, =cam0 or =cam1");
  expectError("truncate_csv@1:2", "no DURATION");
  expectError("drop_right@1=all", "only =file");
  expectError("brightness@1=", "empty =VALUE");
}

TEST(FaultSpec, HelpListsEveryKind) {
  const std::string help = faultSpecHelp();
  for (const char* name : {"drop_frames", "drop_right", "imu_gap", "imu_dup", "imu_swap", "jitter",
                           "nan_imu", "inf_imu", "black", "saturate", "brightness", "truncate_png",
                           "corrupt_png", "truncate_csv"}) {
    EXPECT_NE(help.find(name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace dsvio::faults
