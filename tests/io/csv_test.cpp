#include "io/csv.hpp"

#include <gtest/gtest.h>

#include "fixture.hpp"

namespace dsvio::io {
namespace {

using test::writeText;

TEST(Csv, ReadsEurocStyleWithSpacesCrlfAndBlankTrailingLines) {
  const auto path = test::scratchDir("csv_basic") / "data.csv";
  writeText(path,
            "#timestamp [ns], a, b\r\n"
            "1403636579758555393, 1.5 ,-2e-3\r\n"
            "\r\n"
            "1403636579763555392,+4,5\r\n"
            "\n\n  \n");
  auto table = readCsv(path);
  ASSERT_TRUE(table.isOk()) << table.message();
  EXPECT_EQ(table->header, "timestamp [ns], a, b");
  ASSERT_EQ(table->rows.size(), 2u);
  EXPECT_EQ(table->rows[0].line, 2);
  EXPECT_EQ(table->rows[1].line, 4);
  EXPECT_EQ(table->rows[0].fields,
            (std::vector<std::string>{"1403636579758555393", "1.5", "-2e-3"}));
  // Integer ns exactly: this value is not representable as a double.
  auto t = parseNsField(*table, table->rows[0], 0, "timestamp [ns]");
  ASSERT_TRUE(t.isOk());
  EXPECT_EQ(*t, 1403636579758555393LL);
  EXPECT_NE(static_cast<TimeNs>(static_cast<double>(*t)), *t);
  auto b = parseDoubleField(*table, table->rows[0], 2, "b");
  ASSERT_TRUE(b.isOk());
  EXPECT_DOUBLE_EQ(*b, -2e-3);
  auto a = parseDoubleField(*table, table->rows[1], 1, "a");
  ASSERT_TRUE(a.isOk());
  EXPECT_DOUBLE_EQ(*a, 4.0);
}

TEST(Csv, BadFieldsNameFileLineAndColumn) {
  const auto path = test::scratchDir("csv_bad") / "imu.csv";
  writeText(path, "#t,x,y\n1,2,3\n2,abc,3\n3,nan,1\n4.5,1,1\n5,1\n");
  auto table = readCsv(path);
  ASSERT_TRUE(table.isOk());
  const auto& rows = table->rows;
  auto bad = parseDoubleField(*table, rows[1], 1, "x [m]");
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.message(), path.string() + ":3: column 2 (x [m]): 'abc' is not a number");
  auto nan = parseDoubleField(*table, rows[2], 1, "x [m]");
  ASSERT_FALSE(nan.isOk());
  EXPECT_EQ(nan.message(), path.string() + ":4: column 2 (x [m]): 'nan' is not finite");
  auto frac = parseNsField(*table, rows[3], 0, "t [ns]");
  ASSERT_FALSE(frac.isOk());
  EXPECT_NE(frac.message().find(":5: column 1 (t [ns]): '4.5' is not an integer"),
            std::string::npos);
  const Status count = checkColumnCount(*table, rows[4], 3);
  EXPECT_EQ(count.message(), path.string() + ":6: expected 3 columns, found 2");
  EXPECT_FALSE(parseDoubleField(*table, rows[4], 2, "y").isOk());  // missing column
}

TEST(Csv, WhitespaceSeparatedAndTextHeader) {
  const auto path = test::scratchDir("csv_ws") / "traj.txt";
  writeText(path, "timestamp tx ty\n1.0\t2  3\n# comment\n  2.0 4 5 extra\n");
  auto table = readCsv(path, CsvSeparator::kWhitespace);
  ASSERT_TRUE(table.isOk());
  EXPECT_EQ(table->header, "timestamp tx ty");
  ASSERT_EQ(table->rows.size(), 2u);
  EXPECT_EQ(table->rows[0].fields, (std::vector<std::string>{"1.0", "2", "3"}));
  EXPECT_EQ(table->rows[1].fields.size(), 4u);
  EXPECT_EQ(table->rows[1].line, 4);
}

TEST(Csv, NumberParsingIsStrict) {
  double d = 0;
  long long i = 0;
  EXPECT_TRUE(parseDouble("1e3", &d));
  EXPECT_EQ(d, 1000.0);
  EXPECT_FALSE(parseDouble("1.0x", &d));
  EXPECT_FALSE(parseDouble("", &d));
  EXPECT_FALSE(parseDouble("+-1", &d));
  EXPECT_FALSE(parseDouble("1,5", &d));
  EXPECT_TRUE(parseInt64("-42", &i));
  EXPECT_EQ(i, -42);
  EXPECT_FALSE(parseInt64("99999999999999999999", &i));  // overflow
  EXPECT_FALSE(parseInt64("12 ", &i));
}

TEST(Csv, MissingFileIsAnError) {
  const auto path = test::scratchDir("csv_missing") / "nope.csv";
  auto table = readCsv(path);
  ASSERT_FALSE(table.isOk());
  EXPECT_EQ(table.message(), path.string() + ": cannot open file");
}

}  // namespace
}  // namespace dsvio::io
