#include "steerfeel/can/e2e.h"

#include <array>

namespace steerfeel::can {
namespace {

constexpr std::uint8_t kPoly = 0x1D;

// MSB-first (no reflection) table: kTable[b] = CRC register after shifting in byte b from 0.
constexpr std::array<std::uint8_t, 256> MakeTable() {
  std::array<std::uint8_t, 256> t{};
  for (unsigned b = 0; b < 256; ++b) {
    unsigned r = b;
    for (int i = 0; i < 8; ++i) r = (r & 0x80u) ? ((r << 1) ^ kPoly) & 0xFFu : (r << 1) & 0xFFu;
    t[b] = static_cast<std::uint8_t>(r);
  }
  return t;
}
constexpr std::array<std::uint8_t, 256> kTable = MakeTable();

bool DlcOk(std::size_t dlc) { return dlc >= kE2eMinDlc && dlc <= kE2eMaxDlc; }

}  // namespace

std::uint8_t Crc8SaeJ1850(const std::uint8_t* data, std::size_t n, std::uint8_t start) {
  std::uint8_t r = start;
  for (std::size_t i = 0; i < n; ++i) r = kTable[static_cast<std::uint8_t>(r ^ data[i])];
  return static_cast<std::uint8_t>(r ^ 0xFFu);
}

std::uint8_t E2eCrc(std::uint16_t data_id, const std::uint8_t* frame, std::size_t dlc) {
  if (!DlcOk(dlc)) return 0;
  const std::uint8_t id[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                              static_cast<std::uint8_t>(data_id >> 8)};
  const std::uint8_t head = Crc8SaeJ1850(id, 2);
  return Crc8SaeJ1850(frame + 1, dlc - 1, static_cast<std::uint8_t>(head ^ 0xFFu));
}

bool E2eProtect(std::uint16_t data_id, std::uint8_t counter, std::uint8_t* frame, std::size_t dlc) {
  if (!DlcOk(dlc) || counter >= kE2eCounterModulo) return false;
  frame[1] = static_cast<std::uint8_t>((frame[1] & 0xF0u) | counter);
  frame[0] = E2eCrc(data_id, frame, dlc);
  return true;
}

E2eCheckResult E2eCheck(std::uint16_t data_id, const std::uint8_t* frame, std::size_t dlc) {
  E2eCheckResult r;
  if (!DlcOk(dlc)) return r;
  r.crc_ok = frame[0] == E2eCrc(data_id, frame, dlc);
  r.counter = static_cast<std::uint8_t>(frame[1] & 0x0Fu);
  return r;
}

}  // namespace steerfeel::can
