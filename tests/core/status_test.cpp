#include "core/status.hpp"

#include <gtest/gtest.h>

namespace dsvio {
namespace {

Expected<int> parsePositive(int v) {
  if (v <= 0) return makeError("input.csv", "value must be positive", 7);
  return v;
}

Status useIt(int v) {
  DSVIO_RETURN_IF_ERROR(parsePositive(v));
  return Status::ok();
}

TEST(Status, ErrorsCarryFileAndLine) {
  const auto bad = parsePositive(-1);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.message(), "input.csv:7: value must be positive");
  EXPECT_EQ(makeError("calib.yaml", "no intrinsics").message, "calib.yaml: no intrinsics");
  const auto good = parsePositive(3);
  ASSERT_TRUE(good.isOk());
  EXPECT_EQ(*good, 3);
}

TEST(Status, ReturnIfErrorPropagates) {
  EXPECT_TRUE(useIt(2).isOk());
  const Status s = useIt(0);
  EXPECT_FALSE(s.isOk());
  EXPECT_EQ(s.message(), "input.csv:7: value must be positive");
}

}  // namespace
}  // namespace dsvio
