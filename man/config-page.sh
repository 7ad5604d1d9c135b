#!/bin/sh
# brake-gateway.toml(5) from the default configuration, whose comments
# document every key: one source for the file and its page.
#   config-page.sh CONFIG VERSION > brake-gateway.toml.5
set -eu
config=$1 version=$2
cat <<PAGE
.TH BRAKE-GATEWAY.TOML 5 "" "brake-gateway $version" "File Formats"
.SH NAME
brake-gateway.toml \- configuration of brake-gatewayd
.SH DESCRIPTION
.B brake-gatewayd
reads one TOML file,
.IR /etc/brake-gateway/brake-gateway.toml .
Every key is optional: what is left out is the paper's test train (one motor
car and one trailer) with the defaults below. An unknown key, a value of the
wrong type or out of its range is an error that names the file, the line and
the key, and the daemon stops before it touches the bus. Check a change with
.BR "brake-gatewayd \-\-config FILE \-\-check-config" .
.PP
Units are in the keys' names: _ms, _s, _kpa, _kg, _kmh, _mps2 (m/s\(S2), per_mille.
.SH "THE DEFAULT CONFIGURATION"
Each key with its default and what it means:
.PP
.nf
.ft CR
PAGE
# roff: backslashes escaped, a leading dot or quote protected.
sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/" "$config"
cat <<PAGE
.ft
.fi
.SH FILES
.I /etc/brake-gateway/brake-gateway.toml
.SH "SEE ALSO"
.BR brake-gatewayd (8)
PAGE
