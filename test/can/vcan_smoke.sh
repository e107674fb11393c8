#!/bin/sh
# vcan.smoke (runs under tools/vcan-vm): vcan0 is a vcan link and UP; a frame sent with cansend
# is seen by a candump started before it; as root, a second interface (vcan1) can be created.
set -u
fail() { echo "vcan_smoke: FAIL: $*" >&2; exit 1; }

# Prints `ip -details link show DEV` and checks that DEV is UP, a CAN link and of type vcan.
check_link() {
  dev=$1
  details=$(ip -details link show "$dev" 2>&1) || fail "ip -details link show $dev: $details"
  echo "$details"
  echo "$details" | head -n 1 | grep -Eq "^[0-9]+: $dev: <([^>]*,)?UP(,[^>]*)?>" ||
    fail "$dev is not UP"
  echo "$details" | grep -Eq '^[[:space:]]+link/can( |$)' || fail "$dev is not a CAN link"
  echo "$details" | grep -Eq '^[[:space:]]+vcan( |$)' || fail "$dev is not of type vcan"
}

# Waits (up to 10 s) until a CAN_RAW socket has a receive filter on DEV (candump is listening).
wait_receiver() {
  i=0
  while [ $i -lt 100 ]; do
    grep -Eq "^[[:space:]]*$1[[:space:]]" /proc/net/can/rcvlist_all 2>/dev/null && return 0
    sleep 0.1
    i=$((i + 1))
  done
  fail "no receiver on $1 after 10 s (is candump running?)"
}

# Sends FRAME on DEV with cansend and expects candump -L to log exactly "(<time>) DEV FRAME".
send_and_see() {
  dev=$1 frame=$2
  log=$(mktemp)
  candump -L "$dev" > "$log" 2>&1 &
  pid=$!
  wait_receiver "$dev"
  cansend "$dev" "$frame" || { kill "$pid"; fail "cansend $dev $frame failed"; }
  i=0
  while [ $i -lt 100 ] && ! grep -q "$frame" "$log"; do sleep 0.1; i=$((i + 1)); done
  kill "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  echo "candump -L $dev:"
  cat "$log"
  grep -Eq "^\([0-9]+\.[0-9]{6}\) $dev $frame\$" "$log" ||
    { rm -f "$log"; fail "candump did not log '$dev $frame'"; }
  [ "$(wc -l < "$log")" -eq 1 ] || { rm -f "$log"; fail "candump logged more than the one frame"; }
  rm -f "$log"
}

for tool in ip candump cansend; do
  command -v $tool > /dev/null || fail "$tool not found (can-utils, iproute2: tools/setup.sh)"
done
check_link vcan0
send_and_see vcan0 '123#DEADBEEF'

if [ "$(id -u)" -eq 0 ]; then
  ip link add dev vcan1 type vcan || fail "cannot create vcan1"
  ip link set dev vcan1 up || fail "cannot bring vcan1 up"
  check_link vcan1
  send_and_see vcan1 '7FF#0102030405060708'
  ip link del dev vcan1 || fail "cannot delete vcan1"
else
  echo "vcan_smoke: not root, vcan1 not tried"
fi
echo "vcan_smoke: OK"
