#!/usr/bin/env python3
"""Line coverage of the CAN safety stage (ctest can.safety_coverage).

Deletes old .gcda counters of the coverage build of safety.cc, runs the coverage copy of the
test suite, then gcovr filtered to the one source file; fails (exit 1) if the test binary fails,
if gcovr finds no lines for the file (a wrong filter must not pass as "100 % of nothing"), or if
line coverage is below --fail-under-line.
"""
import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--test-binary", required=True)
    ap.add_argument("--object-dir", required=True, help="where safety.cc.o and its .gcda live")
    ap.add_argument("--root", required=True, help="project source directory")
    ap.add_argument("--source", required=True, help="source file, relative to --root")
    ap.add_argument("--gcov", default="gcov")
    ap.add_argument("--fail-under-line", type=float, default=100.0)
    a = ap.parse_args()

    objects = pathlib.Path(a.object_dir)
    if not objects.is_dir():
        print(f"object directory {objects} does not exist", file=sys.stderr)
        return 1
    for old in objects.rglob("*.gcda"):
        old.unlink()

    run = subprocess.run([a.test_binary, "--gtest_brief=1"])
    if run.returncode != 0:
        print(f"{a.test_binary} failed (exit {run.returncode})", file=sys.stderr)
        return 1
    if not list(objects.rglob("*.gcda")):
        print(f"no .gcda written under {objects}: not a --coverage build?", file=sys.stderr)
        return 1

    root = pathlib.Path(a.root).resolve()
    source = (root / a.source).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        summary_json = os.path.join(tmp, "summary.json")
        cmd = [sys.executable, "-m", "gcovr", "--root", str(root),
               "--filter", re.escape(source.as_posix()) + "$",
               "--gcov-executable", a.gcov,
               "--txt", "-",  # the per-file table on stdout
               "--print-summary",
               "--json-summary", summary_json,
               "--fail-under-line", str(a.fail_under_line),
               str(objects)]
        print("+", " ".join(cmd), flush=True)
        gcovr = subprocess.run(cmd)
        with open(summary_json, encoding="utf-8") as f:
            summary = json.load(f)
    files = summary.get("files", [])
    if len(files) != 1 or files[0].get("line_total", 0) == 0:
        print(f"expected coverage of exactly {a.source} with lines, got {files}", file=sys.stderr)
        return 1
    f = files[0]
    print(f"{f['filename']}: {f['line_covered']}/{f['line_total']} lines "
          f"({f['line_percent']} %), required {a.fail_under_line} %")
    if gcovr.returncode != 0:
        print(f"gcovr failed or coverage below {a.fail_under_line} % (exit {gcovr.returncode})",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
