#!/usr/bin/env bash
# Boots Debian's own kernel once in a throwaway qemu VM (the build machines' kernel has no
# CAN), with vcan0/vcan1 up, and runs a command there: the vcan tests. Recipe and figures:
# docs/architecture.md "vcan tests in a VM".
#
#   run_vm_tests.sh --work DIR [--bin FILE]... [--data PATH]... [--host PATH]...
#                   [--timeout SECONDS] -- COMMAND...
#
# --bin files land in /fovea/bin (with every shared library `ldd` lists), --data files
# and folders in /fovea/data (SRC=DEST puts SRC at /fovea/data/DEST), --host files and
# folders at their own path (a Qt plugin with the libraries it loads, fonts, /etc/fonts);
# COMMAND runs in /tmp of the VM with PATH=/fovea/bin:/bin:/usr/bin. The
# result is read from the serial console: exit 0 only when the marker line says the
# command exited 0. Anything else (no marker, a failed command, a qemu error) exits 1
# and prints the whole console log. It boots with KVM where /dev/kvm is writable and falls
# back to TCG when the kernel does not come up under KVM; FOVEA_VM_ACCEL=kvm|tcg forces one.
set -euo pipefail

work=""; timeout_s=600; bins=(); data=(); hosted=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --work) work="$2"; shift 2 ;;
        --bin) bins+=("$2"); shift 2 ;;
        --data) data+=("$2"); shift 2 ;;
        --host) hosted+=("$2"); shift 2 ;;
        --timeout) timeout_s="$2"; shift 2 ;;
        --) shift; break ;;
        *) echo "run_vm_tests.sh: unknown argument '$1'" >&2; exit 2 ;;
    esac
done
[[ -n "$work" && $# -gt 0 ]] || { echo "usage: run_vm_tests.sh --work DIR [--bin F]... [--data D] -- CMD..." >&2; exit 2; }
command=("$@")

fail() { echo "run_vm_tests.sh: $*" >&2; exit 1; }
for tool in qemu-system-x86_64 cpio gzip; do
    command -v "$tool" >/dev/null || fail "'$tool' is missing (make deps installs qemu-system-x86 and cpio)"
done
busybox=$(command -v busybox || true)
[[ -x /bin/busybox ]] && busybox=/bin/busybox
[[ -n "$busybox" ]] || fail "busybox is missing (make deps installs busybox-static)"
if ldd "$busybox" >/dev/null 2>&1; then fail "$busybox is not static (install busybox-static)"; fi

# The newest installed Debian kernel that ships the CAN modules.
kver=""
for k in $(ls /lib/modules 2>/dev/null | sort -V -r); do
    if [[ -e /boot/vmlinuz-$k ]] && ls /lib/modules/"$k"/kernel/net/can/can.ko* >/dev/null 2>&1; then
        kver="$k"; break
    fi
done
[[ -n "$kver" ]] || fail "no /boot/vmlinuz-<version> with CAN modules under /lib/modules (make deps installs linux-image-amd64)"
kernel=/boot/vmlinuz-$kver
[[ -r "$kernel" ]] || fail "$kernel is not readable"
moddir=/lib/modules/$kver

root="$work/initramfs"
rm -rf "$root"
mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,proc,sys,dev,tmp,lib/modules,fovea/bin,fovea/data}
cp "$busybox" "$root/bin/busybox"
ln -s busybox "$root/bin/sh"  # /init needs a shell before busybox installs its links

# Modules with their dependencies (modules.dep), in load order, decompressed when the
# kernel package ships them compressed (busybox insmod takes plain .ko only).
declare -A loaded=()
order=()
resolve() {
    local rel="$1" line deps d
    [[ -n "${loaded[$rel]:-}" ]] && return 0
    loaded[$rel]=1
    line=$(grep -E "^${rel//./\\.}:" "$moddir/modules.dep" || true)
    [[ -n "$line" ]] || fail "$rel is not in $moddir/modules.dep"
    deps=${line#*:}
    for d in $deps; do resolve "$d"; done
    order+=("$rel")
}
for name in can can-dev can-raw vcan; do
    rel=$(cd "$moddir" && ls kernel/net/can/"$name".ko* kernel/drivers/net/can/"$name".ko* \
          kernel/drivers/net/can/dev/"$name".ko* 2>/dev/null | head -n1 || true)
    [[ -n "$rel" ]] || fail "module $name not found under $moddir"
    resolve "$rel"
done
: > "$root/modules.order"
for rel in "${order[@]}"; do
    base=$(basename "$rel"); plain=${base%%.ko*}.ko
    case "$base" in
        *.ko) cp "$moddir/$rel" "$root/lib/modules/$plain" ;;
        *.ko.xz) xz -dc "$moddir/$rel" > "$root/lib/modules/$plain" ;;
        *.ko.zst) zstd -qdc "$moddir/$rel" > "$root/lib/modules/$plain" ;;
        *.ko.gz) gzip -dc "$moddir/$rel" > "$root/lib/modules/$plain" ;;
        *) fail "do not know how to unpack $rel" ;;
    esac
    echo "$plain" >> "$root/modules.order"
done

# Binaries and the libraries they load, at the same paths as on the host.
copy_libs() {
    local lib
    for lib in $(ldd "$1" 2>/dev/null | grep -oE '/[^ ]+' || true); do
        [[ -e "$root$lib" ]] && continue
        mkdir -p "$root$(dirname "$lib")"
        cp -L "$lib" "$root$lib"
    done
}
for tool in cangen candump canplayer cansend canbusload; do
    path=$(command -v "$tool" || true)
    [[ -n "$path" ]] || fail "'$tool' is missing (make deps installs can-utils)"
    cp "$path" "$root/usr/bin/"; copy_libs "$path"
done
for b in "${bins[@]}"; do
    [[ -x "$b" ]] || fail "--bin $b is not an executable"
    cp "$b" "$root/fovea/bin/"; copy_libs "$b"
done
for h in "${hosted[@]}"; do
    [[ -e "$h" ]] || fail "--host $h does not exist"
    mkdir -p "$root$(dirname "$h")"
    cp -rL "$h" "$root$h"
    while IFS= read -r -d '' f; do copy_libs "$f"; done < <(find "$h" -name '*.so*' -print0)
done
for d in "${data[@]}"; do
    src=${d%%=*}; dest=""
    [[ "$d" == *=* ]] && dest=${d#*=}
    [[ -e "$src" ]] || fail "--data $src does not exist"
    mkdir -p "$root/fovea/data/$(dirname "${dest:-x}")"
    cp -r "$src" "$root/fovea/data/$dest"
done

marker="FOVEA_VM_RESULT"
booted="fovea vm: booted"  # init's first line: the kernel came up
{
    echo '#!/bin/sh'
    echo '/bin/busybox --install -s /bin 2>/dev/null'
    echo "echo $booted"
    echo 'export PATH=/fovea/bin:/bin:/usr/bin'
    echo 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev'
    echo 'mount -t tmpfs -o size=512m tmp /tmp'
    echo 'for m in $(cat /modules.order); do insmod /lib/modules/$m || echo "insmod $m failed"; done'
    echo 'for i in vcan0 vcan1; do ip link add dev $i type vcan && ip link set $i mtu 72 && ip link set up $i; done'
    echo 'ip -d link show'
    echo 'cd /tmp'
    printf 'echo "fovea vm: running:'; printf ' %q' "${command[@]}"; echo '"'
    printf '%q ' "${command[@]}"; echo
    echo 'rc=$?'
    echo "echo \"$marker rc=\$rc\""
    echo 'poweroff -f'
} > "$root/init"
chmod +x "$root/init"

(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) > "$work/initrd.gz"

log="$work/console.log"
# One boot with `accel` for at most `seconds`; qemu_rc is its exit status. With kvm, a boot
# whose init has not spoken within kvm_boot_s is given up (qemu_rc 125): some hosts offer a
# /dev/kvm on which the guest kernel hangs after the BIOS (seen on a nested host without
# SSE3 in KVM's CPUID), and TCG then boots in its place.
kvm_boot_s=60
boot() {
    local accel="$1" seconds="$2" pid waited=0
    echo "run_vm_tests.sh: booting $kernel ($accel) with $(du -h "$work/initrd.gz" | cut -f1) initramfs; console: $log"
    timeout "$seconds" qemu-system-x86_64 -accel "$accel" -nographic -no-reboot -m 1536 -smp 2 \
        -kernel "$kernel" -initrd "$work/initrd.gz" \
        -append "console=ttyS0 quiet loglevel=3 panic=-1" < /dev/null > "$log" 2>&1 &
    pid=$!
    if [[ "$accel" == kvm ]]; then
        while kill -0 "$pid" 2>/dev/null && ! grep -aqF "$booted" "$log"; do
            if (( waited >= kvm_boot_s )); then
                kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
                echo "run_vm_tests.sh: the kernel did not come up under kvm within ${kvm_boot_s} s"
                qemu_rc=125
                return
            fi
            sleep 1; waited=$((waited + 1))
        done
    fi
    wait "$pid"; qemu_rc=$?
}
accel="${FOVEA_VM_ACCEL:-}"
[[ -z "$accel" ]] && { [[ -w /dev/kvm ]] && accel=kvm || accel=tcg; }
start=$(date +%s)
set +e
boot "$accel" "$timeout_s"
if [[ $qemu_rc -eq 125 && -z "${FOVEA_VM_ACCEL:-}" ]]; then
    start=$(date +%s)
    boot tcg "$timeout_s"
fi
set -e
echo "run_vm_tests.sh: VM ran $(( $(date +%s) - start )) s (qemu exit $qemu_rc)"

result=$(grep -aoE "$marker rc=[0-9]+" "$log" | tail -n1 || true)
if [[ "$result" == "$marker rc=0" ]]; then
    tr -d '\r' < "$log" | sed -n '/^fovea vm: running/,$p'
    echo "run_vm_tests.sh: PASS"
    exit 0
fi
echo "----- console log ($log) -----"
tr -d '\r' < "$log"
echo "------------------------------"
if [[ -z "$result" ]]; then
    [[ $qemu_rc -eq 124 ]] && fail "no result marker: the VM did not finish within ${timeout_s}s"
    fail "no result marker in the console log (qemu exit $qemu_rc)"
fi
fail "the tests inside the VM failed ($result)"
