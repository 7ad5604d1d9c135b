# Shared by the checks that run under systemd as PID 1 in the test VM
# (tests/vm/run-in-vm --systemd): verdicts, the installed service, the bus.
# The package comes in through the VM's layer; results go to $results on the
# project's writable share.
deb=/var/cache/brake-gateway-test/brake-gateway.deb
unit=brake-gatewayd.service
config=/etc/brake-gateway/brake-gateway.toml
iface=can0
failures=0

ok() { echo "ok [${SECONDS} s]: $*"; }
bad() { echo "FAIL [${SECONDS} s]: $*"; failures=$((failures + 1)); }
# check DESCRIPTION COMMAND...: the command's success is the verdict.
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
finish() {
  journalctl --no-pager -o short-monotonic >"$results/journal.txt" 2>&1 || true
  if [ $failures = 0 ]; then echo "all checks passed"; else echo "$failures checks failed"; fi
  exit $((failures > 0))
}

now_s() { date +%s.%N; }
prop() { systemctl show -P "$1" "$unit"; }
main_pid() { prop MainPID; }
# wait_until SECONDS COMMAND...: poll every 100 ms.
wait_until() {
  local deadline=$((SECONDS + $1)); shift
  until "$@"; do [ $SECONDS -lt $deadline ] || return 1; sleep 0.1; done
}
running() { [ "$(prop ActiveState)/$(prop SubState)" = active/running ]; }
started() { systemctl start "$unit" && running; }
journal_says() { journalctl -u "$unit" -o cat | grep -q -E "$1"; }
no_loop_allocations() { journalctl -u "$unit" -o cat | grep 'heap allocations in the running loop' | tail -n 1 | grep -q 'loop: 0;'; }
# fifo_threads PID PRIORITY: how many of its threads run SCHED_FIFO at PRIORITY.
fifo_threads() { for s in /proc/"$1"/task/*/stat; do sed 's/.*) //' "$s" | awk '{ print $39, $38 }'; done | grep -c "^1 $2$"; }
configured_priority() { awk -F'[= ]+' '$1 == "priority" { print $2; exit }' "$config"; }
# dpkg without its progress lines; they are in dpkg.log, shown on failure.
dpkg_() { dpkg "$@" </dev/null >>"$results/dpkg.log" 2>&1 || { tail -n 20 "$results/dpkg.log"; return 1; }; }

# A drop-in for the checks that are not about the watchdog: under TCG a loaded
# host makes the 10 ms loop overrun, the daemon stops feeding its 1 s watchdog
# (as designed) and systemd would restart it in the middle of another check.
relax_watchdog() {
  mkdir -p "/etc/systemd/system/$unit.d"
  printf '[Service]\nWatchdogSec=%s\n' "$1" >"/etc/systemd/system/$unit.d/test-watchdog.conf"
  systemctl daemon-reload
}
strict_watchdog() { rm -f "/etc/systemd/system/$unit.d/test-watchdog.conf"; systemctl daemon-reload; }

# Every frame on the bus with its timestamp, decoded by brakectl.
start_recorder() { candump -L -r 4194304 "$iface" >"$results/$1.log" & recorder=$!; sleep 0.3; }
stop_recorder() { sleep 0.2; kill "$recorder"; wait "$recorder" 2>/dev/null; brakectl decode "$results/$1.log" >"$results/$1.txt" 2>/dev/null; }
# Frames the gateway sent (CarTarget 0x400.., GatewayStatus/Health/Supervision 0x500..).
gateway_frames() { grep -c -E ' [45]0[0-9A-F]#' "$results/$1.log"; }
