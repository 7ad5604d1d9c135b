#!/usr/bin/env bash
# The service as an operator meets it, under systemd as PID 1 in the test VM
# (run by service_test.sh through tests/vm/run-in-vm --systemd): install the
# package, start, status, journal, the sandbox observed from outside the
# process, UDS from a tester, the watchdog and Restart= with brake-plant closing the loop, stop,
# the fault memory across restarts and on a full disk, the event recordings
# read by other tools, a bad configuration, upgrade, remove and purge.
#   service_checks.sh RESULTS_DIR
set -u
results=$1
mkdir -p "$results"
. "$(dirname "$0")/vm_lib.sh"
export DEBIAN_FRONTEND=noninteractive

echo "== install =="
check "dpkg -i installs the package" dpkg_ -i "$deb"
check "the postinst created the user brake-gateway" getent passwd brake-gateway
check "the unit is enabled" test "$(systemctl is-enabled "$unit")" = enabled
check "it is not started before the operator starts it" test "$(prop ActiveState)" = inactive
check "the configuration is a conffile in place" \
  bash -c "dpkg-query -W -f='\${Conffiles}' brake-gateway | grep -q '$config' && test -s '$config'"
uid=$(id -u brake-gateway) gid=$(id -g brake-gateway)
priority=$(configured_priority)

echo "== start, status, journal =="
relax_watchdog 30s
check "systemctl start returns after READY=1 with the unit active (running)" started
sleep 1.5   # no train on the bus yet: its inputs go stale, a warning
status=$(systemctl status --no-pager "$unit" 2>&1 | grep 'Status:')
echo "systemctl status: $status"
check "systemctl status shows the STATUS= text with mode and faults" \
  grep -q -E 'Status: "mode=[a-z]+.* faults=[a-z_,]+' <<<"$status"
logged() { journalctl -u "$unit" -p "$1..$1" -o cat | grep -q -E "$2"; }
check "a warning is in the journal at priority warning" logged warning '^faults: ' 
ip link set "$iface" down; sleep 0.5; ip link set "$iface" up; sleep 0.5
check "an error is in the journal at priority err" logged err "CAN interface $iface is down"
check "an info line is at priority info" logged info "^running on $iface: mode decel"

echo "== the sandbox, observed from outside the process =="
pid=$(main_pid)
st=/proc/$pid/status
check "runs as user brake-gateway ($uid)" grep -q -P "^Uid:\t$uid\t$uid\t$uid\t$uid$" "$st"
check "and group brake-gateway ($gid)" grep -q -P "^Gid:\t$gid\t$gid\t$gid\t$gid$" "$st"
for c in CapInh CapPrm CapEff CapBnd CapAmb; do
  check "$c is empty" grep -q -P "^$c:\t0+$" "$st"
done
check "no new privileges" grep -q -P '^NoNewPrivs:\t1$' "$st"
check "a seccomp filter is on" grep -q -P '^Seccomp:\t2$' "$st"
check "a thread runs SCHED_FIFO at the configured priority $priority" test "$(fifo_threads "$pid" "$priority")" -ge 1
# Per mapping, from one read of smaps: those with resident pages that are
# not locked (no "lo" in VmFlags). The kernel's own [vdso] and [vvar] cannot
# be locked (VM_DONTEXPAND) and do not count.
unlocked=$(awk '/^[0-9a-f]+-[0-9a-f]+ / { name = NF >= 6 ? $6 : "[anon]" } /^Rss:/ { rss = $2 }
  /^VmFlags:/ { if (rss > 0 && !/ lo( |$)/ && name != "[vdso]" && name != "[vvar]") printf "%s:%dkB ", name, rss }' \
  "/proc/$pid/smaps")
echo "VmLck $(awk '/^VmLck:/ { print $2 }' "$st") kB, VmRSS $(awk '/^VmRSS:/ { print $2 }' "$st") kB;" \
  "resident, not locked: ${unlocked:-none}"
check "its memory is locked (every mapping with resident pages)" test -z "$unlocked"
# Writes as the daemon's user in the daemon's own mount namespace.
as_daemon() { nsenter -t "$pid" -m -- setpriv --reuid="$uid" --regid="$gid" --clear-groups "$@" 2>/dev/null; }
cannot_write() { ! as_daemon touch "$1"; }
for f in /etc/brake-gateway/probe /usr/probe /var/lib/probe /var/probe /probe /root/probe /home/probe /run/probe; do
  check "cannot write $f" cannot_write "$f"
done
check "can write its state directory /var/lib/brake-gateway" as_daemon touch /var/lib/brake-gateway/probe
private_tmp() { as_daemon touch "/tmp/probe-$$" && ! test -e "/tmp/probe-$$"; }
check "its /tmp is its own" private_tmp
# Socket calls made by the daemon itself (gdb runs them in the process).
calls=$(gdb -q -batch -p "$pid" -ex 'call (int)socket(2, 1, 0)' -ex 'call (int)*((int*(*)(void))__errno_location)()' \
  -ex 'call (int)socket(29, 3, 1)' 2>/dev/null | sed -n 's/^\$[0-9]* = //p' | tr '\n' ' ')
echo "in the process: socket(AF_INET) errno and socket(AF_CAN): $calls"
read -r inet inet_errno can_fd <<<"$calls"
check "socket(AF_INET) fails with EAFNOSUPPORT in the daemon" test "${inet:-x}/${inet_errno:-x}" = -1/97
check "socket(AF_CAN) succeeds in the daemon (the probe works)" test "${can_fd:--1}" -ge 0

echo "== UDS over ISO-TP from inside the sandbox =="
secret=/etc/brake-gateway/uds-secret
check "the postinst made the UDS secret, the daemon's own, mode 0600" \
  test "$(stat -c '%U %a %s' "$secret")" = "brake-gateway 600 65"
check "the UDS server is up (a CAN_ISOTP socket in the sandbox)" \
  logged info "^UDS on $iface: requests on 0x7E0, responses on 0x7E8"
check "ReadDataByIdentifier answers with the version" \
  bash -c "brakectl uds --interface $iface read software_version | grep -q -E '^0xF195 software_version: [0-9]+\.[0-9]+'"
check "brakectl uds clear unlocks with the package's secret (read under PrivateUsers)" \
  brakectl uds --interface "$iface" clear --secret-file "$secret"
check "the clear is in the journal" logged warning '^fault memory: every DTC cleared by a UDS tester'

echo "== the watchdog, with the unit as shipped =="
strict_watchdog
systemctl restart "$unit"
wait_until 10 running
restarted_after() { [ "$(prop NRestarts)" -gt "$1" ] && [ "$(main_pid)" != "$2" ] && running; }
restarts=$(prop NRestarts) frozen=$(main_pid)
kill -STOP "$frozen"
check "a daemon frozen with SIGSTOP is restarted" wait_until 20 restarted_after "$restarts" "$frozen"
check "the journal says the watchdog killed it" journal_says 'Watchdog timeout'

# Not about the watchdog: under TCG a new instance can miss its period in its
# first second and the shipped watchdog would restart it once more.
echo "== Restart= with the train on the bus =="
relax_watchdog 30s
systemctl restart "$unit"
wait_until 10 running
start_recorder restarts
brake-plant --config "$config" --scenario friction-0.5 --json >"$results/plant.json" 2>"$results/plant.err" &
plant=$!
sleep 3
restarts=$(prop NRestarts) killed=$(main_pid)
kill -KILL "$killed"
check "a daemon killed with SIGKILL is restarted" wait_until 20 restarted_after "$restarts" "$killed"
wait "$plant"; plant_rc=$?
stop_recorder restarts
cat "$results/plant.err"
check "brake-plant stopped the train (exit 0)" test "$plant_rc" = 0
check "its bogie units braked on local backup meanwhile" grep -q 'periods braked on local backup' "$results/plant.err"
# The restart (a gap of more than 0.3 s in GatewayStatus): was there backup
# braking in the gap, how long after the new instance's first frame did
# every bogie leave backup, and what was the least cylinder pressure in the
# second after it, against each cylinder's at the restart?
awk '{ t = substr($1, 2, length($1) - 2) + 0 }
  $4 == "GatewayStatus" { if (last != "" && t - last > 0.3) { n++; start[n] = t; gap[n] = t - last; saw[n] = lastbackup > last; pending = n
      least[n] = 9; for (k in pressure) at[n, k] = pressure[k] } last = t }
  $4 ~ /^BogieFeedback_/ { state[$4] = /backup_active=1/; if (state[$4]) lastbackup = t
    if (match($0, /cylinder_pressure=[0-9.e+-]+/)) pressure[$4] = substr($0, RSTART + 18, RLENGTH - 18) + 0
    if (n && t - start[n] <= 1 && at[n, $4] > 50e3 && pressure[$4] / at[n, $4] < least[n]) least[n] = pressure[$4] / at[n, $4]
    if (pending) { all = 1; for (k in state) if (state[k]) all = 0; if (all) { resume[pending] = t - start[pending]; pending = 0 } } }
  END { for (i = 1; i <= n; i++) printf "%.2f %d %s %.2f\n", gap[i], saw[i], (i in resume) ? sprintf("%.3f", resume[i]) : "never", least[i] }' \
  "$results/restarts.txt" >"$results/restarts.gaps"
echo "restarts seen on the bus (gap s, backup in the gap, s until every bogie followed again, least pressure in the second after over that at the restart):"
cat "$results/restarts.gaps"
check "the restart is seen on the bus, once" test "$(wc -l <"$results/restarts.gaps")" = 1
while read -r gap saw resume least; do
  check "gap of $gap s: the bogie units braked on backup" test "$saw" = 1
  check "gap of $gap s: closed loop back within 1 s ($resume s)" awk -v r="$resume" 'BEGIN { exit !(r != "never" && r <= 1.0) }'
  # Backup gives the nominal pressure, as the new instance does before its
  # correction: taking the loop back must not release the cylinders first.
  check "gap of $gap s: no cylinder released in taking the loop back (least $least of its pressure)" \
    awk -v l="$least" 'BEGIN { exit !(l >= 0.8 && l < 9) }'
done <"$results/restarts.gaps"

echo "== stop =="
start_recorder stop
check "systemctl stop" systemctl stop "$unit"
stop_recorder stop
last_status_offline() { grep ' GatewayStatus ' "$results/stop.txt" | tail -n 1 | grep -q 'mode=offline(0)'; }
check "the last GatewayStatus on the bus says mode offline" last_status_offline
check "the journal shows 0 loop allocations" no_loop_allocations

echo "== the fault memory =="
fm=/var/lib/brake-gateway/fault-memory.bin
brakectl dtc "$fm" >"$results/dtc.txt" 2>&1
sed -n '1p; /^[UC][0-9A-F]\{4\}-/p' "$results/dtc.txt"
whole() { brakectl dtc "$fm" >/dev/null 2>&1; }
check "after the watchdog and SIGKILL the fault memory file is whole" whole
cycles() { sed -n 's/.*operation cycle \([0-9]*\),.*/\1/p' "$results/dtc.txt"; }
check "it counted every start as an operation cycle ($(cycles) >= 4)" test "$(cycles)" -ge 4
check "it holds command_stale, stale at every start" grep -q '^U1100-87 command_stale (train): ' "$results/dtc.txt"
not_refused() { ! journal_says 'fault memory .* not used'; }
check "no start refused the file" not_refused

echo "== the event recorder =="
rec=/var/lib/brake-gateway/recordings
brakectl events "$rec" | tee "$results/events.txt"
check "recordings were written (DTC onsets at the starts and restarts)" test "$(grep -c '\.log$' "$results/events.txt")" -ge 1
# The largest recording of the train braking (others were made with no train on the bus).
braking=$(ls -S "$rec"/*.log | while read -r f; do grep -q ' 200#' "$f" && { echo "$f"; break; }; done)
cp "$braking" "$results/recording.log"
decoded_clean() { brakectl decode "$1" 2>&1 >/dev/null | grep -q ' malformed=0$'; }
check "brakectl decode reads the recording, no line malformed" decoded_clean "$results/recording.log"
has_every_family() { for id in 100 200 300 400 500 501 502; do grep -q " $id#" "$1" || return 1; done; }
check "it holds the train's frames and the gateway's own, every period" has_every_family "$results/recording.log"
check "python-can reads it and converts it to ASC and BLF" /usr/bin/python3 "$(dirname "$0")/recording_check.py" \
  "$results/recording.log" "$results"
# canplayer replays 3 s of it onto can1; candump there sees the same frames.
awk 'NR == 1 { t0 = substr($1, 2) + 0 } substr($1, 2) + 0 - t0 <= 3' "$results/recording.log" >"$results/excerpt.log"
# 4 MiB of receive buffer: candump must not drop frames on a busy TCG host.
candump -L -r 4194304 can1 >"$results/replayed.log" & replay_dump=$!
sleep 0.3
canplayer -I "$results/excerpt.log" can1=can0
sleep 0.3; kill "$replay_dump"; wait "$replay_dump" 2>/dev/null
frames_only() { awk '{ print $3 }' "$1"; }
same_frames() { cmp -s <(frames_only "$results/excerpt.log") <(frames_only "$results/replayed.log"); }
echo "replayed $(wc -l <"$results/replayed.log") of $(wc -l <"$results/excerpt.log") frames"
check "canplayer replays it frame for frame" same_frames

# A full disk: the state directory on a 64 KiB tmpfs, filled.
cp "$fm" "$results/fault-memory.saved"
mount -t tmpfs -o size=64k tmpfs /var/lib/brake-gateway
cp "$results/fault-memory.saved" "$fm"
dd if=/dev/zero of=/var/lib/brake-gateway/filler bs=4k 2>/dev/null
relax_watchdog 30s
check "the service starts on a full state directory" started
sleep 1; ip link set "$iface" down; sleep 0.3; ip link set "$iface" up   # an onset to save
check "a save on the full disk is logged as an error" wait_until 10 journal_says 'fault memory .* not saved: No space left on device'
check "the daemon runs on" running
check "the last saved file is intact" whole
rm /var/lib/brake-gateway/filler
check "with space again it saves" wait_until 10 journal_says "fault memory $fm saved again"
systemctl stop "$unit"
strict_watchdog
umount /var/lib/brake-gateway

echo "== a bad configuration =="
cp "$config" "$results/good.toml"
sed -i 's/^priority = 80 /priority = 200/' "$config"
line=$(grep -n '^priority = 200' "$config" | cut -d: -f1)
systemctl reset-failed "$unit" 2>/dev/null
start_recorder bad-config
start_fails() { ! systemctl start "$unit"; }
check "systemctl start fails" start_fails
failed() { [ "$(prop ActiveState)" = failed ]; }
check "the unit ends failed (exit status 2 is not restarted)" wait_until 10 failed
stop_recorder bad-config
check "the journal names the file, line $line and key" journal_says "$config:$line.*priority"
check "nothing was sent on the bus" test "$(gateway_frames bad-config)" = 0
cp "$results/good.toml" "$config"
systemctl reset-failed "$unit"

echo "== upgrade, remove, purge =="
relax_watchdog 30s   # a restart the watchdog made would look like the upgrade's
echo "# the operator's note" >>"$config"
check "the service is running before the upgrade" started
before=$(main_pid)
check "installing the package over itself needs no answer" dpkg_ -i "$deb"
check "the operator's configuration is kept" grep -q "^# the operator's note" "$config"
new_instance() { running && [ "$(main_pid)" != "$before" ]; }
check "the running service was restarted onto the new binary" new_instance
systemctl disable -q "$unit"
dpkg_ -i "$deb"
check "an upgrade keeps the unit disabled when the operator disabled it" test "$(systemctl is-enabled "$unit")" = disabled
systemctl enable -q "$unit"
check "dpkg -r removes the package" dpkg_ -r brake-gateway
none_running() { ! grep -q -x brake-gatewayd /proc/[0-9]*/comm 2>/dev/null && ! systemctl is-active -q "$unit"; }
check "no unit running after dpkg -r" none_running
check "the configuration stays after dpkg -r" test -f "$config"
check "dpkg -P purges it" dpkg_ -P brake-gateway
check "no configuration after dpkg -P" test ! -e "$config"
check "no UDS secret after dpkg -P" test ! -e /etc/brake-gateway/uds-secret
no_links() { ! ls /etc/systemd/system/*/"$unit" 2>/dev/null | grep -q . && ! test -L "/etc/systemd/system/$unit"; }
check "no enablement or mask link after dpkg -P" no_links
finish
