#!/usr/bin/env bash
# brakectl as an engineer uses it: both candump formats (and a bad line in
# between, which is reported with its number while decoding goes on), --json,
# encode errors that name the offender, encode | decode round trips, the DBC,
# the bus-load figures of the README.
#   brakectl_test.sh BRAKECTL SOURCE_DIR
set -euo pipefail
brakectl=$1 src=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
expect() { grep -qF -- "$2" <<<"$1" || fail "expected '$2' in: $1"; }

frame=$("$brakectl" encode BogieFeedback_C1B2 axle1_speed=12.5 axle2_speed=12.498 cylinder_pressure=250000 \
          load_pressure=480000 axle2_slide=1 --counter 7)
[[ $frame =~ ^201#[0-9A-F]{16}$ ]] || fail "encode gave '$frame'"
input=$(printf '  vcan0  %s   [8]  %s\nthis is not candump\n(1700000000.250000) vcan0 %s\n(1700000000.260000) vcan0 1ABCDE00#0011\n' \
          "${frame%%#*}" "$(sed 's/../& /g' <<<"${frame#*#}")" "$frame")
out=$("$brakectl" decode <<<"$input" 2>"$BASH_SOURCE.err") || fail "decode failed"
err=$(cat "$BASH_SOURCE.err"); rm -f "$BASH_SOURCE.err"
expect "$out" "BogieFeedback_C1B2 from Bogie_C1B2 counter=7"
expect "$out" "axle1_speed=12.5 m/s"
expect "$out" "axle2_speed=12.498 m/s"
expect "$out" "cylinder_pressure=250000 Pa"
expect "$out" "axle2_slide=1"
expect "$out" "1ABCDE00#0011 unknown"
expect "$out" "e2e=repeated"   # the same frame twice: a replay
expect "$err" "line 2:"
expect "$err" "frames=3 decoded=1 unknown=1 e2e_errors=1 malformed=1"
"$brakectl" decode --strict <<<"$input" >/dev/null 2>&1 && fail "--strict must fail on E2E errors and malformed lines"

json=$("$brakectl" decode --json <<<"(1.0) vcan0 $frame" 2>/dev/null)
expect "$json" '"message":"BogieFeedback_C1B2"'
expect "$json" '"load_pressure":{"unit":"Pa","value":480000.0}'
[ "$(wc -l <<<"$json")" = 1 ] || fail "--json prints one object per frame"

for bad in "Nope x=1|unknown message 'Nope'" "BrakeCommand nope=1|has no signal 'nope'" \
           "BrakeCommand service_level=170|service_level=170 out of range [0, 100] %"; do
  args=${bad%%|*} msg=${bad#*|}
  # shellcheck disable=SC2086
  if e=$("$brakectl" encode $args 2>&1); then fail "encode $args succeeded"; fi
  expect "$e" "$msg"
done

"$brakectl" dbc | cmp -s - "$src/proto/brake.dbc" || fail "brakectl dbc differs from proto/brake.dbc"
load=$("$brakectl" busload --cars 8 --motor-cars 8 --period-ms 10 --bitrate 1000000)
expect "$load" "total          36 frames/period    486000 bit/s  48.60 %"
load=$("$brakectl" busload --cars 2 --motor-cars 1 --period-ms 10 --bitrate 500000)
expect "$load" "total          11 frames/period    148500 bit/s  29.70 %"
table=$("$brakectl" dtc-table)
[ "$(wc -l <<<"$table")" = 58 ] || fail "dtc-table: a heading and 57 codes"
expect "$table" "U1100-87  command_stale           train            yes      BrakeCommand older than timeouts.command_ms; full-service braking"
expect "$table" "C111F-00  bogie_not_following     car 8 bogie 2"
# A fault memory file that cannot be trusted is refused with the reason.
if e=$("$brakectl" dtc /nonexistent/fault-memory.bin 2>&1); then fail "dtc on a missing file succeeded"; fi
expect "$e" "cannot open /nonexistent/fault-memory.bin"
printf 'BGFM\002\000%.0s' 1 >"$BASH_SOURCE.fm"; head -c 40 /dev/zero >>"$BASH_SOURCE.fm"
if e=$("$brakectl" dtc "$BASH_SOURCE.fm" 2>&1); then fail "dtc on a version-2 file succeeded"; fi
expect "$e" "written by a newer gateway (file version 2, this one reads 1)"
rm -f "$BASH_SOURCE.fm"

# monitor: the newest values of a candump -L stream, one view at its end
# (not a terminal: no ANSI codes).
log=""
for t in 1 2 3; do
  log+="(10.0$t) can0 $("$brakectl" encode --counter "$t" BogieFeedback_C1B2 axle1_speed=20 axle2_speed=19.5 \
        cylinder_pressure=250000 load_pressure=480000 backup_active=1)"$'\n'
  log+="(10.0$t) can0 $("$brakectl" encode --counter "$t" GatewayStatus mode=decel beta_hat=0.021 \
        target_decel=0.95 measured_decel=0.93 brake_active=1)"$'\n'
done
log+="(10.04) can0 $("$brakectl" encode --counter 9 GatewayStatus mode=decel)"$'\n'  # counter skipped: rejected
view=$("$brakectl" monitor --every 60 <<<"$log")
expect "$view" "brake-gateway on the bus at 10.04 s: 7 frames, 1 E2E errors, 0 unknown"
expect "$view" "gateway: mode decel  beta_hat +0.021 (final +0.000)  target 0.95  measured 0.93 m/s^2  braking yes"
expect "$view" "  1     2    72.0   70.2       -       250       480  - -  BACKUP"
expect "$view" "BogieFeedback_C1B2 100/0"
expect "$view" "GatewayStatus 100/1"
grep -q $'\x1b' <<<"$view" && fail "monitor wrote ANSI codes to a pipe"
echo "brakectl: all checks passed"
