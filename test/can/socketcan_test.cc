// SocketCAN transport on a real vcan interface (run through tools/vcan-vm: this host's kernel
// has no CAN). Each test makes its own vcan interface so they do not see each other's frames.
#include "steerfeel/can/socketcan.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>

namespace steerfeel::can {
namespace {

int Sh(const std::string& cmd) { return std::system(cmd.c_str()); }

double RealtimeSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A fresh vcan interface per test, removed afterwards.
class VcanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    iface_ = std::string("vtest") + std::to_string(counter_++);
    Sh("ip link del dev " + iface_ + " 2>/dev/null");
    ASSERT_EQ(Sh("ip link add dev " + iface_ + " type vcan && ip link set up " + iface_), 0)
        << "cannot create " << iface_ << ": run this test through tools/vcan-vm";
  }
  void TearDown() override { Sh("ip link del dev " + iface_ + " 2>/dev/null"); }
  SocketCan::Options Opt(bool fd = false) {
    SocketCan::Options o;
    o.iface = iface_;
    o.fd = fd;
    o.reconnect_interval_s = 0.01;
    return o;
  }
  std::string iface_;
  static int counter_;
};
int VcanTest::counter_ = 0;

CanFrame Frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

TEST_F(VcanTest, ClassicExtendedRemoteAndFdFramesArriveIntactWithAKernelTimestamp) {
  SocketCan tx(Opt(true)), rx(Opt(true));
  CanFrame std_frame = Frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
  CanFrame ext = Frame(0x1ABCDEF0, {1, 2, 3, 4, 5, 6, 7, 8});
  ext.extended = true;
  CanFrame rtr;
  rtr.id = 0x7FF;
  rtr.rtr = true;
  rtr.len = 2;
  CanFrame fd;
  fd.id = 0x321;
  fd.fd = true;
  fd.brs = true;
  fd.len = 64;
  for (int i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(i * 3);
  const double before = RealtimeSeconds();
  for (const CanFrame* f : {&std_frame, &ext, &rtr, &fd}) {
    ASSERT_EQ(tx.Send(*f, 0.1), SocketCan::Result::kOk) << tx.last_error();
  }
  for (const CanFrame* want : {&std_frame, &ext, &rtr, &fd}) {
    CanFrame got;
    ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk) << rx.last_error();
    EXPECT_EQ(got.id, want->id);
    EXPECT_EQ(got.extended, want->extended);
    EXPECT_EQ(got.rtr, want->rtr);
    EXPECT_EQ(got.fd, want->fd);
    EXPECT_EQ(got.brs, want->brs);
    EXPECT_EQ(got.len, want->len);
    EXPECT_EQ(std::memcmp(got.data, want->data, want->rtr ? 0 : want->len), 0);
    // The kernel's receive time: between just before the send and now.
    EXPECT_GE(got.time_s, before - 1e-3);
    EXPECT_LE(got.time_s, RealtimeSeconds() + 1e-3);
  }
  EXPECT_EQ(tx.stats().tx_frames, 4u);
  EXPECT_EQ(rx.stats().rx_frames, 4u);
}

TEST_F(VcanTest, KernelFilterPassesOnlyTheMatchingIdentifiers) {
  SocketCan::Options o = Opt();
  o.filters = {{0x210, 0x7F0, false}};  // 0x210..0x21F
  SocketCan rx(o), tx(Opt());
  for (std::uint32_t id : {0x110u, 0x210u, 0x21Fu, 0x220u, 0x010u}) {
    ASSERT_EQ(tx.Send(Frame(id, {1}), 0.1), SocketCan::Result::kOk);
  }
  CanFrame extended_same_id = Frame(0x210, {2});
  extended_same_id.extended = true;  // a 29-bit 0x210 is another identifier: filtered out
  ASSERT_EQ(tx.Send(extended_same_id, 0.1), SocketCan::Result::kOk);
  CanFrame got;
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);
  EXPECT_EQ(got.id, 0x210u);
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);
  EXPECT_EQ(got.id, 0x21Fu);
  EXPECT_EQ(rx.Receive(&got, 0.05), SocketCan::Result::kTimeout);
}

TEST_F(VcanTest, ReceiveTimesOutWithoutBlockingForever) {
  SocketCan rx(Opt());
  CanFrame got;
  EXPECT_EQ(rx.Receive(&got, 0.02), SocketCan::Result::kTimeout);
  EXPECT_EQ(rx.Receive(&got, 0.0), SocketCan::Result::kTimeout);
}

TEST_F(VcanTest, InvalidFramesAreRefusedNotSent) {
  SocketCan classic(Opt(false)), rx(Opt(true));
  CanFrame fd = Frame(0x100, {1});
  fd.fd = true;
  EXPECT_EQ(classic.Send(fd, 0.1), SocketCan::Result::kError);  // FD on a classic socket
  CanFrame big = Frame(0x800, {1});                              // > 11 bits, not extended
  EXPECT_EQ(classic.Send(big, 0.1), SocketCan::Result::kError);
  CanFrame nine = Frame(0x100, {1, 2, 3, 4, 5, 6, 7, 8});
  nine.len = 9;
  EXPECT_EQ(classic.Send(nine, 0.1), SocketCan::Result::kError);
  EXPECT_EQ(classic.stats().tx_errors, 3u);
  CanFrame got;
  EXPECT_EQ(rx.Receive(&got, 0.05), SocketCan::Result::kTimeout);
}

TEST_F(VcanTest, ErrorFramesAreCountedByClassAndNeverReturnedAsData) {
  SocketCan rx(Opt());
  // A raw sender of error frames (what a CAN controller driver reports; vcan passes them on).
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(iface_.c_str()));
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto send_err = [&](std::uint32_t cls, std::uint8_t d1) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | cls;
    f.len = CAN_ERR_DLC;
    f.data[1] = d1;
    ASSERT_EQ(::write(s, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  };
  send_err(CAN_ERR_BUSOFF, 0);
  send_err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  send_err(CAN_ERR_RESTARTED, 0);
  send_err(CAN_ERR_PROT | CAN_ERR_BUSERROR, 0);
  can_frame data{};
  data.can_id = 0x42;
  data.len = 1;
  data.data[0] = 7;
  ASSERT_EQ(::write(s, &data, sizeof data), static_cast<ssize_t>(sizeof data));
  ::close(s);
  CanFrame got;
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);
  EXPECT_EQ(got.id, 0x42u);  // the four error frames before it were skipped
  EXPECT_EQ(rx.stats().error_frames, 4u);
  EXPECT_EQ(rx.stats().bus_off, 1u);
  EXPECT_EQ(rx.stats().controller_problems, 1u);
  EXPECT_EQ(rx.stats().restarted, 1u);
  EXPECT_EQ(rx.stats().protocol_violations, 1u);
  EXPECT_EQ(rx.stats().bus_errors, 1u);
  CanFrame busoff;
  busoff.error = true;
  busoff.id = CAN_ERR_BUSOFF | CAN_ERR_CRTL;
  busoff.len = 8;
  busoff.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  EXPECT_EQ(DescribeErrorFrame(busoff), "controller problem (error passive), bus-off");
}

TEST_F(VcanTest, FramesTheKernelDropsForAFullQueueAreCountedNoneVanishUnseen) {
  SocketCan::Options small = Opt();
  small.receive_buffer_bytes = 1;  // the kernel's minimum: a few frames
  SocketCan rx(small), tx(Opt());
  const int sent = 500;
  for (int i = 0; i < sent; ++i) {
    ASSERT_EQ(tx.Send(Frame(0x100, {static_cast<std::uint8_t>(i)}), 0.1), SocketCan::Result::kOk);
  }
  CanFrame got;
  while (rx.Receive(&got, 0.05) == SocketCan::Result::kOk) {
  }
  // The kernel stamps its drop count on each frame it queues: the drops after the last queued
  // one show with the next frame. Then every frame was either read or counted as dropped.
  ASSERT_EQ(tx.Send(Frame(0x100, {0xFF}), 0.1), SocketCan::Result::kOk);
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);
  EXPECT_GT(rx.stats().rx_dropped, 0u);
  EXPECT_EQ(rx.stats().rx_frames + rx.stats().rx_dropped, static_cast<std::uint64_t>(sent + 1));
}

TEST_F(VcanTest, ReconnectsByItselfWhenTheInterfaceGoesDownAndComesBack) {
  SocketCan rx(Opt()), tx(Opt());
  ASSERT_EQ(tx.Send(Frame(0x10, {1}), 0.1), SocketCan::Result::kOk);
  CanFrame got;
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);

  ASSERT_EQ(Sh("ip link set down " + iface_), 0);
  EXPECT_EQ(rx.Receive(&got, 0.05), SocketCan::Result::kDown);
  EXPECT_EQ(tx.Send(Frame(0x10, {2}), 0.05), SocketCan::Result::kDown);
  EXPECT_FALSE(rx.up());
  EXPECT_GE(rx.stats().interface_down, 1u);

  ASSERT_EQ(Sh("ip link set up " + iface_), 0);
  // Within a few reconnect intervals both ends are back, without being told.
  SocketCan::Result r = SocketCan::Result::kDown;
  for (int i = 0; i < 100 && r != SocketCan::Result::kOk; ++i) {
    r = tx.Send(Frame(0x10, {3}), 0.05);
    if (r != SocketCan::Result::kOk) ::usleep(10000);
  }
  ASSERT_EQ(r, SocketCan::Result::kOk) << tx.last_error();
  // rx reopened on its own; the frame sent after its reopen arrives.
  for (int i = 0; i < 100 && !rx.EnsureOpen(); ++i) ::usleep(10000);
  ASSERT_TRUE(rx.up());
  ASSERT_EQ(tx.Send(Frame(0x10, {4}), 0.05), SocketCan::Result::kOk);
  bool seen4 = false;
  while (rx.Receive(&got, 0.2) == SocketCan::Result::kOk) seen4 = seen4 || got.data[0] == 4;
  EXPECT_TRUE(seen4);
  EXPECT_GE(rx.stats().reconnects, 1u);
  EXPECT_GE(tx.stats().reconnects, 1u);
}

TEST_F(VcanTest, ReconnectsWhenTheInterfaceIsDeletedAndCreatedAgain) {
  SocketCan rx(Opt()), tx(Opt());
  ASSERT_EQ(Sh("ip link del dev " + iface_), 0);
  CanFrame got;
  EXPECT_EQ(rx.Receive(&got, 0.05), SocketCan::Result::kDown);
  EXPECT_EQ(tx.Send(Frame(0x11, {1}), 0.05), SocketCan::Result::kDown);
  ASSERT_EQ(Sh("ip link add dev " + iface_ + " type vcan && ip link set up " + iface_), 0);
  for (int i = 0; i < 100 && !(rx.EnsureOpen() && tx.EnsureOpen()); ++i) ::usleep(10000);
  ASSERT_TRUE(rx.up() && tx.up()) << rx.last_error() << " / " << tx.last_error();
  ASSERT_EQ(tx.Send(Frame(0x11, {9}), 0.05), SocketCan::Result::kOk);
  ASSERT_EQ(rx.Receive(&got, 1.0), SocketCan::Result::kOk);
  EXPECT_EQ(got.data[0], 9);
}

TEST(SocketCanOpen, AMissingInterfaceIsAnErrorNamingIt) {
  SocketCan::Options o;
  o.iface = "nosuchcan7";
  try {
    SocketCan s(o);
    FAIL() << "opened a missing interface";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchcan7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace steerfeel::can
