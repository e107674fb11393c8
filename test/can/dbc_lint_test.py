#!/usr/bin/env python3
"""can.dbc_lint: the CAN database keeps the rig's conventions (docs/can.md, the CAN contract).

Every cyclic message: GenMsgCycleTime and E2E_DataID set on it (not only the default), DataIDs
unique; `<Msg>_CRC` an unsigned 8-bit byte-aligned signal at byte 0; `<Msg>_Counter` an unsigned
4-bit signal at bits 8..11. Classic CAN, 11-bit IDs, DLC <= 8, Intel byte order. Every message
and signal has a comment; every scaled signal an SI unit. The frames and signal names are the
contract's. The lint is also run on broken copies of the DBC, which it must reject.

usage: dbc_lint_test.py DBC
"""
import sys

import cantools

# The contract table (frame names, IDs, cycle times, DLCs and signal names are fixed there).
CONTRACT = {
    "FFB_TorqueCmd": (0x110, 1, 8, ["FFB_Enable", "FFB_Mode", "FFB_TorqueSetpoint"]),
    "RACK_PosCmd": (0x120, 2, 8, ["RACK_Enable", "RACK_PinionReference", "RACK_SpeedLimit"]),
    "VEH_Speed": (0x130, 10, 4, ["VEH_Speed"]),
    "FFB_Status": (0x210, 1, 8,
                   ["FFB_Faults", "FFB_RotorPosition", "FFB_Speed", "FFB_TorqueEstimate"]),
    "RACK_Status": (0x220, 2, 8,
                    ["RACK_Faults", "RACK_PinionAngle", "RACK_PinionRate", "RACK_Load"]),
}
SI_UNITS = {"Nm", "rad", "rad/s", "m/s", "counts"}


def lint(db):
    errors = []
    err = errors.append
    ids = {}
    names = {m.name for m in db.messages}
    if names != set(CONTRACT):
        err(f"messages {sorted(names)} != contract {sorted(CONTRACT)}")
    for m in db.messages:
        where = f"{m.name} (0x{m.frame_id:X})"
        if m.is_extended_frame or m.frame_id > 0x7FF:
            err(f"{where}: not an 11-bit ID")
        if m.length > 8:
            err(f"{where}: DLC {m.length} > 8 (classic CAN)")
        if not m.comment:
            err(f"{where}: no comment")
        attrs = m.dbc.attributes if m.dbc else {}
        cycle = attrs["GenMsgCycleTime"].value if "GenMsgCycleTime" in attrs else None
        if not cycle:
            err(f"{where}: no GenMsgCycleTime attribute on the message")
            continue  # not cyclic: the E2E rules below are for cyclic messages
        did = attrs["E2E_DataID"].value if "E2E_DataID" in attrs else None
        if did is None:
            err(f"{where}: no E2E_DataID attribute on the message")
        elif not 0 <= did <= 0xFFFF:
            err(f"{where}: E2E_DataID {did} is not 16 bit")
        elif did in ids:
            err(f"{where}: E2E_DataID 0x{did:04X} also used by {ids[did]}")
        else:
            ids[did] = m.name
        sig = {s.name: s for s in m.signals}
        crc = sig.get(m.name + "_CRC")
        if crc is None:
            err(f"{where}: no {m.name}_CRC signal")
        elif (crc.start, crc.length, crc.is_signed, crc.byte_order, crc.scale, crc.offset) != (
                0, 8, False, "little_endian", 1, 0):
            err(f"{where}: {crc.name} is not an unsigned 8-bit signal at byte 0 "
                f"(start {crc.start}, length {crc.length}, signed {crc.is_signed})")
        ctr = sig.get(m.name + "_Counter")
        if ctr is None:
            err(f"{where}: no {m.name}_Counter signal")
        elif (ctr.start, ctr.length, ctr.is_signed, ctr.byte_order, ctr.scale, ctr.offset) != (
                8, 4, False, "little_endian", 1, 0):
            err(f"{where}: {ctr.name} is not an unsigned 4-bit signal at bits 8..11 "
                f"(start {ctr.start}, length {ctr.length})")
        if m.name in CONTRACT:
            fid, cyc, dlc, payload = CONTRACT[m.name]
            if (m.frame_id, cycle, m.length) != (fid, cyc, dlc):
                err(f"{where}: ID/cycle/DLC {m.frame_id:#x}/{cycle}/{m.length} != contract "
                    f"{fid:#x}/{cyc}/{dlc}")
            have = [s.name for s in m.signals if s not in (crc, ctr)]
            if have != payload:
                err(f"{where}: signals {have} != contract {payload}")
        for s in m.signals:
            if s.byte_order != "little_endian":
                err(f"{where}: {s.name} is not Intel byte order")
            if not s.comment:
                err(f"{where}: {s.name} has no comment")
            if s.minimum is None or s.maximum is None:
                err(f"{where}: {s.name} has no range")
            if s.scale != 1 and s.unit not in SI_UNITS:
                err(f"{where}: {s.name} unit {s.unit!r} is not one of {sorted(SI_UNITS)}")
    return errors


def broken_copies(text):
    """DBC texts that each break one rule (the lint must catch every one)."""
    yield "counter 5 bit", text.replace(
        "FFB_Status_Counter : 8|4@1+", "FFB_Status_Counter : 8|5@1+", 1).replace(
        "FFB_Faults : 12|4@1+", "FFB_Faults : 13|3@1+", 1)
    yield "CRC not at byte 0", text.replace(
        "FFB_TorqueCmd_CRC : 0|8@1+", "FFB_TorqueCmd_CRC : 32|8@1+", 1)
    yield "CRC 7 bit", text.replace("RACK_Status_CRC : 0|8@1+", "RACK_Status_CRC : 0|7@1+", 1)
    yield "no cycle time", text.replace('BA_ "GenMsgCycleTime" BO_ 288 2;\n', "", 1)
    yield "no data id", text.replace('BA_ "E2E_DataID" BO_ 544 4640;\n', "", 1)
    yield "duplicate data id", text.replace('BA_ "E2E_DataID" BO_ 544 4640;',
                                            'BA_ "E2E_DataID" BO_ 544 4368;', 1)
    yield "no signal comment", "\n".join(
        line for line in text.splitlines() if not line.startswith("CM_ SG_ 528 FFB_Speed "))
    yield "signal renamed", text.replace("RACK_PinionRate", "RACK_Rate")
    yield "non-SI unit", text.replace('[-100|100] "m/s"', '[-100|100] "km/h"', 1)


def main():
    path = sys.argv[1]
    db = cantools.database.load_file(path, strict=True)
    errors = lint(db)
    for e in errors:
        print("FAIL", e)
    text = open(path, encoding="utf-8").read()
    for what, broken in broken_copies(text):
        if broken == text:
            errors.append(f"self-test '{what}': the replacement did not apply")
            print("FAIL", errors[-1])
            continue
        found = lint(cantools.database.load_string(broken, database_format="dbc", strict=True))
        if not found:
            errors.append(f"self-test '{what}': the lint accepted a broken DBC")
            print("FAIL", errors[-1])
        else:
            print(f"self-test '{what}': rejected ({found[0]})")
    if errors:
        return 1
    print(f"{path}: {len(db.messages)} messages, E2E and contract conventions hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
