#pragma once
// End-to-end (E2E) protection of the rig's CAN frames (config/can/steerfeel_rig.dbc, docs/can.md):
//   byte 0      = CRC-8/SAE-J1850 over [DataID low byte, DataID high byte, bytes 1..dlc-1]
//   bits 8..11  = alive counter (low nibble of byte 1), +1 mod 16 per frame sent
// The DataID (message attribute E2E_DataID) is never sent: it enters only the CRC, so a frame
// checked with another message's DataID fails even if its bytes happen to fit.
//
// CRC-8/SAE-J1850: poly 0x1D, init 0xFF, no reflection, xorout 0xFF; check("123456789") = 0x4B.
// Pure functions, no allocation, no exceptions (per-tick code).

#include <cstddef>
#include <cstdint>

namespace steerfeel::can {

/// CRC-8/SAE-J1850 of data[0..n). `start` is the initial shift-register value (0xFF for the
/// standard CRC); the result is the register XOR 0xFF. To continue a CRC over a second block,
/// pass the first result XOR 0xFF as `start`.
std::uint8_t Crc8SaeJ1850(const std::uint8_t* data, std::size_t n, std::uint8_t start = 0xFF);

/// Smallest and largest frame the E2E scheme covers: the CRC byte and the counter byte, up to
/// a classic CAN frame.
inline constexpr std::size_t kE2eMinDlc = 2;
inline constexpr std::size_t kE2eMaxDlc = 8;
inline constexpr std::uint8_t kE2eCounterModulo = 16;

/// The E2E CRC of a frame: CRC-8/SAE-J1850 over [data_id & 0xFF, data_id >> 8,
/// frame[1..dlc-1]] (byte 0, the CRC itself, excluded). 0 if dlc is outside [2, 8].
std::uint8_t E2eCrc(std::uint16_t data_id, const std::uint8_t* frame, std::size_t dlc);

/// Writes `counter` into bits 8..11 (keeping bits 12..15) and then the CRC into byte 0.
/// Returns false, writing nothing, if counter > 15 or dlc is outside [2, 8].
bool E2eProtect(std::uint16_t data_id, std::uint8_t counter, std::uint8_t* frame, std::size_t dlc);

struct E2eCheckResult {
  bool crc_ok = false;        // byte 0 equals E2eCrc(data_id, frame, dlc); false for a bad dlc
  std::uint8_t counter = 0;   // bits 8..11 (0 for a bad dlc)
};

/// Checks byte 0 against the CRC and reads the counter. The caller judges the counter
/// (sequence, timeout): this only says where it is.
E2eCheckResult E2eCheck(std::uint16_t data_id, const std::uint8_t* frame, std::size_t dlc);

/// The sender's alive counter: Next() gives 0, 1, ..., 15, 0, ...
class AliveCounter {
 public:
  /// The counter for the next frame, then advances it (mod 16).
  std::uint8_t Next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1u) % kE2eCounterModulo);
    return c;
  }
  /// The counter Next() will give, without advancing.
  std::uint8_t peek() const { return value_; }

 private:
  std::uint8_t value_ = 0;
};

}  // namespace steerfeel::can
