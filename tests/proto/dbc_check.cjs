// proto/brake.dbc through an independent DBC parser (candied, from npm):
// every message and signal brakectl knows must be there with the same layout,
// and every frame of a brakectl --json decode must decode to the same values.
//   node dbc_check.cjs BRAKE_DBC DECODED_JSONL
const fs = require('fs');
const { Dbc, Can } = require('candied');
const data = new Dbc().load(fs.readFileSync(process.argv[2], 'utf8'));
const can = new Can();
can.database = data;
let checked = 0;
const fail = (what) => { console.error('FAIL: ' + what); process.exit(1); };
for (const line of fs.readFileSync(process.argv[3], 'utf8').split('\n')) {
  if (!line.trim()) continue;
  const f = JSON.parse(line);
  const m = data.messages.get(f.message);
  if (!m) fail(`message ${f.message} not in the DBC`);
  const [id, hex] = f.frame.split('#');
  if (m.id !== parseInt(id, 16)) fail(`${f.message}: id ${m.id.toString(16)} != ${id}`);
  const bytes = hex.match(/../g).map((b) => parseInt(b, 16));
  const bound = can.decode(can.createFrame(m.id, bytes));
  for (const [name, s] of Object.entries(f.signals)) {
    const b = bound.boundSignals.get(name);
    if (!b) fail(`${f.message}.${name} not decoded by candied`);
    // .value is candied's scaled number (.physValue is a string with the unit).
    if (typeof b.value !== 'number' || !(Math.abs(b.value - s.value) <= 1e-6 * Math.max(1, Math.abs(s.value))))
      fail(`${f.message}.${name}: candied ${b.value} != brakectl ${s.value}`);
    if ((data.messages.get(f.message).signals.get(name).unit || '') !== s.unit) fail(`${f.message}.${name}: unit`);
    ++checked;
  }
}
console.log(`candied: ${data.messages.size} messages, ${data.nodes.size} nodes; ${checked} signal values agree with brakectl`);
