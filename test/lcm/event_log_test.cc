// EventLogWriter / EventLogReader against hand-built bytes and LCM's own C library reader
// (lcm::LogFile, what lcm-logplayer uses), and LoggingLink passing a loop through unchanged.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "steerfeel/lcm/event_log.h"
#include "steerfeel/lcm/logging_link.h"
#include "steerfeel/lcm/messages.h"

namespace steerfeel::lcmio {
namespace {

namespace fs = std::filesystem;

class EventLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("steerfeel_event_log_test." + std::to_string(getpid()) + "." +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

TEST_F(EventLogTest, RoundTrip_WriterBytesAreLcmsFormatAndReadBack) {
  const std::string path = Path("a.lcm");
  {
    EventLogWriter w(path);
    w.Write("AB", 1000, "xyz", 3);
    w.Write("C", -1, "", 0);
    EXPECT_FALSE(fs::exists(path)) << "not in place before Close()";
    EXPECT_TRUE(fs::exists(path + ".partial"));
    w.Close();
  }
  EXPECT_FALSE(fs::exists(path + ".partial"));
  // Hand-built: sync, event number, timestamp, channel length, data length (big-endian).
  const std::string expected =
      std::string("\xED\xA1\xDA\x01", 4) + std::string(7, '\0') + '\0' +
      std::string(6, '\0') + std::string("\x03\xE8", 2) + std::string("\0\0\0\x02", 4) +
      std::string("\0\0\0\x03", 4) + "AB" + "xyz" + std::string("\xED\xA1\xDA\x01", 4) +
      std::string(7, '\0') + '\x01' + std::string(8, '\xFF') + std::string("\0\0\0\x01", 4) +
      std::string(4, '\0') + "C";
  EXPECT_EQ(Bytes(path), expected);

  EventLogReader r(path);
  auto a = r.Next();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->event_number, 0);
  EXPECT_EQ(a->timestamp_us, 1000);
  EXPECT_EQ(a->channel, "AB");
  EXPECT_EQ(a->data, "xyz");
  EXPECT_EQ(r.offset(), 28 + 2 + 3);
  auto b = r.Next();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->event_number, 1);
  EXPECT_EQ(b->timestamp_us, -1);
  EXPECT_EQ(b->channel, "C");
  EXPECT_EQ(b->data, "");
  EXPECT_FALSE(r.Next());
}

TEST_F(EventLogTest, LcmsOwnReaderReadsEveryEventAndMessage) {
  const std::string path = Path("b.lcm");
  control::SensorFrame f;
  f.time_s = 0.25;
  f.sequence = 7;
  f.pinion_angle_rad = 0.1;
  f.vehicle_speed_mps = 16.5;
  {
    EventLogWriter w(path);
    w.WriteMessage(kVehicleStateChannel, 250000, ToVehicleState(f));
    w.WriteMessage(kRigStateChannel, 250000, ToRigState(f, true));
    w.Close();
  }
  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  const lcm::LogEvent* e = log.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->eventnum, 0);
  EXPECT_EQ(e->timestamp, 250000);
  EXPECT_EQ(e->channel, kVehicleStateChannel);
  vehicle_state_t v{};
  ASSERT_EQ(Decode(e->data, static_cast<std::size_t>(e->datalen), &v), DecodeResult::kOk);
  EXPECT_EQ(v.speed_mps, 16.5);
  e = log.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channel, kRigStateChannel);
  rig_state_t rig{};
  ASSERT_EQ(Decode(e->data, static_cast<std::size_t>(e->datalen), &rig), DecodeResult::kOk);
  EXPECT_EQ(rig.pinion_angle_rad, 0.1);
  EXPECT_EQ(rig.sequence, 7);
  EXPECT_EQ(int{rig.pacing}, int{rig_state_t::PACING_LOCKSTEP});
  EXPECT_EQ(log.readNextEvent(), nullptr);
}

TEST_F(EventLogTest, TruncatedLastEvent_IsAnErrorNamingFileAndOffset) {
  const std::string path = Path("c.lcm");
  {
    EventLogWriter w(path);
    w.Write("CH", 0, "0123456789", 10);  // 28 + 2 + 10 = 40 bytes
    w.Write("CH", 1, "0123456789", 10);
    w.Close();
  }
  fs::resize_file(path, 40 + 35);  // the second event loses 5 data bytes
  EventLogReader r(path);
  ASSERT_TRUE(r.Next());
  try {
    r.Next();
    FAIL() << "no error for a truncated event";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": byte 40: truncated event"), std::string::npos)
        << e.what();
  }
  fs::resize_file(path, 40 + 10);  // now its header is cut
  EventLogReader r2(path);
  ASSERT_TRUE(r2.Next());
  EXPECT_THROW(
      {
        try {
          r2.Next();
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("byte 40: truncated event header (10 of 28"),
                    std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST_F(EventLogTest, NotALog_BadSyncWordAtByte0) {
  const std::string path = Path("d.lcm");
  std::ofstream(path) << "time_s,speed_mps\n0,1\n1,2\n3,4\n5,6\n";
  EventLogReader r(path);
  try {
    r.Next();
    FAIL() << "no error for a CSV";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": byte 0: not an LCM log event"),
              std::string::npos) << e.what();
  }
}

TEST_F(EventLogTest, WriterDestroyedWithoutClose_LeavesNothing) {
  const std::string path = Path("e.lcm");
  {
    EventLogWriter w(path);
    w.Write("CH", 0, "x", 1);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(EventLogTest, LoggingLink_PassesEverythingThroughAndLogsStatesThenCommand) {
  const std::string path = Path("f.lcm");
  EventLogWriter w(path);
  LoggingLink link(std::make_unique<sim::InProcessLink>(1), &w);
  control::SensorFrame f;
  f.time_s = 0.002;
  f.sequence = 1;
  f.pinion_angle_rad = 0.3;
  link.SendFrame(f);
  EXPECT_FALSE(link.ReceiveFrame()) << "a delay of one period: nothing yet";
  EXPECT_FALSE(link.ReceiveCommand());
  f.time_s = 0.003;
  f.sequence = 2;
  link.SendFrame(f);
  const auto got = link.ReceiveFrame();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->sequence, 1u);
  control::ActuatorCommand c;
  c.sequence = 1;
  c.answers_sequence = 1;
  c.torque_ref_Nm = 1.5;
  link.SendCommand(c);
  EXPECT_FALSE(link.ReceiveCommand());
  f.time_s = 0.004;
  f.sequence = 3;
  link.SendFrame(f);
  ASSERT_TRUE(link.ReceiveFrame());
  link.SendCommand(c);
  const auto cmd = link.ReceiveCommand();
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->torque_ref_Nm, 1.5);
  EXPECT_EQ(link.error(), "");
  EXPECT_EQ(w.events(), 7);  // 3 x (vehicle, rig) + 1 command
  w.Close();

  EventLogReader r(path);
  const char* channels[] = {kVehicleStateChannel, kRigStateChannel, kVehicleStateChannel,
                            kRigStateChannel, kVehicleStateChannel, kRigStateChannel,
                            kFeedbackCmdChannel};
  const std::int64_t stamps[] = {2000, 2000, 3000, 3000, 4000, 4000, 4000};
  for (int i = 0; i < 7; ++i) {
    const auto e = r.Next();
    ASSERT_TRUE(e);
    EXPECT_EQ(e->channel, channels[i]) << i;
    EXPECT_EQ(e->timestamp_us, stamps[i]) << i;
  }
  EXPECT_FALSE(r.Next());
}

TEST_F(EventLogTest, LoggingLink_AFailedWriteBecomesTheLinksError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // The writer opens PATH.partial: a symbolic link to /dev/full makes every flush fail.
  const std::string path = Path("g.lcm");
  fs::create_symlink("/dev/full", path + ".partial");
  EventLogWriter w(path);
  LoggingLink link(std::make_unique<sim::InProcessLink>(0), &w);
  control::SensorFrame f;
  int sent = 0;
  for (; sent < 100000 && link.error().empty(); ++sent) {
    f.sequence = static_cast<std::uint64_t>(sent + 1);
    link.SendFrame(f);  // never throws: the loop must not see the failure
  }
  EXPECT_NE(link.error().find("cannot write the LCM log"), std::string::npos) << link.error();
  EXPECT_LT(sent, 100000);
  // Nothing is written after the first failure, and the frames still cross.
  EXPECT_TRUE(link.ReceiveFrame());
}

}  // namespace
}  // namespace steerfeel::lcmio
