#!/usr/bin/env bash
# The service as shipped: the unit verifies clean, its exposure is 2.0 or
# lower, it runs as its own user with the limits the loop needs, the default
# configuration passes --check-config, and the DEB carries all of it.
#   unit_test.sh SOURCE_DIR BUILD_DIR GATEWAYD
set -euo pipefail
src=$1 build=$2 gatewayd=$3
unit=$src/systemd/brake-gatewayd.service
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# verify needs the binaries where the unit says; point it at the built one.
sed "s#/usr/sbin/brake-gatewayd#$gatewayd#g" "$unit" >"$work/brake-gatewayd.service"
out=$(systemd-analyze verify "$work/brake-gatewayd.service" 2>&1) || fail "systemd-analyze verify: $out"
[ -z "$out" ] || fail "systemd-analyze verify is not clean: $out"

exposure=$(systemd-analyze security --offline=true "$unit" 2>&1 | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p')
[ -n "$exposure" ] || fail "no exposure level from systemd-analyze security"
awk -v e="$exposure" 'BEGIN { exit !(e <= 2.0) }' || fail "exposure $exposure is above 2.0"
echo "exposure $exposure"

for line in Type=notify WatchdogSec= Restart=on-failure User=brake-gateway LimitRTPRIO= LimitMEMLOCK= \
            NoNewPrivileges=yes CapabilityBoundingSet= 'RestrictAddressFamilies=AF_CAN AF_UNIX'; do
  grep -q "^$line" "$unit" || fail "unit lacks $line"
done
grep -q '^User=root' "$unit" && fail "the daemon must not run as root"

"$gatewayd" --config "$src/systemd/brake-gateway.toml" --check-config >/dev/null || fail "default configuration rejected"

(cd "$build" && cpack -G DEB -B "$work/pkg" >/dev/null) || fail "cpack"
deb=$(ls "$work"/pkg/brake-gateway_*.deb)
contents=$(dpkg-deb -c "$deb")
for f in ./usr/sbin/brake-gatewayd ./usr/bin/brakectl ./usr/bin/brake-plant ./usr/bin/brake-sim \
         ./usr/lib/systemd/system/brake-gatewayd.service ./usr/lib/sysusers.d/brake-gateway.conf \
         ./etc/brake-gateway/brake-gateway.toml ./usr/share/brake-gateway/brake.dbc \
         ./usr/share/man/man8/brake-gatewayd.8.gz ./usr/share/man/man5/brake-gateway.toml.5.gz \
         ./usr/share/man/man1/brakectl.1.gz ./usr/share/man/man1/brake-sim.1.gz ./usr/share/man/man1/brake-plant.1.gz \
         ./usr/share/doc/brake-gateway/copyright ./usr/share/doc/brake-gateway/changelog.gz; do
  grep -q " $f\$" <<<"$contents" || fail "package lacks $f"
done
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/brake-gateway/brake-gateway.toml "$work/control/conffiles" || fail "configuration is not a conffile"
grep -q 'systemd-sysusers brake-gateway.conf' "$work/control/postinst" || fail "postinst does not create the user"
grep -q '^u brake-gateway ' "$src/systemd/brake-gateway.sysusers" || fail "sysusers entry missing"
# Debian's own checker, pedantic included: no error, no warning, no override.
tags=$(lintian --pedantic "$deb" 2>/dev/null) || fail "lintian did not run: $tags"
grep -E '^[EW]: ' <<<"$tags" && fail "lintian reports the tags above"
# The man pages render, and the daemon's says what its options are.
man_text=$(zcat "$build/man/brake-gatewayd.8.gz" | groff -man -Tutf8 -ww -z 2>&1) || fail "brake-gatewayd.8: $man_text"
[ -z "$man_text" ] || fail "brake-gatewayd.8 has groff warnings: $man_text"
zgrep -q -- 'check\\-config' "$build/man/brake-gatewayd.8.gz" || fail "brake-gatewayd.8 lacks --check-config"
zgrep -q 'adaptive_trim_time_s' "$build/man/brake-gateway.toml.5.gz" || fail "brake-gateway.toml.5 lacks the configuration"
echo "package $(basename "$deb"): $(wc -l <<<"$contents") entries, lintian clean"
