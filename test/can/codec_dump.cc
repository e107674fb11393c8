// can_codec_dump: the C++ codec driven line by line from stdin, for the independent check
// against python cantools (test/can/codec_independent_test.py). Lines:
//   spec                              -> "spec NAME ID DLC CYCLE_MS DATA_ID" per message
//   enc MSG COUNTER V1 V2 ...         -> "ok HEX" | "refused STATUS SIGNAL"
//   dec MSG HEX                       -> "ok COUNTER V1 V2 ..." | "refused STATUS SIGNAL"
// Values are the message's signals after CRC and counter, in DBC order (integers and bools as
// numbers); output doubles in %.17g.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "steerfeel/can/codec.h"

namespace {

using namespace steerfeel::can;

std::string Hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02X", p[i]);
    s += b;
  }
  return s;
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string Refused(CodecStatus s, const char* signal) {
  std::string st = ToString(s);
  for (char& c : st) if (c == ' ') c = '_';
  return "refused " + st + " " + (signal != nullptr ? signal : "-");
}

template <class T>
std::string Enc(const T& m, int counter) {
  std::uint8_t out[8];
  const EncodeResult r = Encode(m, static_cast<std::uint8_t>(counter), out);
  if (!r.ok()) return Refused(r.status, r.signal);
  return "ok " + Hex(out, T::kSpec.dlc);
}

template <class I32, class U8, class B1>
std::string Encode1(const std::string& msg, int counter, const std::vector<double>& v, I32 i32,
                    U8 u8, B1 b1) {
  const std::size_t n = v.size();
  if (msg == "FFB_TorqueCmd" && n == 3) return Enc(FfbTorqueCmd{b1(v[0]), u8(v[1]), v[2]}, counter);
  if (msg == "RACK_PosCmd" && n == 3) return Enc(RackPosCmd{b1(v[0]), v[1], v[2]}, counter);
  if (msg == "VEH_Speed" && n == 1) return Enc(VehSpeed{v[0]}, counter);
  if (msg == "FFB_Status" && n == 4) {
    return Enc(FfbStatus{u8(v[0]), i32(v[1]), v[2], v[3]}, counter);
  }
  if (msg == "RACK_Status" && n == 4) return Enc(RackStatus{u8(v[0]), v[1], v[2], v[3]}, counter);
  return "error bad enc line";
}

std::string Line(const std::string& line) {
  std::istringstream in(line);
  std::string cmd, msg;
  in >> cmd;
  if (cmd == "spec") {
    std::string s;
    for (const FrameSpec& f : kFrameSpecs) {
      s += "spec " + std::string(f.name) + " " + std::to_string(f.frame_id) + " " +
           std::to_string(f.dlc) + " " + std::to_string(f.cycle_time_ms) + " " +
           std::to_string(f.data_id) + "\n";
    }
    s += "end";
    return s;
  }
  in >> msg;
  if (cmd == "enc") {
    int counter = 0;
    in >> counter;
    std::vector<double> v;
    std::string tok;
    // strtod, not operator>>: it reads "nan" and "inf" too.
    while (in >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
    // Integer fields: a value the C++ field type cannot hold exactly is a harness error, never
    // wrapped or clamped into something the codec might accept.
    bool representable = true;
    auto i32 = [&](double d) {
      if (!(d >= -2147483648.0 && d <= 2147483647.0) || d != std::trunc(d)) representable = false;
      return representable ? static_cast<std::int32_t>(d) : 0;
    };
    auto u8 = [&](double d) {
      if (!(d >= 0.0 && d <= 255.0) || d != std::trunc(d)) representable = false;
      return representable ? static_cast<std::uint8_t>(d) : std::uint8_t{0};
    };
    auto b1 = [&](double d) {
      if (d != 0.0 && d != 1.0) representable = false;
      return d == 1.0;
    };
    std::string r = Encode1(msg, counter, v, i32, u8, b1);
    return representable ? r : "error unrepresentable value";
  }
  if (cmd == "dec") {
    std::string hex;
    in >> hex;
    std::vector<std::uint8_t> d;
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
      d.push_back(static_cast<std::uint8_t>(std::strtoul(hex.substr(i, 2).c_str(), nullptr, 16)));
    }
    DecodeResult r;
    std::string vals;
    if (msg == "FFB_TorqueCmd") {
      FfbTorqueCmd m{};
      r = Decode(d.data(), d.size(), &m);
      vals = Num(m.enable) + " " + Num(m.mode) + " " + Num(m.torque_setpoint_Nm);
    } else if (msg == "RACK_PosCmd") {
      RackPosCmd m{};
      r = Decode(d.data(), d.size(), &m);
      vals = Num(m.enable) + " " + Num(m.pinion_reference_rad) + " " + Num(m.speed_limit_rads);
    } else if (msg == "VEH_Speed") {
      VehSpeed m{};
      r = Decode(d.data(), d.size(), &m);
      vals = Num(m.speed_mps);
    } else if (msg == "FFB_Status") {
      FfbStatus m{};
      r = Decode(d.data(), d.size(), &m);
      vals = Num(m.faults) + " " + Num(m.rotor_position_counts) + " " + Num(m.speed_rads) + " " +
             Num(m.torque_estimate_Nm);
    } else if (msg == "RACK_Status") {
      RackStatus m{};
      r = Decode(d.data(), d.size(), &m);
      vals = Num(m.faults) + " " + Num(m.pinion_angle_rad) + " " + Num(m.pinion_rate_rads) + " " +
             Num(m.load_Nm);
    } else {
      return "error bad dec line";
    }
    if (!r.ok()) return Refused(r.status, r.signal);
    return "ok " + std::to_string(r.counter) + " " + vals;
  }
  return "error unknown command";
}

}  // namespace

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    std::cout << Line(line) << "\n";
  }
  return 0;
}
