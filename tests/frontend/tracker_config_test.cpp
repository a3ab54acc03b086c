#include <gtest/gtest.h>

#include <sstream>

#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {
namespace {

TEST(TrackerConfig, DefaultsAreValidAndEuRoCSized) {
  const TrackerConfig c;
  EXPECT_TRUE(validate(c).isOk()) << validate(c).message();
  EXPECT_EQ(c.grid_rows, 4);
  EXPECT_EQ(c.grid_cols, 5);
  EXPECT_EQ(c.pyramid_levels, 3);
}

TEST(TrackerConfig, EqualityAndPrintingSeeEveryChange) {
  const TrackerConfig a;
  TrackerConfig b;
  EXPECT_EQ(a, b);
  b.ransac_seed = 7;
  EXPECT_NE(a, b);
  b = a;
  b.stereo_seed_depths_m.push_back(0.3);
  EXPECT_NE(a, b);
  std::ostringstream os;
  os << a;
  const std::string text = os.str();
  EXPECT_NE(text.find("grid_rows: 4\n"), std::string::npos) << text;
  EXPECT_NE(text.find("detector: fast\n"), std::string::npos) << text;
  EXPECT_NE(text.find("photometric: match_right_to_left\n"), std::string::npos) << text;
  EXPECT_NE(text.find("stereo_seed_depths_m: [5, 1.5, 0.6]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("forward_backward_check: true\n"), std::string::npos) << text;
}

TEST(TrackerConfig, ValidateRejectsUnusableValues) {
  auto invalid = [](auto mutate) {
    TrackerConfig c;
    mutate(c);
    return !validate(c).isOk();
  };
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.grid_rows = 0; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.min_features_per_cell = 11; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.patch_size_px = 12; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.predicted_levels = 4; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.stereo_seed_depths_m.clear(); }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.stereo_seed_depths_m = {-1.0}; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.ransac_confidence = 1.0; }));
  EXPECT_TRUE(invalid([](TrackerConfig& c) { c.max_track_length = -1; }));
  const Status st = [] {
    TrackerConfig c;
    c.klt_epsilon = 0.0;
    return validate(c);
  }();
  EXPECT_NE(st.message().find("klt_epsilon"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace dsvio::frontend
