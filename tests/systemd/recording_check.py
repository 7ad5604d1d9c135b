#!/usr/bin/python3
"""An event recording read by python-can (Debian's python3-can), an independent
candump -L reader: every line is a message, and it converts to ASC and BLF and
reads back from BLF with the same IDs, data and timestamps (to the millisecond
that python-can's BLF writer keeps).
   recording_check.py RECORDING WORKDIR"""
import os
import sys

import can

recording, work = sys.argv[1], sys.argv[2]
lines = [line for line in open(recording) if line.strip()]
messages = list(can.CanutilsLogReader(recording))
print(f"{recording}: {len(lines)} lines, python-can read {len(messages)} messages, "
      f"{sum(m.is_error_frame for m in messages)} error frames, "
      f"{messages[-1].timestamp - messages[0].timestamp:.1f} s")
ok = len(messages) == len(lines) and len(messages) > 0
for kind, writer in (("asc", can.ASCWriter), ("blf", can.BLFWriter)):
    path = os.path.join(work, "recording." + kind)
    with writer(path) as out:
        for m in messages:
            out.on_message_received(m)
    print(f"  {kind}: {os.path.getsize(path)} bytes")
back = list(can.BLFReader(os.path.join(work, "recording.blf")))
same = len(back) == len(messages) and all(
    a.arbitration_id == b.arbitration_id and bytes(a.data) == bytes(b.data) and abs(a.timestamp - b.timestamp) < 1e-3
    for a, b in zip(messages, back))
print(f"  blf read back: {len(back)} messages, {'the same' if same else 'DIFFERENT'}")
sys.exit(0 if ok and same else 1)
