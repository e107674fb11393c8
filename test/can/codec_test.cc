// The CAN codec: E2E (CRC-8/SAE-J1850, counter), the physical-value wrapper on the generated
// codec, and the rig adapter. Expected bytes and CRCs are worked out by hand from the DBC's bit
// layout and checked with a separate bitwise CRC (python, not this code); the byte-for-byte
// comparison with python cantools over many values is can.codec_independent.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "steerfeel/can/codec.h"
#include "steerfeel/can/e2e.h"
#include "steerfeel/can/rig_adapter.h"

namespace steerfeel::can {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint8_t kFill = 0xA5;

std::vector<std::uint8_t> Bytes(const std::uint8_t* p, std::size_t n) { return {p, p + n}; }

// --- CRC-8/SAE-J1850 ---------------------------------------------------------------------------

TEST(CanE2e, Crc8_CheckValueIs0x4B) {
  // why: the catalogued check value of CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF).
  const char* s = "123456789";
  EXPECT_EQ(Crc8SaeJ1850(reinterpret_cast<const std::uint8_t*>(s), 9), 0x4B);
}

TEST(CanE2e, Crc8_MatchesAutosarCrcLibraryVectors) {
  // why: the SAE J1850 CRC-8 example table of the AUTOSAR CRC library specification
  // (Crc_CalculateCRC8), also reproduced by a separate bitwise implementation.
  struct V { std::vector<std::uint8_t> d; std::uint8_t crc; };
  const V vs[] = {{{0x00, 0x00, 0x00, 0x00}, 0x59},
                  {{0xF2, 0x01, 0x83}, 0x37},
                  {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
                  {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
                  {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
                  {{0x92, 0x6B, 0x55}, 0x8C},
                  {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74}};
  for (const V& v : vs) EXPECT_EQ(Crc8SaeJ1850(v.d.data(), v.d.size()), v.crc);
}

TEST(CanE2e, Crc8_EmptyIsInitXorOut) {
  // why: no byte shifted in leaves the register at init 0xFF; xorout 0xFF gives 0.
  EXPECT_EQ(Crc8SaeJ1850(nullptr, 0), 0x00);
}

TEST(CanE2e, Crc8_ContinuesWithResultXorFF) {
  const std::uint8_t a[] = {0x33, 0x22, 0x55, 0xAA};
  const std::uint8_t b[] = {0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  const std::uint8_t first = Crc8SaeJ1850(a, 4);
  // why: 0xCB is the one-shot CRC of a then b (AUTOSAR table above).
  EXPECT_EQ(Crc8SaeJ1850(b, 5, static_cast<std::uint8_t>(first ^ 0xFF)), 0xCB);
}

// --- E2E over a frame ---------------------------------------------------------------------------

TEST(CanE2e, E2eCrc_CoversDataIdLowHighThenBytes1ToDlc) {
  // FFB_TorqueCmd, DataID 0x1110, counter 5, enable 1, mode 1, 1.234 N m (raw 1234 = 0x04D2).
  // why: bitwise CRC of [0x10, 0x11, 0x35, 0xD2, 0x04, 0, 0, 0, 0] = 0x9B (python, by hand).
  std::uint8_t f[8] = {0x00, 0x35, 0xD2, 0x04, 0, 0, 0, 0};
  EXPECT_EQ(E2eCrc(0x1110, f, 8), 0x9B);
  f[0] = 0x77;  // byte 0 is not in the CRC
  EXPECT_EQ(E2eCrc(0x1110, f, 8), 0x9B);
  // why: the DataID bytes swapped are different input: a wrong order would not give 0x9B.
  EXPECT_NE(E2eCrc(0x1011, f, 8), 0x9B);
}

TEST(CanE2e, Protect_WritesCounterLowNibbleKeepsHighNibbleThenCrc) {
  std::uint8_t f[8] = {0x00, 0x3A, 0xD2, 0x04, 0, 0, 0, 0};  // stale counter 0xA in the low nibble
  ASSERT_TRUE(E2eProtect(0x1110, 5, f, 8));
  EXPECT_EQ(f[1], 0x35);  // why: bits 12..15 (0x3) kept, bits 8..11 = 5
  EXPECT_EQ(f[0], 0x9B);  // why: the hand-worked CRC of the frame above
  const E2eCheckResult c = E2eCheck(0x1110, f, 8);
  EXPECT_TRUE(c.crc_ok);
  EXPECT_EQ(c.counter, 5);
}

TEST(CanE2e, Protect_RefusesCounterAbove15AndBadDlcWritingNothing) {
  std::uint8_t f[8];
  std::memset(f, kFill, 8);
  EXPECT_FALSE(E2eProtect(0x1110, 16, f, 8));
  EXPECT_FALSE(E2eProtect(0x1110, 0, f, 1));
  EXPECT_FALSE(E2eProtect(0x1110, 0, f, 9));
  for (std::uint8_t b : f) EXPECT_EQ(b, kFill);
}

TEST(CanE2e, Check_BadDlcIsNotOk) {
  const std::uint8_t f[9] = {};
  EXPECT_FALSE(E2eCheck(0, f, 0).crc_ok);
  EXPECT_FALSE(E2eCheck(0, f, 1).crc_ok);
  EXPECT_FALSE(E2eCheck(0, f, 9).crc_ok);
}

TEST(CanE2e, AliveCounter_CountsZeroToFifteenThenWraps) {
  AliveCounter c;
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(c.peek(), i % 16);
    EXPECT_EQ(c.Next(), i % 16);  // why: +1 mod 16, first frame 0
  }
}

// --- frame constants ----------------------------------------------------------------------------

TEST(CanCodec, FrameConstants_AreTheContractTable) {
  // why: docs can_contract.md / docs/can.md frame table (the DBC itself is compared in
  // can.codec_independent, so this fails if the DBC and the contract drift apart).
  EXPECT_EQ(FfbTorqueCmd::kSpec.frame_id, 0x110u);
  EXPECT_EQ(RackPosCmd::kSpec.frame_id, 0x120u);
  EXPECT_EQ(VehSpeed::kSpec.frame_id, 0x130u);
  EXPECT_EQ(FfbStatus::kSpec.frame_id, 0x210u);
  EXPECT_EQ(RackStatus::kSpec.frame_id, 0x220u);
  EXPECT_EQ(FfbTorqueCmd::kSpec.cycle_time_ms, 1);
  EXPECT_EQ(RackPosCmd::kSpec.cycle_time_ms, 2);
  EXPECT_EQ(VehSpeed::kSpec.cycle_time_ms, 10);
  EXPECT_EQ(FfbStatus::kSpec.cycle_time_ms, 1);
  EXPECT_EQ(RackStatus::kSpec.cycle_time_ms, 2);
  EXPECT_EQ(VehSpeed::kSpec.dlc, 4);
  for (const FrameSpec& s : kFrameSpecs) {
    if (std::string(s.name) != "VEH_Speed") {
      EXPECT_EQ(s.dlc, 8) << s.name;
    }
    for (const FrameSpec& t : kFrameSpecs) {
      if (&s != &t) {
        EXPECT_NE(s.data_id, t.data_id) << s.name << " " << t.name;
      }
    }
  }
}

// --- hand-worked frames -------------------------------------------------------------------------

TEST(CanCodec, FfbTorqueCmd_HandWorkedFrame) {
  std::uint8_t out[8];
  ASSERT_TRUE(Encode(FfbTorqueCmd{true, FfbTorqueCmd::kModeTorque, 1.234}, 5, out).ok());
  // why: byte 1 = counter 5 | enable << 4 | mode << 5 = 0x35; 1234 = 0x04D2 little-endian at
  // byte 2; CRC 0x9B over [0x10, 0x11, bytes 1..7] (separate bitwise CRC).
  EXPECT_EQ(Bytes(out, 8), (std::vector<std::uint8_t>{0x9B, 0x35, 0xD2, 0x04, 0, 0, 0, 0}));
}

TEST(CanCodec, FfbTorqueCmd_NegativeIsTwosComplement) {
  std::uint8_t out[8];
  ASSERT_TRUE(Encode(FfbTorqueCmd{false, FfbTorqueCmd::kModeOff, -1.5}, 0, out).ok());
  // why: -1500 = 0xFA24 as s16.
  EXPECT_EQ(out[1], 0x00);
  EXPECT_EQ(out[2], 0x24);
  EXPECT_EQ(out[3], 0xFA);
}

TEST(CanCodec, VehSpeed_HandWorkedFrameOfFourBytes) {
  std::uint8_t out[8];
  std::memset(out, kFill, 8);
  ASSERT_TRUE(Encode(VehSpeed{27.78}, 15, out).ok());
  // why: 2778 = 0x0ADA; counter 15; CRC 0x86 over [0x30, 0x11, 0x0F, 0xDA, 0x0A]; DLC 4, so
  // bytes 4..7 untouched.
  EXPECT_EQ(Bytes(out, 8),
            (std::vector<std::uint8_t>{0x86, 0x0F, 0xDA, 0x0A, kFill, kFill, kFill, kFill}));
}

TEST(CanCodec, FfbStatus_HandWorkedFrameWithTwelveBitSignals) {
  std::uint8_t out[8];
  ASSERT_TRUE(Encode(FfbStatus{0x9, -1, -0.01, 0.01}, 3, out).ok());
  // why: byte 1 = counter 3 | faults 9 << 4 = 0x93; counts -1 = 0xFFFFFF in bytes 2..4; speed
  // raw -1 = 0xFFF in bits 40..51 (byte 5, low nibble of byte 6); torque raw 1 in bits 52..63
  // (high nibble of byte 6 = 0x1, byte 7 = 0); CRC 0xE3 over [0x10, 0x12, bytes 1..7].
  EXPECT_EQ(Bytes(out, 8),
            (std::vector<std::uint8_t>{0xE3, 0x93, 0xFF, 0xFF, 0xFF, 0xFF, 0x1F, 0x00}));
}

// --- round trips at min, max, zero, one step ----------------------------------------------------

struct PhysCase {
  const char* signal;
  double min, max, step;
};

// why: ranges and resolutions from the contract table (docs/can.md); status signals span their
// whole raw type (s12 x0.01: -2048..2047; s16 x0.001: -32768..32767; s16 x0.01).
const PhysCase kFfbTorque = {"FFB_TorqueSetpoint", -15.0, 15.0, 0.001};
const PhysCase kRackRef = {"RACK_PinionReference", -9.5, 9.5, 0.001};
const PhysCase kRackSpeedLimit = {"RACK_SpeedLimit", 0.0, 10.0, 0.001};
const PhysCase kVehSpeed = {"VEH_Speed", -100.0, 100.0, 0.01};
const PhysCase kFfbSpeed = {"FFB_Speed", -20.48, 20.47, 0.01};
const PhysCase kFfbTorqueEst = {"FFB_TorqueEstimate", -20.48, 20.47, 0.01};
const PhysCase kRackAngle = {"RACK_PinionAngle", -32.768, 32.767, 0.001};
const PhysCase kRackRate = {"RACK_PinionRate", -32.768, 32.767, 0.001};
const PhysCase kRackLoad = {"RACK_Load", -327.68, 327.67, 0.01};

std::vector<double> InRange(const PhysCase& c) {
  std::vector<double> v = {c.min, c.max, 0.0, c.step, c.min + c.step, c.max - c.step};
  if (c.min < 0.0) v.push_back(-c.step);
  return v;
}
std::vector<double> OutOfRange(const PhysCase& c) {
  return {c.min - c.step, c.max + c.step, kNaN, kInf, -kInf};
}

// Sets one physical signal of a message by DBC name.
void Set(FfbTorqueCmd* m, const char*, double v) { m->torque_setpoint_Nm = v; }
void Set(VehSpeed* m, const char*, double v) { m->speed_mps = v; }
void Set(RackPosCmd* m, const char* s, double v) {
  (std::string(s) == "RACK_SpeedLimit" ? m->speed_limit_rads : m->pinion_reference_rad) = v;
}
void Set(FfbStatus* m, const char* s, double v) {
  (std::string(s) == "FFB_Speed" ? m->speed_rads : m->torque_estimate_Nm) = v;
}
void Set(RackStatus* m, const char* s, double v) {
  const std::string n(s);
  (n == "RACK_PinionAngle" ? m->pinion_angle_rad
   : n == "RACK_PinionRate" ? m->pinion_rate_rads : m->load_Nm) = v;
}
double Get(const FfbTorqueCmd& m, const char*) { return m.torque_setpoint_Nm; }
double Get(const VehSpeed& m, const char*) { return m.speed_mps; }
double Get(const RackPosCmd& m, const char* s) {
  return std::string(s) == "RACK_SpeedLimit" ? m.speed_limit_rads : m.pinion_reference_rad;
}
double Get(const FfbStatus& m, const char* s) {
  return std::string(s) == "FFB_Speed" ? m.speed_rads : m.torque_estimate_Nm;
}
double Get(const RackStatus& m, const char* s) {
  const std::string n(s);
  return n == "RACK_PinionAngle" ? m.pinion_angle_rad
         : n == "RACK_PinionRate" ? m.pinion_rate_rads : m.load_Nm;
}

template <class T>
void CheckPhysicalSignal(const PhysCase& c) {
  SCOPED_TRACE(c.signal);
  for (double v : InRange(c)) {
    T m{};
    Set(&m, c.signal, v);
    std::uint8_t out[8];
    const EncodeResult e = Encode(m, 7, out);
    ASSERT_TRUE(e.ok()) << c.signal << " = " << v << ": " << Describe(e);
    T back{};
    const DecodeResult d = Decode(out, T::kSpec.dlc, &back);
    ASSERT_TRUE(d.ok()) << Describe(d);
    EXPECT_EQ(d.counter, 7);
    // why: v lies on the signal's grid, so it comes back to within rounding of the scale
    // multiplication, far below one step.
    EXPECT_NEAR(Get(back, c.signal), v, c.step * 1e-6) << c.signal << " = " << v;
  }
  for (double v : OutOfRange(c)) {
    T m{};
    Set(&m, c.signal, v);
    std::uint8_t out[8];
    std::memset(out, kFill, 8);
    const EncodeResult e = Encode(m, 7, out);
    EXPECT_FALSE(e.ok()) << c.signal << " = " << v;
    EXPECT_EQ(e.status, std::isfinite(v) ? CodecStatus::kOutOfRange : CodecStatus::kNonFinite);
    ASSERT_NE(e.signal, nullptr);
    EXPECT_STREQ(e.signal, c.signal);
    if (std::isfinite(v)) {
      EXPECT_EQ(e.value, v);
    } else {
      EXPECT_EQ(std::isnan(e.value), std::isnan(v));
    }
    for (std::uint8_t b : out) EXPECT_EQ(b, kFill) << "frame written for " << v;
  }
}

TEST(CanCodec, FfbTorqueCmd_TorqueSetpoint_RoundTripAndRefusals) {
  CheckPhysicalSignal<FfbTorqueCmd>(kFfbTorque);
}
TEST(CanCodec, RackPosCmd_PinionReference_RoundTripAndRefusals) {
  CheckPhysicalSignal<RackPosCmd>(kRackRef);
}
TEST(CanCodec, RackPosCmd_SpeedLimit_RoundTripAndRefusals) {
  CheckPhysicalSignal<RackPosCmd>(kRackSpeedLimit);
}
TEST(CanCodec, VehSpeed_Speed_RoundTripAndRefusals) { CheckPhysicalSignal<VehSpeed>(kVehSpeed); }
TEST(CanCodec, FfbStatus_Speed_RoundTripAndRefusals) { CheckPhysicalSignal<FfbStatus>(kFfbSpeed); }
TEST(CanCodec, FfbStatus_TorqueEstimate_RoundTripAndRefusals) {
  CheckPhysicalSignal<FfbStatus>(kFfbTorqueEst);
}
TEST(CanCodec, RackStatus_PinionAngle_RoundTripAndRefusals) {
  CheckPhysicalSignal<RackStatus>(kRackAngle);
}
TEST(CanCodec, RackStatus_PinionRate_RoundTripAndRefusals) {
  CheckPhysicalSignal<RackStatus>(kRackRate);
}
TEST(CanCodec, RackStatus_Load_RoundTripAndRefusals) { CheckPhysicalSignal<RackStatus>(kRackLoad); }

TEST(CanCodec, Encode_RoundsToNearestStep) {
  // why: 0.0016 N m is 1.6 steps of 0.001: nearest is 2 (truncation would give 1).
  std::uint8_t out[8];
  ASSERT_TRUE(Encode(FfbTorqueCmd{true, 1, 0.0016}, 0, out).ok());
  EXPECT_EQ(out[2], 2);
  EXPECT_EQ(out[3], 0);
  // why: 20.47 / 0.01 = 2046.99999... in doubles: still 2047 = 0x7FF.
  ASSERT_TRUE(Encode(FfbStatus{0, 0, 20.47, 0.0}, 0, out).ok());
  EXPECT_EQ(out[5], 0xFF);
  EXPECT_EQ(out[6] & 0x0F, 0x07);
}

TEST(CanCodec, BoolAndEnumSignals_RoundTrip) {
  for (bool en : {false, true}) {
    for (std::uint8_t mode : {FfbTorqueCmd::kModeOff, FfbTorqueCmd::kModeTorque}) {
      std::uint8_t out[8];
      ASSERT_TRUE(Encode(FfbTorqueCmd{en, mode, 0.0}, 0, out).ok());
      FfbTorqueCmd back{!en, static_cast<std::uint8_t>(1 - mode), 1.0};
      ASSERT_TRUE(Decode(out, 8, &back).ok());
      EXPECT_EQ(back.enable, en);
      EXPECT_EQ(back.mode, mode);
    }
    std::uint8_t out[8];
    ASSERT_TRUE(Encode(RackPosCmd{en, 0.0, 0.0}, 0, out).ok());
    RackPosCmd back{!en, 0.0, 0.0};
    ASSERT_TRUE(Decode(out, 8, &back).ok());
    EXPECT_EQ(back.enable, en);
    EXPECT_EQ(out[1], en ? 0x10 : 0x00);  // why: RACK_Enable is bit 12 = byte 1 bit 4
  }
}

TEST(CanCodec, FfbMode_ReservedValuesRefused) {
  for (std::uint8_t mode : {2, 3, 255}) {
    std::uint8_t out[8];
    std::memset(out, kFill, 8);
    const EncodeResult e = Encode(FfbTorqueCmd{true, mode, 0.0}, 0, out);
    EXPECT_EQ(e.status, CodecStatus::kOutOfRange);
    EXPECT_STREQ(e.signal, "FFB_Mode");
    EXPECT_EQ(e.value, mode);
    for (std::uint8_t b : out) EXPECT_EQ(b, kFill);
  }
}

TEST(CanCodec, Faults_AllFourBitsRoundTripSixteenRefused) {
  for (unsigned f = 0; f < 16; ++f) {
    std::uint8_t out[8];
    ASSERT_TRUE(Encode(FfbStatus{static_cast<std::uint8_t>(f), 0, 0.0, 0.0}, 0, out).ok());
    EXPECT_EQ(out[1] >> 4, f);  // why: FFB_Faults is bits 12..15
    FfbStatus fb{};
    ASSERT_TRUE(Decode(out, 8, &fb).ok());
    EXPECT_EQ(fb.faults, f);
    ASSERT_TRUE(Encode(RackStatus{static_cast<std::uint8_t>(f), 0.0, 0.0, 0.0}, 0, out).ok());
    RackStatus rb{};
    ASSERT_TRUE(Decode(out, 8, &rb).ok());
    EXPECT_EQ(rb.faults, f);
  }
  std::uint8_t out[8];
  EXPECT_STREQ(Encode(FfbStatus{16, 0, 0.0, 0.0}, 0, out).signal, "FFB_Faults");
  EXPECT_STREQ(Encode(RackStatus{16, 0.0, 0.0, 0.0}, 0, out).signal, "RACK_Faults");
  // why: the fault bits are the DBC's VAL_ table (1, 2, 4, 8).
  EXPECT_EQ(FfbStatus::kFaultOverTemperature | FfbStatus::kFaultOverCurrent |
                FfbStatus::kFaultEncoder | FfbStatus::kFaultCommandTimeout, 0x0F);
  EXPECT_EQ(RackStatus::kFaultOverTemperature | RackStatus::kFaultOverCurrent |
                RackStatus::kFaultPositionSensor | RackStatus::kFaultCommandTimeout, 0x0F);
}

TEST(CanCodec, RotorPosition_S24RoundTripAndRefusals) {
  // why: s24 spans -2^23 .. 2^23 - 1.
  for (std::int32_t c : {-8388608, 8388607, 0, 1, -1, 36864}) {
    std::uint8_t out[8];
    ASSERT_TRUE(Encode(FfbStatus{0, c, 0.0, 0.0}, 0, out).ok()) << c;
    FfbStatus back{};
    ASSERT_TRUE(Decode(out, 8, &back).ok());
    EXPECT_EQ(back.rotor_position_counts, c);
  }
  for (std::int32_t c : {-8388609, 8388608, std::numeric_limits<std::int32_t>::max()}) {
    std::uint8_t out[8];
    std::memset(out, kFill, 8);
    const EncodeResult e = Encode(FfbStatus{0, c, 0.0, 0.0}, 0, out);
    EXPECT_EQ(e.status, CodecStatus::kOutOfRange) << c;
    EXPECT_STREQ(e.signal, "FFB_RotorPosition");
    EXPECT_EQ(e.value, c);
    for (std::uint8_t b : out) EXPECT_EQ(b, kFill);
  }
}

TEST(CanCodec, Encode_FirstBadSignalIsNamedInDescribe) {
  std::uint8_t out[8];
  const EncodeResult e = Encode(RackPosCmd{true, 9.501, kNaN}, 0, out);
  EXPECT_STREQ(e.signal, "RACK_PinionReference");
  const std::string s = Describe(e);
  EXPECT_NE(s.find("RACK_PinionReference"), std::string::npos) << s;
  EXPECT_NE(s.find("9.501"), std::string::npos) << s;
}

// --- counter ------------------------------------------------------------------------------------

TEST(CanCodec, Counter_InBits8To11ForEveryMessageAndWraps) {
  AliveCounter ac;
  for (int i = 0; i < 33; ++i) {
    const std::uint8_t c = ac.Next();
    std::uint8_t out[8];
    ASSERT_TRUE(Encode(FfbStatus{0xF, 0, 0.0, 0.0}, c, out).ok());
    EXPECT_EQ(out[1], 0xF0 | (i % 16));  // why: counter low nibble; faults 0xF keep the high one
    FfbStatus fb{};
    EXPECT_EQ(Decode(out, 8, &fb).counter, i % 16);
    ASSERT_TRUE(Encode(VehSpeed{1.0}, c, out).ok());
    EXPECT_EQ(out[1], i % 16);
    VehSpeed vb{};
    EXPECT_EQ(Decode(out, 4, &vb).counter, i % 16);
  }
}

TEST(CanCodec, Counter_Above15Refused) {
  std::uint8_t out[8];
  std::memset(out, kFill, 8);
  const EncodeResult e = Encode(RackStatus{}, 16, out);
  EXPECT_EQ(e.status, CodecStatus::kBadCounter);
  EXPECT_STREQ(e.signal, "RACK_Status_Counter");
  EXPECT_EQ(e.value, 16);
  for (std::uint8_t b : out) EXPECT_EQ(b, kFill);
}

// --- decode refusals ----------------------------------------------------------------------------

TEST(CanCodec, Decode_RefusesWrongDlc) {
  std::uint8_t out[9] = {};
  ASSERT_TRUE(Encode(FfbTorqueCmd{true, 1, 2.0}, 1, out).ok());
  FfbTorqueCmd m{};
  for (std::size_t dlc : {0, 1, 4, 7, 9}) {
    EXPECT_EQ(Decode(out, dlc, &m).status, CodecStatus::kBadDlc) << dlc;
  }
  ASSERT_TRUE(Encode(VehSpeed{2.0}, 1, out).ok());
  VehSpeed v{};
  EXPECT_EQ(Decode(out, 8, &v).status, CodecStatus::kBadDlc);
  EXPECT_EQ(Decode(out, 3, &v).status, CodecStatus::kBadDlc);
  EXPECT_TRUE(Decode(out, 4, &v).ok());
}

TEST(CanCodec, Decode_RefusesEverySingleBitFlip) {
  std::uint8_t good[8];
  ASSERT_TRUE(Encode(RackStatus{0x2, 1.234, -0.5, 12.34}, 9, good).ok());
  for (int bit = 0; bit < 64; ++bit) {
    std::uint8_t f[8];
    std::memcpy(f, good, 8);
    f[bit / 8] = static_cast<std::uint8_t>(f[bit / 8] ^ (1u << (bit % 8)));
    RackStatus m{};
    m.load_Nm = 99.0;
    // why: a CRC with a non-trivial polynomial detects every single-bit error.
    EXPECT_EQ(Decode(f, 8, &m).status, CodecStatus::kBadCrc) << "bit " << bit;
    EXPECT_EQ(m.load_Nm, 99.0) << "out written on a refused frame";
  }
}

TEST(CanCodec, Decode_RefusesAnotherMessagesDataId) {
  std::uint8_t f[8];
  ASSERT_TRUE(Encode(FfbTorqueCmd{true, 1, 0.0}, 0, f).ok());
  // Same DLC, and zero torque decodes to valid values of FFB_Status too: only the DataID in
  // the CRC tells them apart.
  FfbStatus s{};
  EXPECT_EQ(Decode(f, 8, &s).status, CodecStatus::kBadCrc);
  RackPosCmd r{};
  EXPECT_EQ(Decode(f, 8, &r).status, CodecStatus::kBadCrc);
  // The same bytes with the CRC of a DataID one off.
  ASSERT_TRUE(E2eProtect(FfbTorqueCmd::kSpec.data_id ^ 0x0001, 0, f, 8));
  FfbTorqueCmd t{};
  EXPECT_EQ(Decode(f, 8, &t).status, CodecStatus::kBadCrc);
  ASSERT_TRUE(E2eProtect(FfbTorqueCmd::kSpec.data_id, 0, f, 8));
  EXPECT_TRUE(Decode(f, 8, &t).ok());
}

TEST(CanCodec, Decode_RefusesRawOutOfRangeWithGoodCrc) {
  // FFB_TorqueCmd with raw torque 15001 (0x3A99) and mode 1, properly protected.
  std::uint8_t f[8] = {0, 0x30, 0x99, 0x3A, 0, 0, 0, 0};
  ASSERT_TRUE(E2eProtect(0x1110, 0, f, 8));
  FfbTorqueCmd m{};
  DecodeResult d = Decode(f, 8, &m);
  EXPECT_EQ(d.status, CodecStatus::kOutOfRange);
  EXPECT_STREQ(d.signal, "FFB_TorqueSetpoint");
  EXPECT_EQ(d.value, 15001);
  // Mode 3 (reserved).
  std::uint8_t g[8] = {0, 0x70, 0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(E2eProtect(0x1110, 0, g, 8));
  d = Decode(g, 8, &m);
  EXPECT_EQ(d.status, CodecStatus::kOutOfRange);
  EXPECT_STREQ(d.signal, "FFB_Mode");
  // VEH_Speed raw -10001 (0xD8EF).
  std::uint8_t h[4] = {0, 0, 0xEF, 0xD8};
  ASSERT_TRUE(E2eProtect(0x1130, 0, h, 4));
  VehSpeed v{};
  d = Decode(h, 4, &v);
  EXPECT_EQ(d.status, CodecStatus::kOutOfRange);
  EXPECT_STREQ(d.signal, "VEH_Speed");
  EXPECT_EQ(d.value, -10001);
}

// --- rig adapter --------------------------------------------------------------------------------

TEST(CanRigAdapter, CountsToWheelAngle_OneWheelTurnIs36864Counts) {
  const RigAdapterParams p;  // 4096 counts/rotor rev, 1:9
  EXPECT_NO_THROW(p.Validate());
  // why: one wheel revolution = 9 rotor revolutions = 9 x 4096 = 36864 counts = 2 pi rad.
  EXPECT_NEAR(WheelAngleFromRotorCounts(36864, p), 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(WheelAngleFromRotorCounts(-9216, p), -std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(WheelAngleFromRotorCounts(0, p), 0.0);
  // why: one count = 2 pi / 36864 = 1.70442309765e-4 rad (python math.pi).
  EXPECT_NEAR(WheelAngleFromRotorCounts(1, p), 1.7044230976507e-4, 1e-16);
}

TEST(CanRigAdapter, WheelAngleToCounts_RoundsAndRoundTrips) {
  const RigAdapterParams p;
  std::int32_t c = 0;
  ASSERT_TRUE(RotorCountsFromWheelAngle(std::numbers::pi, p, &c));
  EXPECT_EQ(c, 18432);  // why: half a wheel turn
  ASSERT_TRUE(RotorCountsFromWheelAngle(-0.6 * 1.7044230976507e-4, p, &c));
  EXPECT_EQ(c, -1);  // why: -0.6 count rounds to the nearest count, -1
  for (std::int32_t n : {-8388608, -36865, -1, 0, 1, 12345, 8388607}) {
    ASSERT_TRUE(RotorCountsFromWheelAngle(WheelAngleFromRotorCounts(n, p), p, &c));
    EXPECT_EQ(c, n);
  }
}

TEST(CanRigAdapter, NegativeRatioFlipsDirection) {
  RigAdapterParams p;
  p.gearbox_ratio = -9.0;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_NEAR(WheelAngleFromRotorCounts(36864, p), -2.0 * std::numbers::pi, 1e-12);
}

TEST(CanRigAdapter, WheelAngleToCounts_RefusesNonFiniteAndOverflow) {
  const RigAdapterParams p;
  std::int32_t c = 77;
  EXPECT_FALSE(RotorCountsFromWheelAngle(kNaN, p, &c));
  EXPECT_FALSE(RotorCountsFromWheelAngle(kInf, p, &c));
  EXPECT_FALSE(RotorCountsFromWheelAngle(-kInf, p, &c));
  // why: 2^31 counts = 2^31 / 36864 turns = 366000 rad: past int32.
  EXPECT_FALSE(RotorCountsFromWheelAngle(4.0e5, p, &c));
  EXPECT_EQ(c, 77);
}

TEST(CanRigAdapter, Validate_NamesFieldAndValue) {
  RigAdapterParams p;
  p.counts_per_rev = 0;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("counts_per_rev = 0"), std::string::npos) << e.what();
  }
  p = RigAdapterParams{};
  for (double r : {0.0, kNaN, kInf}) {
    p.gearbox_ratio = r;
    try {
      p.Validate();
      FAIL() << "no throw for " << r;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("gearbox_ratio"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace steerfeel::can
