#!/usr/bin/env bash
# A check script of this folder under systemd as PID 1 in the test VM, with
# the CPack package in the VM's layer (where vm_lib.sh expects it). Results
# (candump logs, the journal) stay in BUILD_DIR/systemd-results/NAME.
#   vm_test.sh SOURCE_DIR BUILD_DIR CHECKS [RUN-IN-VM OPTIONS...]
set -euo pipefail
src=$1 build=$2 checks=$3; shift 3
name=$(basename "$checks" .sh)
work=$(mktemp -d "$build/$name.XXXXXX")
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/pkg" >/dev/null) || { echo "FAIL: cpack" >&2; exit 1; }
mkdir -p "$work/layer/var/cache/brake-gateway-test"
cp "$work"/pkg/brake-gateway_*.deb "$work/layer/var/cache/brake-gateway-test/brake-gateway.deb"
results=$build/systemd-results/$name
rm -rf "$results"
exec "$src/tests/vm/run-in-vm" --systemd --layer "$work/layer" --ifaces can0,can1 --timeout 600 "$@" -- "$checks" "$results"
