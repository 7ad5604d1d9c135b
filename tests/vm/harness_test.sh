#!/usr/bin/env bash
# Tests of run-in-vm itself: exit codes come through, a VM that cannot boot
# fails clearly within its boot timeout, a command past its timeout is stopped.
set -u
vm="$(dirname "$0")/run-in-vm"
fail=0
check() { if [ "$2" = "$3" ]; then echo "ok: $1"; else echo "FAIL: $1 (got '$2', want '$3')"; fail=1; fi; }

"$vm" --vm -- sh -c 'exit 3'; check "exit 3 in the VM is run-in-vm's exit code" "$?" 3

"$vm" --vm -- sh -c 'ip -br link show vcan0 | grep -q UP'; check "vcan0 is up in the VM" "$?" 0

start=$SECONDS
out=$("$vm" --vm --initrd /dev/null --boot-timeout 20 -- true 2>&1); rc=$?
check "a VM that cannot boot is an error (125)" "$rc" 125
check "and it fails within its boot timeout" "$(( SECONDS - start <= 40 ))" 1
echo "$out" | tail -n 1 | grep -q -E 'did not boot|exited before booting'; check "with a clear message" "$?" 0

"$vm" --vm --timeout 3 -- sleep 60; check "a command past --timeout gives 124" "$?" 124
exit $fail
