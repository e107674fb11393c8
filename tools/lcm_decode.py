#!/usr/bin/env python3
"""Decode an LCM event log of steerfeel's channels, independently of the C++ code.

Reads LOG with LCM's own Python reader (lcm.EventLog) and decodes every event with
the lcm-gen Python types of lcmtypes/ (package steerfeel): the channel names the
type (STEERFEEL_RIG_STATE -> rig_state_t, ...); an event on another channel is
decoded by its fingerprint if it matches one of the types, else it is counted as
foreign. The types are imported from --types DIR (lcm-gen's --ppath folder,
build/lcmtypes/python), else from STEERFEEL_LCM_PYTHONPATH, else from PYTHONPATH.

With -o OUT_DIR: one CSV per channel, OUT_DIR/CHANNEL.csv, with the columns
event, offset, timestamp_us, then the message's fields in .lcm order (an array
field F[n] becomes F_0 .. F_{n-1}; booleans 0/1; doubles as Python's repr, the
shortest text that reads back to the same double). Each file is streamed to a
temporary name as the log is read (memory does not grow with the log) and renamed
into place at the end. Without -o (or with --summary) a summary
is printed: events, bytes, and per channel the type, count and first/last
timestamp.

Events that do not decode (wrong fingerprint for their channel, too short, bytes
left over) are reported on stderr, one line each with the event number, the byte
offset and the channel, as are bytes after the last whole event (a truncated
log: LCM's reader stops there without a word). Exit status: 0 everything
decoded, 1 some event did not decode or the log is truncated or unreadable,
2 bad usage.
"""

import argparse
import csv
import importlib
import io
import os
import sys
import tempfile


CHANNEL_TYPES = {
    "STEERFEEL_RIG_STATE": "rig_state_t",
    "STEERFEEL_VEHICLE_STATE": "vehicle_state_t",
    "STEERFEEL_FEEDBACK_CMD": "feedback_cmd_t",
    "STEERFEEL_FEEL_DEBUG": "feel_debug_t",
    "STEERFEEL_STATUS": "status_t",
}


def load_types(types_dir):
    """{type name: class} of the lcm-gen Python modules (package steerfeel)."""
    if types_dir:
        sys.path.insert(0, types_dir)
    elif os.environ.get("STEERFEEL_LCM_PYTHONPATH"):
        sys.path.insert(0, os.environ["STEERFEEL_LCM_PYTHONPATH"])
    types = {}
    for name in CHANNEL_TYPES.values():
        module = importlib.import_module("steerfeel." + name)
        types[name] = getattr(module, name)
    return types


def decode_exact(cls, data):
    """The message, or raises ValueError if data is not exactly one whole cls."""
    buf = io.BytesIO(data)
    try:
        msg = cls.decode(buf)
    except Exception as e:  # struct.error for a short message, ValueError for a fingerprint
        raise ValueError(f"not a {cls.__name__} ({e or type(e).__name__})") from None
    left = len(data) - buf.tell()
    if left:
        raise ValueError(f"{left} bytes left over after a {cls.__name__}")
    return msg


def fields_of(msg):
    """[(column, value)] of a message's fields in .lcm order; arrays are flattened."""
    out = []
    for name in msg.__slots__:
        v = getattr(msg, name)
        if isinstance(v, (list, tuple)):
            out.extend((f"{name}_{i}", x) for i, x in enumerate(v))
        else:
            out.append((name, v))
    return out


def text(v):
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    return str(v)


class CsvSinks:
    """OUT_DIR/CHANNEL.csv, one per channel, streamed to temporary files beside them (opened
    at a channel's first message) and renamed into place by close(); removed by abort()."""

    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.open = {}  # channel -> (file, csv writer, temporary path, final path)
        if out_dir:
            os.makedirs(out_dir, exist_ok=True)

    def write(self, channel, event, offset, timestamp, msg):
        if not self.out_dir:
            return
        if channel not in self.open:
            final = os.path.join(self.out_dir, channel + ".csv")
            fd, tmp = tempfile.mkstemp(dir=self.out_dir, prefix="." + channel + ".csv.",
                                       suffix=".tmp")
            f = os.fdopen(fd, "w", encoding="utf-8", newline="")
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["event", "offset", "timestamp_us"] + [c for c, _ in fields_of(msg)])
            self.open[channel] = (f, w, tmp, final)
        self.open[channel][1].writerow([event, offset, timestamp] +
                                       [text(v) for _, v in fields_of(msg)])

    def close(self):
        """Renames every file into place; returns the final paths, sorted."""
        done = []
        for f, _, tmp, final in self.open.values():
            f.close()
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, final)
            done.append(final)
        self.open = {}
        return sorted(done)

    def abort(self):
        for f, _, tmp, _ in self.open.values():
            f.close()
            try:
                os.unlink(tmp)
            except OSError:
                pass
        self.open = {}


def _umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def read_log(path, types, sinks):
    """(channels, problems, size): channels maps a channel to {type, count, first, last
    timestamps}; every decoded message goes to sinks as it is read (memory does not grow with
    the log); problems are strings naming event, offset and channel."""
    import lcm

    if not os.path.isfile(path):
        raise OSError(f"{path}: no such file")
    log = lcm.EventLog(path, "r")
    size = log.size()
    by_fingerprint = {cls._get_packed_fingerprint(): cls for cls in types.values()}
    channels, problems = {}, []
    offset = log.tell()
    while True:
        ev = log.read_next_event()
        if ev is None:
            break
        where = f"{path}: event {ev.eventnum} at byte {offset} on {ev.channel}"
        cls = types.get(CHANNEL_TYPES.get(ev.channel, ""))
        if cls is None:
            cls = by_fingerprint.get(bytes(ev.data[:8]))
        if cls is None:
            problems.append(f"{where}: foreign channel, no known type's fingerprint")
        else:
            try:
                msg = decode_exact(cls, ev.data)
            except ValueError as e:
                problems.append(f"{where}: does not decode: {e}")
            else:
                ch = channels.setdefault(ev.channel, {"type": cls.__name__, "count": 0,
                                                      "first": ev.timestamp})
                ch["count"] += 1
                ch["last"] = ev.timestamp
                sinks.write(ev.channel, ev.eventnum, offset, ev.timestamp, msg)
        offset = log.tell()
    log.close()
    if offset < size:
        problems.append(f"{path}: byte {offset}: {size - offset} bytes after the last whole "
                        "event (a truncated or corrupt log)")
    elif offset == 0:
        problems.append(f"{path}: byte 0: no LCM event (not an LCM log?)")
    return channels, problems, size


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", metavar="LOG", help="LCM event log")
    p.add_argument("-o", "--out", metavar="OUT_DIR", help="write OUT_DIR/CHANNEL.csv")
    p.add_argument("--types", metavar="DIR",
                   help="folder of lcm-gen's Python modules (default: $STEERFEEL_LCM_PYTHONPATH)")
    p.add_argument("--summary", action="store_true", help="print the summary (also with -o)")
    args = p.parse_args(argv)
    try:
        types = load_types(args.types)
    except ImportError as e:
        print(f"lcm_decode: error: cannot import the lcm-gen types ({e}); give --types DIR or "
              "set STEERFEEL_LCM_PYTHONPATH", file=sys.stderr)
        return 2
    sinks = CsvSinks(args.out)
    try:
        channels, problems, size = read_log(args.log, types, sinks)
        written = sinks.close()
    except (OSError, IOError, ValueError) as e:
        sinks.abort()
        print(f"lcm_decode: error: {e}", file=sys.stderr)
        return 1
    except BaseException:
        sinks.abort()
        raise
    if args.summary or not args.out:
        n = sum(ch["count"] for ch in channels.values())
        print(f"{args.log}: {size} bytes, {n} events decoded, {len(problems)} problems")
        for channel, ch in sorted(channels.items()):
            print(f"  {channel:28s} {ch['type']:16s} {ch['count']:8d} events, "
                  f"t = {ch['first']} .. {ch['last']} us")
    for path in written:
        print(path)
    for msg in problems:
        print(f"lcm_decode: {msg}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
