#!/bin/sh
# PID 1 of the tools/vcan-vm initramfs (busybox). Loads the CAN, 9p and virtio modules, mounts
# the host root read-only at /newroot (9p tag "hostroot"), a tmpfs on /tmp, the control share
# (tag "ctl") at /tmp/.vcan-vm and the writable shares it lists, brings up lo and vcan0, then
# runs /tmp/.vcan-vm/run.sh chrooted into the host root and records its exit status in
# /tmp/.vcan-vm/rc. Messages go to the serial console, which the host keeps in console.log.
/bin/busybox --install -s /bin
export PATH=/bin
R=/newroot
C=$R/tmp/.vcan-vm
O=trans=virtio,version=9p2000.L,msize=512000

halt_vm() {
  sync
  poweroff -f
  reboot -f
}
# The host reads the reason from the console (lines starting "vcan-vm-init: ").
fail() {
  echo "vcan-vm-init: $*"
  halt_vm
}

mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev

while read -r m; do
  insmod "/modules/$m" || fail "insmod $m failed"
done < /modules/order

mkdir -p $R
mount -t 9p -o $O,ro,cache=loose hostroot $R || fail "cannot mount the host root (9p tag hostroot)"
mount -t tmpfs -o mode=1777 tmpfs $R/tmp || fail "cannot mount a tmpfs on /tmp"
mkdir -p $C
mount -t 9p -o $O,rw,cache=none ctl $C || fail "cannot mount the control share (9p tag ctl)"

mount -t proc proc $R/proc || fail "cannot mount /proc"
mount -t sysfs sysfs $R/sys || fail "cannot mount /sys"
mount -t devtmpfs devtmpfs $R/dev || fail "cannot mount /dev"
mkdir -p $R/dev/pts $R/dev/shm
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts $R/dev/pts
mount -t tmpfs -o mode=1777 tmpfs $R/dev/shm
mount -t tmpfs -o mode=755 tmpfs $R/run

# Writable shares: one "TAG PATH" per line, parents before children (after the tmpfs mounts,
# so a share below /tmp, /run or /dev/shm is not hidden by them).
while read -r tag path; do
  [ -n "$tag" ] || continue
  mkdir -p "$R$path" || fail "cannot create the mount point $path"
  mount -t 9p -o $O,rw,cache=mmap "$tag" "$R$path" || fail "cannot mount $path (9p tag $tag)"
done < $C/shares
hostname vcan-vm

# lo (multicast on, 224.0.0.0/4 routed to it: LCM udpm with ttl=0 stays inside the VM) and vcan0,
# with the host's iproute2.
chroot $R /bin/sh -c '
  set -e
  ip link set dev lo up
  ip link set dev lo multicast on
  ip route add 224.0.0.0/4 dev lo
  ip link add dev vcan0 type vcan
  ip link set dev vcan0 up
' > $C/setup.log 2>&1 || fail "cannot bring up lo and vcan0: $(cat $C/setup.log)"

echo ready > $C/ready
chroot $R /usr/bin/env -i /bin/sh /tmp/.vcan-vm/run.sh < /dev/null > $C/stdout 2> $C/stderr
echo $? > $C/rc.tmp
mv $C/rc.tmp $C/rc
halt_vm
