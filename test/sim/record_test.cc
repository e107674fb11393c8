// Records: the streaming CSV sink, its failure handling, and the reader.
#include "steerfeel/sim/record.h"

#include <sys/resource.h>

#include <csignal>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "common/temp_file.h"

namespace steerfeel::sim {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

std::vector<double> Row(double base) {
  std::vector<double> r(kColumnCount);
  for (std::size_t c = 0; c < kColumnCount; ++c) r[c] = base + 0.1 * static_cast<double>(c);
  return r;
}

TEST(CsvSink, WritesTheHeaderAndRowsAndRenamesIntoPlaceOnlyOnClose) {
  const std::string path = steerfeel::testing::TestTempDir() + "/run.csv";
  fs::remove(path);  // from an earlier run of this test
  {
    CsvSink sink(path);
    sink.Write(Row(1.0).data());
    sink.Write(Row(-2.5).data());
    EXPECT_FALSE(fs::exists(path));            // not before Close()
    EXPECT_TRUE(fs::exists(path + ".partial"));
    sink.Close();
    EXPECT_EQ(sink.rows_written(), 2u);
  }
  EXPECT_FALSE(fs::exists(path + ".partial"));
  const std::string text = Slurp(path);
  EXPECT_EQ(text.rfind("time_s,speed_mps,wheel_angle_rad,", 0), 0u);
  EXPECT_NE(text.find(",health\n"), std::string::npos);
  // Line 2 starts with 1 and 1.1; line 3 with -2.5 and -2.4 (values chosen by hand).
  EXPECT_NE(text.find("\n1,1.1,1.2,"), std::string::npos);
  EXPECT_NE(text.find("\n-2.5,-2.4,-2.3,"), std::string::npos);
}

TEST(CsvSink, DestroyedWithoutCloseLeavesNoFile) {
  const std::string path = steerfeel::testing::TestTempDir() + "/run.csv";
  fs::remove(path);  // from an earlier run of this test
  {
    CsvSink sink(path);
    sink.Write(Row(1.0).data());
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(CsvSink, AFolderThatDoesNotExistIsNamedInTheError) {
  const std::string path = steerfeel::testing::TestTempDir() + "/no/such/dir/run.csv";
  try {
    CsvSink sink(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(CsvSink, AFullDiskFailsCloseAndKeepsNothing) {
  // RLIMIT_FSIZE makes writes past 64 KiB fail with EFBIG, as a full disk fails them with
  // ENOSPC (SIGXFSZ ignored so the write returns the error).
  const std::string path = steerfeel::testing::TestTempDir() + "/run.csv";
  fs::remove(path);  // from an earlier run of this test
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  {
    CsvSink sink(path);
    const std::vector<double> row = Row(0.123456789);
    for (int i = 0; i < 5000; ++i) sink.Write(row.data());  // ~5000 x 500 bytes
    try {
      sink.Close();
    } catch (const std::runtime_error& e) {
      threw = true;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  EXPECT_TRUE(threw);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(ReadRecordCsv, ReadsBackWhatTheSinkWrote) {
  const std::string path = steerfeel::testing::TestTempDir() + "/run.csv";
  fs::remove(path);  // from an earlier run of this test
  Recording rec;
  rec.Write(Row(1.0).data());
  rec.Write(Row(2.0).data());
  rec.WriteCsv(path);
  const Recording back = ReadRecordCsv(path);
  ASSERT_EQ(back.rows(), 2u);
  EXPECT_DOUBLE_EQ(back.at(0, kTime), 1.0);
  EXPECT_DOUBLE_EQ(back.at(1, kRefTorque), 2.0 + 0.1 * static_cast<double>(kRefTorque));
}

TEST(ReadRecordCsv, OnlyARegularFileIsRead) {
  const std::string dir = steerfeel::testing::TestTempDir();
  auto message = [](const std::string& path) {
    try {
      (void)ReadRecordCsv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir).find(dir + ": is a folder, not a file"), std::string::npos) << message(dir);
  EXPECT_NE(message("/dev/null").find("/dev/null: is not a regular file"), std::string::npos)
      << message("/dev/null");
}

TEST(ReadRecordCsv, AMeasurementWithSomeColumnsInItsOwnOrder) {
  const std::string path = steerfeel::testing::WriteTestFile(
      "measured.csv",
      "torque_from_rig,pinion_angle_rad,time_s\n"
      "9,0.5,0.001\n"
      "8,-0.25,0.002\n");
  const Recording rec = ReadRecordCsv(path);
  ASSERT_EQ(rec.rows(), 2u);
  EXPECT_EQ(rec.at(0, kTime), 0.001);
  EXPECT_EQ(rec.at(1, kPinionAngle), -0.25);
  EXPECT_TRUE(std::isnan(rec.at(0, kRefTorque)));  // not measured
}

TEST(ReadRecordCsv, ABadNumberNamesFileLineAndColumn) {
  const std::string path = steerfeel::testing::WriteTestFile(
      "bad.csv", "time_s,ref_torque_Nm\n0.001,1.5\n0.002,abc\n");
  try {
    ReadRecordCsv(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":3: column ref_torque_Nm: 'abc' is not a number"),
              std::string::npos)
        << msg;
  }
}

TEST(ReadRecordCsv, AShortRowAndAFileWithoutKnownColumnsAreRefused) {
  const std::string short_row =
      steerfeel::testing::WriteTestFile("short.csv", "time_s,ref_torque_Nm\n0.001\n");
  EXPECT_THROW(ReadRecordCsv(short_row), std::runtime_error);
  const std::string unknown = steerfeel::testing::WriteTestFile("unknown.csv", "a,b\n1,2\n");
  EXPECT_THROW(ReadRecordCsv(unknown), std::runtime_error);
}

}  // namespace
}  // namespace steerfeel::sim

namespace steerfeel::sim {
namespace {

TEST(FormatNumber, ShortestTextThatReadsBackToTheSameBits) {
  char buf[32];
  const double values[] = {0.1 + 0.2, 1.0 / 3.0, -1e-300, 6.02214076e23, 0.0, -0.0,
                           2.0 * M_PI / (4096.0 * 9.0), 5e-324};
  for (double v : values) {
    const std::size_t n = FormatNumber(v, buf);
    ASSERT_GT(n, 0u);
    const double back = std::strtod(std::string(buf, n).c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << std::string(buf, n);
  }
  // By hand: 0.1 + 0.2 needs 17 digits, 0.5 one.
  EXPECT_EQ(std::string(buf, FormatNumber(0.1 + 0.2, buf)), "0.30000000000000004");
  EXPECT_EQ(std::string(buf, FormatNumber(0.5, buf)), "0.5");
  EXPECT_EQ(std::string(buf, FormatNumber(-2.0, buf)), "-2");
}

}  // namespace
}  // namespace steerfeel::sim

namespace steerfeel::sim {
namespace {

TEST(FormatNumber, ZeroAndWholeNumbersTakeTheFastPathAndStayExact) {
  char buf[32];
  EXPECT_EQ(std::string(buf, FormatNumber(0.0, buf)), "0");
  EXPECT_EQ(std::string(buf, FormatNumber(-0.0, buf)), "-0");
  EXPECT_EQ(std::string(buf, FormatNumber(100000.0, buf)), "100000");
  EXPECT_EQ(std::string(buf, FormatNumber(-65536.0, buf)), "-65536");
  EXPECT_EQ(std::string(buf, FormatNumber(4294967295.0, buf)), "4294967295");  // a health word
  EXPECT_EQ(std::string(buf, FormatNumber(1e300, buf)), "1e+300");  // not the integer path
  EXPECT_EQ(std::string(buf, FormatNumber(std::nan(""), buf)), "nan");
  EXPECT_EQ(std::string(buf, FormatNumber(-INFINITY, buf)), "-inf");
}

}  // namespace
}  // namespace steerfeel::sim

namespace steerfeel::sim {
namespace {

TEST(CsvSink, BackgroundAndDirectModesWriteTheSameBytes) {
  // More rows than two chunks, and a last chunk that is not full.
  const std::string dir = steerfeel::testing::TestTempDir();
  const std::string a = dir + "/background.csv", b = dir + "/direct.csv";
  const std::size_t n = 2 * CsvSink::kChunkRows + 123;
  {
    CsvSink bg(a, true), direct(b, false);
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<double> row = Row(std::sin(0.01 * static_cast<double>(i)) * 1e3);
      bg.Write(row.data());
      direct.Write(row.data());
    }
    bg.Close();
    direct.Close();
    EXPECT_EQ(bg.rows_written(), n);
  }
  const std::string ta = Slurp(a), tb = Slurp(b);
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(static_cast<std::size_t>(std::count(ta.begin(), ta.end(), '\n')), n + 1);
}

}  // namespace
}  // namespace steerfeel::sim
