#!/bin/sh
# vcan.exit_status: tools/vcan-vm returns its command's exit status (here 3) and passes the
# command's stdout and stderr through, each to its own stream.
# usage: vcan_exit_status.sh /path/to/tools/vcan-vm
set -u
vm=${1:?usage: vcan_exit_status.sh /path/to/tools/vcan-vm}
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
fail() {
  echo "vcan_exit_status: FAIL: $*" >&2
  echo "--- stdout:" >&2; cat "$out" >&2
  echo "--- stderr:" >&2; cat "$err" >&2
  exit 1
}

"$vm" --timeout 120 -- sh -c 'echo "to stdout: $0 $1"; echo "to stderr: in the vcan box" >&2; exit 3' \
  'two words' 'x"y' > "$out" 2> "$err"
rc=$?
[ "$rc" -eq 3 ] || fail "exit status $rc, expected 3"
[ "$(cat "$out")" = 'to stdout: two words x"y' ] || fail "stdout is not the command's"
grep -qx 'to stderr: in the vcan box' "$err" || fail "stderr lacks the command's line"
grep -q 'to stdout' "$err" && fail "stdout leaked into stderr"
echo "vcan_exit_status: OK (exit 3, stdout and stderr passed through)"
