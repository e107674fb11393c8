// candump's log format: lines as can-utils writes them (candump -L, lib.c sprint_canframe), by
// hand from its documented format, parsed and written back.
#include "steerfeel/can/candump_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace steerfeel::can {
namespace {

CandumpRecord Parse(const std::string& line) {
  CandumpRecord r;
  std::string error;
  EXPECT_TRUE(ParseCandumpLine(line, &r, &error)) << line << ": " << error;
  return r;
}

TEST(CandumpFormat, ClassicStandardFrame) {
  const CandumpRecord r = Parse("(1436509052.249713) vcan0 044#2A366C2BBA\n");
  EXPECT_DOUBLE_EQ(r.time_s, 1436509052.249713);
  EXPECT_EQ(r.iface, "vcan0");
  EXPECT_EQ(r.frame.id, 0x044u);
  EXPECT_FALSE(r.frame.extended);
  ASSERT_EQ(r.frame.len, 5);
  const std::uint8_t want[] = {0x2A, 0x36, 0x6C, 0x2B, 0xBA};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(r.frame.data[i], want[i]);
}

TEST(CandumpFormat, ExtendedFdRemoteAndErrorFrames) {
  const CandumpRecord ext = Parse("(0000000001.000000) can0 12345678#112233");
  EXPECT_TRUE(ext.frame.extended);
  EXPECT_EQ(ext.frame.id, 0x12345678u);
  EXPECT_EQ(ext.frame.len, 3);
  const CandumpRecord fd = Parse("(0000000001.500000) vcan0 123##311.22.33");
  EXPECT_TRUE(fd.frame.fd);
  EXPECT_TRUE(fd.frame.brs);
  EXPECT_TRUE(fd.frame.esi);
  EXPECT_EQ(fd.frame.len, 3);
  EXPECT_EQ(fd.frame.data[2], 0x33);
  const CandumpRecord rtr = Parse("(0000000002.000000) vcan0 5A1#R3");
  EXPECT_TRUE(rtr.frame.rtr);
  EXPECT_EQ(rtr.frame.len, 3);
  // cansend's error frame: 8 digits with CAN_ERR_FLAG 0x20000000; 0x40 = CAN_ERR_BUSOFF.
  const CandumpRecord err = Parse("(0000000003.000000) vcan0 20000040#0000000000000000");
  EXPECT_TRUE(err.frame.error);
  EXPECT_FALSE(err.frame.extended);
  EXPECT_EQ(err.frame.id, 0x40u);
  EXPECT_EQ(DescribeErrorFrame(err.frame), "bus-off");
}

TEST(CandumpFormat, CanonicalLinesWriteBackByteForByte) {
  for (const char* line : {"(1436509052.249713) vcan0 044#2A366C2BBA",
                           "(0000000001.000000) can0 12345678#112233",
                           "(0000000001.500000) vcan0 123##5112233",
                           "(0000000001.500000) vcan0 7FF##4",
                           "(0000000002.000000) vcan0 5A1#R",
                           "(0000000002.000000) vcan0 5A1#R3",
                           "(0000000003.000000) vcan0 20000040#0000000000000000",
                           "(0000000004.000001) vcan0 110#"}) {
    const CandumpRecord r = Parse(line);
    EXPECT_EQ(FormatCandumpLine(r.time_s, r.iface, r.frame), line);
  }
}

TEST(CandumpFormat, FdFlagsWithoutFdfFromOlderKernelsReadTheSame) {
  const CandumpRecord old = Parse("(0000000001.500000) vcan0 123##1112233");
  EXPECT_TRUE(old.frame.fd);
  EXPECT_TRUE(old.frame.brs);
  EXPECT_FALSE(old.frame.esi);
  // Written as candump on Linux >= 5.14 prints it (CANFD_FDF, 4, in the nibble).
  EXPECT_EQ(FormatCandumpFrame(old.frame), "123##5112233");
}

TEST(CandumpFormat, TimeRoundsToTheMicrosecondAndCarries) {
  CanFrame f;
  f.id = 0x1;
  EXPECT_EQ(FormatCandumpLine(12.9999996, "can0", f), "(0000000013.000000) can0 001#");
  EXPECT_EQ(FormatCandumpLine(12.0000004, "can0", f), "(0000000012.000000) can0 001#");
}

TEST(CandumpFormat, MalformedLinesAreRefusedSayingWhy) {
  const struct {
    const char* line;
    const char* says;
  } cases[] = {
      {"1.0 vcan0 123#00", "(seconds"},
      {"(1.0 vcan0 123#00", "')'"},
      {"(x) vcan0 123#00", "time stamp"},
      {"(1.0) vcan0 12#00", "identifier"},
      {"(1.0) vcan0 800#00", "0x7FF"},
      {"(1.0) vcan0 123#0", "data byte"},
      {"(1.0) vcan0 123#GG", "data byte"},
      {"(1.0) vcan0 123#000102030405060708", "more than 8"},
      {"(1.0) vcan0 123", "no '#'"},
      {"(1.0) vcan0", "interface frame"},
      {"(1.0) vcan0 123##", "flags"},
      {"(1.0) vcan0 40000000#00", "29 bits"},
  };
  for (const auto& c : cases) {
    CandumpRecord r;
    std::string error;
    EXPECT_FALSE(ParseCandumpLine(c.line, &r, &error)) << c.line;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.line << " -> " << error;
  }
}

std::string TempPath(const char* name) {
  return ::testing::TempDir() + "/" + name + std::to_string(::getpid());
}

TEST(CandumpLog, WriterPublishesTheFileOnlyOnCloseAndTheReaderReadsItBack) {
  const std::string path = TempPath("candump.log");
  {
    CandumpLogWriter w(path);
    CanFrame f;
    f.id = 0x210;
    f.len = 2;
    f.data[0] = 0xAB;
    f.data[1] = 0x01;
    w.Write(100.25, "vcan0", f);
    f.extended = true;
    f.id = 0x1FFFFFFF;
    w.Write(100.5, "vcan0", f);
    EXPECT_NE(::access((path + ".partial").c_str(), F_OK), -1);
    EXPECT_EQ(::access(path.c_str(), F_OK), -1);  // not yet in place
    w.Close();
    EXPECT_EQ(w.lines(), 2);
  }
  std::ifstream in(path);
  std::string l1, l2;
  std::getline(in, l1);
  std::getline(in, l2);
  EXPECT_EQ(l1, "(0000000100.250000) vcan0 210#AB01");
  EXPECT_EQ(l2, "(0000000100.500000) vcan0 1FFFFFFF#AB01");
  CandumpLogReader r(path);
  auto a = r.Next();
  auto b = r.Next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->frame.id, 0x210u);
  EXPECT_TRUE(b->frame.extended);
  EXPECT_FALSE(r.Next());
  std::remove(path.c_str());
}

TEST(CandumpLog, AnUnclosedWriterLeavesNothingBehind) {
  const std::string path = TempPath("unclosed.log");
  { CandumpLogWriter w(path); }
  EXPECT_EQ(::access(path.c_str(), F_OK), -1);
  EXPECT_EQ(::access((path + ".partial").c_str(), F_OK), -1);
}

TEST(CandumpLog, TheReaderNamesFileAndLineOfABadLine) {
  const std::string path = TempPath("bad.log");
  {
    std::ofstream o(path);
    o << "(1.000000) vcan0 123#00\n\n(2.000000) vcan0 123#0\n";
  }
  CandumpLogReader r(path);
  ASSERT_TRUE(r.Next());
  try {
    r.Next();
    FAIL() << "read a malformed line";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(CandumpLog, WriterRefusesAnUnwritableFolderNamingIt) {
  EXPECT_THROW(CandumpLogWriter("/nonexistent-dir/x.log"), std::runtime_error);
}

}  // namespace
}  // namespace steerfeel::can
