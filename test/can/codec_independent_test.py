#!/usr/bin/env python3
"""can.codec_independent: the C++ codec (can_codec_dump) against python cantools, byte for byte.

cantools encodes the physical values from the DBC itself (its own packing and rounding, not the
generated C); it knows nothing of E2E, so the CRC is computed here with a separate bitwise
CRC-8/SAE-J1850 over [E2E_DataID low, E2E_DataID high, bytes 1..DLC-1], and the counter goes in
as the <Msg>_Counter signal. Also: the C++ frame constants (IDs, DLCs, cycle times, DataIDs)
equal the DBC's; out-of-range and non-finite values are refused by both; frames built here
decode in C++ to cantools' values, and raw values outside the DBC range are refused.

usage: codec_independent_test.py CAN_CODEC_DUMP DBC
"""
import math
import random
import subprocess
import sys

import cantools


def crc8_sae_j1850(data):
    """Bitwise CRC-8/SAE-J1850: poly 0x1D, init 0xFF, no reflection, xorout 0xFF."""
    reg = 0xFF
    for byte in data:
        reg ^= byte
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg ^ 0xFF


assert crc8_sae_j1850(b"123456789") == 0x4B  # the catalogued check value


def data_id(msg):
    return msg.dbc.attributes["E2E_DataID"].value


def e2e_signals(msg):
    return msg.name + "_CRC", msg.name + "_Counter"


def payload_signals(msg):
    crc, ctr = e2e_signals(msg)
    return [s for s in msg.signals if s.name not in (crc, ctr)]


def protect(msg, frame):
    did = data_id(msg)
    frame = bytearray(frame)
    frame[0] = crc8_sae_j1850(bytes([did & 0xFF, did >> 8]) + bytes(frame[1:]))
    return bytes(frame)


def expected_frame(msg, counter, values):
    crc, ctr = e2e_signals(msg)
    sig = {crc: 0, ctr: counter}
    sig.update({s.name: v for s, v in zip(payload_signals(msg), values)})
    return protect(msg, msg.encode(sig, strict=True))


def is_integer_signal(s):
    return s.scale == 1 and s.offset == 0


def fmt(v):
    return repr(float(v)) if not isinstance(v, int) else str(v)


def in_range_values(s, rng, n_random):
    lo, hi, step = s.minimum, s.maximum, s.scale
    vals = [lo, hi]
    if lo <= 0 <= hi:
        vals.append(0)
    if is_integer_signal(s):
        lo, hi = int(lo), int(hi)
        vals = [lo, hi] + ([0] if lo <= 0 <= hi else []) + [min(hi, lo + 1), max(lo, hi - 1)]
        vals += [rng.randint(lo, hi) for _ in range(n_random)]
        return vals
    vals += [lo + step, hi - step]
    if lo < step <= hi:
        vals.append(step)
    if lo <= -step < hi:
        vals.append(-step)
    # Off-grid values too: both sides must round the same way (no exact ties at this density).
    vals += [rng.uniform(lo, hi) for _ in range(n_random)]
    return vals


def out_of_range_values(s, rng):
    lo, hi, step = s.minimum, s.maximum, s.scale
    vals = [lo - step, hi + step, lo - 1000 * step, hi + 1e6]
    if is_integer_signal(s):
        # Only what the C++ field can hold (a bool has no out-of-range value; the dump refuses
        # to convert anything its field type cannot represent rather than wrap it).
        if s.length == 1:
            return []
        ctype_lo, ctype_hi = (0, 255) if not s.is_signed and s.length <= 8 else (-2**31, 2**31 - 1)
        return [int(v) for v in vals + [ctype_hi] if ctype_lo <= v <= ctype_hi]
    return vals + [rng.uniform(hi + step, hi + 100), float("nan"), float("inf"), float("-inf")]


def main():
    dump, dbc_path = sys.argv[1], sys.argv[2]
    db = cantools.database.load_file(dbc_path, strict=True)
    rng = random.Random(20261217)
    lines, checks = ["spec"], []  # checks[i] judges the answer to enc/dec line i+1

    for msg in db.messages:
        sigs = payload_signals(msg)
        # 1. in range: each signal walks its edge and random values, the others random.
        for i, s in enumerate(sigs):
            for v in in_range_values(s, rng, 60):
                values = []
                for j, t in enumerate(sigs):
                    if j == i:
                        values.append(v)
                    else:
                        values.append(in_range_values(t, rng, 1)[-1])
                counter = rng.randrange(16)
                exp = expected_frame(msg, counter, values).hex().upper()
                lines.append(f"enc {msg.name} {counter} " + " ".join(fmt(x) for x in values))
                checks.append(("enc", msg.name, values, counter, f"ok {exp}"))
        # 2. out of range / non-finite: refused, naming the signal; cantools refuses too.
        for i, s in enumerate(sigs):
            for v in out_of_range_values(s, rng):
                values = [0 if t.minimum <= 0 <= t.maximum else t.minimum for t in sigs]
                values[i] = v
                if math.isfinite(v):
                    try:
                        expected_frame(msg, 0, values)
                        raise AssertionError(f"cantools accepted {s.name} = {v}")
                    except cantools.database.EncodeError:
                        pass
                    status = "out_of_the_DBC_range"
                else:
                    status = "non-finite"
                lines.append(f"enc {msg.name} 0 " + " ".join(fmt(x) for x in values))
                checks.append(("enc", msg.name, values, 0, f"refused {status} {s.name}"))
        # 3. decode: frames built here -> C++ values equal cantools' decode.
        for _ in range(100):
            values = [in_range_values(t, rng, 1)[-1] for t in sigs]
            counter = rng.randrange(16)
            frame = expected_frame(msg, counter, values)
            dec = msg.decode(frame, decode_choices=False, scaling=True)
            exp = [dec[t.name] for t in sigs]
            lines.append(f"dec {msg.name} {frame.hex().upper()}")
            checks.append(("dec", msg.name, exp, counter, None))
        # 4. decode: raw value just outside the DBC range, correct CRC -> refused.
        for s in sigs:
            raw_lo = round((s.minimum - s.offset) / s.scale)
            raw_hi = round((s.maximum - s.offset) / s.scale)
            type_lo = -(1 << (s.length - 1)) if s.is_signed else 0
            type_hi = (1 << (s.length - 1)) - 1 if s.is_signed else (1 << s.length) - 1
            for raw in (raw_lo - 1, raw_hi + 1):
                if not type_lo <= raw <= type_hi:
                    continue  # the range is the whole raw type: nothing outside it fits
                crc, ctr = e2e_signals(msg)
                sig = {crc: 0, ctr: 3}
                sig.update({t.name: 0 for t in sigs})
                sig[s.name] = raw
                frame = protect(msg, msg.encode(sig, scaling=False, strict=False))
                lines.append(f"dec {msg.name} {frame.hex().upper()}")
                checks.append(("dec_refused", msg.name, raw, 3,
                               f"refused out_of_the_DBC_range {s.name}"))
        # 5. decode: one bit flipped -> refused; wrong DLC -> refused.
        frame = expected_frame(msg, 1, [in_range_values(t, rng, 1)[-1] for t in sigs])
        for bit in range(8 * msg.length):
            f = bytearray(frame)
            f[bit // 8] ^= 1 << (bit % 8)
            lines.append(f"dec {msg.name} {bytes(f).hex().upper()}")
            checks.append(("dec_refused", msg.name, bit, 1, "refused E2E_CRC_mismatch -"))
        for dlc in (msg.length - 1, msg.length + 1):
            f = (frame + b"\x00")[:dlc]
            lines.append(f"dec {msg.name} {f.hex().upper()}")
            checks.append(("dec_refused", msg.name, dlc, 1, "refused wrong_DLC -"))

    proc = subprocess.run([dump], input="\n".join(lines) + "\n", capture_output=True, text=True,
                          check=True)
    out = proc.stdout.splitlines()
    failures = []

    # Frame constants: C++ (generated macros + DataIDs) against the DBC.
    end = out.index("end")
    specs = {}
    for line in out[:end]:
        _, name, fid, dlc, cycle, did = line.split()
        specs[name] = (int(fid), int(dlc), int(cycle), int(did))
    dbc_specs = {m.name: (m.frame_id, m.length, m.cycle_time, data_id(m)) for m in db.messages}
    if specs != dbc_specs:
        failures.append(f"frame constants: C++ {specs} != DBC {dbc_specs}")
    answers = out[end + 1:]
    if len(answers) != len(checks):
        failures.append(f"{len(answers)} answers for {len(checks)} lines")

    for (kind, name, vals, counter, want), got in zip(checks, answers):
        if kind == "dec":
            parts = got.split()
            ok = parts[0] == "ok" and int(parts[1]) == counter and len(parts) == 2 + len(vals)
            if ok:
                ok = all(float(p) == float(v) for p, v in zip(parts[2:], vals))
            if not ok:
                failures.append(f"dec {name}: C++ '{got}', cantools counter {counter} {vals}")
        elif got != want:
            failures.append(f"{kind} {name} {vals} counter {counter}: C++ '{got}', want '{want}'")

    n = {k: sum(1 for c in checks if c[0] == k) for k in ("enc", "dec", "dec_refused")}
    print(f"{len(db.messages)} messages; {n['enc']} encodes, {n['dec']} decodes, "
          f"{n['dec_refused']} refused decodes compared with cantools")
    for f in failures[:30]:
        print("FAIL", f)
    if failures:
        print(f"{len(failures)} failures")
        return 1
    print("all equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
