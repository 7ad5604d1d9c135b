#!/usr/bin/env bash
# The closed loop on Debian's PREEMPT_RT kernel, with the packaged daemon under
# systemd as PID 1 in the test VM (run by vm_test.sh with --kernel-package
# linux-image-rt-amd64): friction-0.5 in decel mode agrees with brake-sim and
# stays inside the paper's envelope. Under TCG this shows that the daemon and
# its set-up work on an RT kernel, not its latency.
#   rt_kernel_checks.sh RESULTS_DIR
set -u
results=$1
mkdir -p "$results"
. "$(dirname "$0")/vm_lib.sh"

check "the kernel is PREEMPT_RT ($(uname -r))" grep -q PREEMPT_RT /proc/version
check "dpkg -i installs the package" dpkg_ -i "$deb"
relax_watchdog 30s
check "the service starts" started
priority=$(configured_priority)
check "a thread runs SCHED_FIFO at the configured priority $priority" test "$(fifo_threads "$(main_pid)" "$priority")" -ge 1

start_recorder friction-0.5
brake-plant --config "$config" --scenario friction-0.5 --json >"$results/plant.json" 2>"$results/plant.err"
plant_rc=$?
stop_recorder friction-0.5
cat "$results/plant.err"
check "brake-plant stopped the train (exit 0)" test "$plant_rc" = 0
brake-sim --config "$config" --scenario friction-0.5 --mode decel --json >"$results/sim.json"
key() { sed -n "s/.*\"$1\":\(\"[^\"]*\"\|[-0-9.e+]*\).*/\1/p" "$results/$2.json" | tail -n 1; }
can_max=$(key max_inst_decel_diff plant) sim_max=$(key max_inst_decel_diff sim)
echo "max_inst_decel_diff: over CAN $can_max, lockstep $sim_max"
check "the gateway ran in decel mode" test "$(key mode plant)" = '"decel"'
abs_within() { awk -v x="$1" -v y="$2" 'BEGIN { x = x < 0 ? -x : x; exit !(x != "" && x <= y) }'; }
check "inside the paper's 0.12 envelope" abs_within "$can_max" 0.12
# Bus timing moves beta's 0.05 dead-zone steps by one either way, so the band
# is one step, as in system_vcan (0.035 worse has been measured here, with 17
# of brake-plant's periods late under TCG).
check "no more than one dead-zone step (0.05) worse than lockstep" abs_within "$can_max" "$(awk -v s="$sim_max" 'BEGIN { print (s < 0 ? -s : s) + 0.05 }')"
decodes_clean() { brakectl decode --strict "$results/friction-0.5.log" >/dev/null 2>&1; }
check "the whole candump decodes without E2E errors" decodes_clean
check "systemctl stop" systemctl stop "$unit"
check "the journal shows 0 loop allocations" no_loop_allocations
finish
