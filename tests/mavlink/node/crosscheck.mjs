// mavmpc's MAVLink v2 against node-mavlink, an independent implementation (test only):
//  1. node-mavlink decodes frames mavmpc's encoder wrote, field by field, for every message;
//  2. mavmpc's decoder reads frames node-mavlink encoded, to the same values;
//  3. node plays a vehicle over loopback UDP against `mavmpc fly` for a few seconds (heartbeats,
//     command acks, TIMESYNC, odometry) and checks the set-points it receives.
// Usage: node crosscheck.mjs --tool mavlink_crosscheck --mavmpc mavmpc --source SRC --work DIR
import { createRequire } from 'node:module';
import { spawn, execFileSync } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import path from 'node:path';
import { PassThrough } from 'node:stream';

const require = createRequire(import.meta.url);
let mavlink;
try {
  mavlink = require('node-mavlink');
} catch (e) {
  console.error('FAIL: node-mavlink is not installed: run `npm ci` in tests/mavlink/node ' +
                '(scripts/test.sh does)');
  process.exit(1);
}
const { MavLinkProtocolV1, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal,
  common } = mavlink;

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) =>
  (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
for (const k of ['tool', 'mavmpc', 'source', 'work']) {
  if (!args[k]) { console.error(`missing --${k}`); process.exit(2); }
}
fs.mkdirSync(args.work, { recursive: true });

let failures = 0;
function check(cond, msg) {
  console.log((cond ? 'ok:   ' : 'FAIL: ') + msg);
  if (!cond) failures += 1;
}

// The messages mavmpc speaks (ids from common.xml / minimal.xml).
const CLASSES = [minimal.Heartbeat, common.AttitudeQuaternion, common.LocalPositionNed,
  common.CommandLong, common.CommandAck, common.SetAttitudeTarget, common.TimeSync,
  common.StatusText, common.Odometry, common.ParamRequestRead, common.ParamValue,
  common.AttitudeTarget, common.SetPositionTargetLocalNed, common.ExtendedSysState];

// A deterministic pseudo-random source (xorshift32), so failures reproduce.
let seed = 0x1234567;
function rnd() { seed ^= seed << 13; seed >>>= 0; seed ^= seed >>> 17; seed ^= seed << 5; seed >>>= 0; return seed / 4294967296; }

function randomValue(type, zero) {
  const base = type.replace('[]', '');
  if (zero) return base === 'char' ? '' : (base.endsWith('64_t') ? 0n : 0);
  switch (base) {
    case 'float': return Math.fround((rnd() - 0.5) * 2000);
    case 'double': return (rnd() - 0.5) * 1e6;
    case 'int8_t': return Math.floor(rnd() * 256) - 128;
    case 'uint8_t': case 'uint8_t_mavlink_version': return Math.floor(rnd() * 256);
    case 'int16_t': return Math.floor(rnd() * 65536) - 32768;
    case 'uint16_t': return Math.floor(rnd() * 65536);
    case 'int32_t': return Math.floor(rnd() * 4294967296) - 2147483648;
    case 'uint32_t': return Math.floor(rnd() * 4294967296);
    case 'int64_t': return BigInt(Math.floor(rnd() * 2 ** 52)) * 1000n - 2n ** 62n;
    case 'uint64_t': return BigInt(Math.floor(rnd() * 2 ** 52)) * 4096n + 7n;
    case 'char': return 'mavmpc ' + Math.floor(rnd() * 1e9).toString(36);
    default: throw new Error('unknown field type ' + type);
  }
}

// One message of a class with random (or, for the truncation case, trailing-zero) fields.
function makeMessage(clazz, zeroTail) {
  const m = new clazz();
  clazz.FIELDS.forEach((f, i) => {
    const zero = zeroTail && i >= Math.ceil(clazz.FIELDS.length / 2);
    if (f.type.endsWith('[]') && !f.type.startsWith('char')) {
      m[f.name] = Array.from({ length: f.length }, () => randomValue(f.type, zero));
    } else {
      m[f.name] = randomValue(f.type, zero);
    }
  });
  return m;
}

// To the tool's JSON: MAVLink field names, 64-bit integers as decimal strings.
function toJsonFields(clazz, m) {
  const out = {};
  for (const f of clazz.FIELDS) {
    const v = m[f.name];
    out[f.source] = typeof v === 'bigint' ? v.toString()
      : Array.isArray(v) ? v.map((x) => (typeof x === 'bigint' ? x.toString() : x)) : v;
  }
  return out;
}

function same(a, b) {
  if (typeof a === 'bigint' || typeof b === 'bigint') return BigInt(a) === BigInt(b);
  if (Array.isArray(a)) return Array.isArray(b) && a.length === b.length && a.every((x, i) => same(x, b[i]));
  if (typeof a === 'number' && typeof b === 'number') return Object.is(a, b) || a === b;
  return a === b;
}

function compareFields(clazz, expected, actual, where) {
  let ok = true;
  for (const f of clazz.FIELDS) {
    const e = expected[f.source];
    const a = actual[f.source];
    if (!same(e, a)) {
      ok = false;
      console.log(`  ${where} ${clazz.MSG_NAME}.${f.source}: expected ${e}, got ${a}`);
    }
  }
  return ok;
}

async function parseWithNodeMavlink(buffer) {
  const input = new PassThrough();
  let crcErrors = 0;
  const packets = [];
  const reader = input.pipe(new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors += 1; } }))
    .pipe(new MavLinkPacketParser());
  reader.on('data', (p) => packets.push(p));
  const done = new Promise((resolve) => reader.on('end', resolve));
  input.end(buffer);
  await done;
  return { packets, crcErrors };
}

// --- 1 and 2: both directions, every message, random and truncated payloads ---------------
async function codecCrosscheck() {
  const cases = [];
  for (const clazz of CLASSES) {
    for (const zeroTail of [false, true, false]) {
      const m = makeMessage(clazz, zeroTail);
      cases.push({ clazz, m, sequence: cases.length % 256, sys: 1 + (cases.length % 250), comp: 191 });
    }
  }
  // 1. Ours -> node-mavlink.
  const jsonIn = path.join(args.work, 'ours_in.json');
  const binOurs = path.join(args.work, 'ours.bin');
  fs.writeFileSync(jsonIn, JSON.stringify({
    messages: cases.map((c) => ({ id: c.clazz.MSG_ID, sequence: c.sequence, system_id: c.sys,
      component_id: c.comp, fields: toJsonFields(c.clazz, c.m) })),
  }));
  execFileSync(args.tool, ['encode', jsonIn, binOurs], { stdio: 'inherit' });
  const { packets, crcErrors } = await parseWithNodeMavlink(fs.readFileSync(binOurs));
  check(crcErrors === 0, `node-mavlink finds no CRC error in mavmpc's frames (${crcErrors})`);
  check(packets.length === cases.length, `node-mavlink reads all ${cases.length} frames (${packets.length})`);
  let allSame = true;
  packets.forEach((p, i) => {
    const c = cases[i];
    if (!c) return;
    const ok = p.header.msgid === c.clazz.MSG_ID && p.header.seq === c.sequence &&
      p.header.sysid === c.sys && p.header.compid === c.comp;
    const data = p.protocol.data(p.payload, c.clazz);
    allSame = allSame && ok &&
      compareFields(c.clazz, toJsonFields(c.clazz, c.m), toJsonFields(c.clazz, data), 'node<-mavmpc');
  });
  check(allSame, 'node-mavlink decodes every field mavmpc encoded (ids, header, payload)');
  // Truncation: our frame length equals node-mavlink's for the same message.
  let lengthsAgree = true;
  let offset = 0;
  const ours = fs.readFileSync(binOurs);
  cases.forEach((c) => {
    const theirs = new MavLinkProtocolV2(c.sys, c.comp).serialize(c.m, c.sequence);
    const len = 12 + ours[offset + 1];
    if (!ours.subarray(offset, offset + len).equals(theirs)) {
      lengthsAgree = false;
      console.log(`  ${c.clazz.MSG_NAME}: mavmpc's frame differs from node-mavlink's`);
    }
    offset += len;
  });
  check(lengthsAgree, 'byte-identical frames (truncation, CRC) for every message');

  // 2. node-mavlink -> ours.
  const binTheirs = path.join(args.work, 'theirs.bin');
  fs.writeFileSync(binTheirs, Buffer.concat(cases.map((c) =>
    new MavLinkProtocolV2(c.sys, c.comp).serialize(c.m, c.sequence))));
  const jsonOut = path.join(args.work, 'ours_decoded.json');
  execFileSync(args.tool, ['decode', binTheirs, jsonOut], { stdio: 'inherit' });
  const decoded = JSON.parse(fs.readFileSync(jsonOut, 'utf8'));
  check(decoded.crc_errors === 0 && decoded.messages.length === cases.length,
    `mavmpc reads all ${cases.length} node-mavlink frames (${decoded.messages.length}, ` +
    `${decoded.crc_errors} CRC errors)`);
  let oursSame = true;
  decoded.messages.forEach((d, i) => {
    const c = cases[i];
    if (!c) return;
    oursSame = oursSame && d.id === c.clazz.MSG_ID && d.sequence === c.sequence &&
      d.system_id === c.sys && d.component_id === c.comp &&
      compareFields(c.clazz, toJsonFields(c.clazz, c.m), d.fields, 'mavmpc<-node');
  });
  check(oursSame, "mavmpc decodes every field node-mavlink encoded");
}

// --- 3: a node-mavlink vehicle against `mavmpc fly` -------------------------------------------
async function vehicleAgainstFly() {
  const sock = dgram.createSocket('udp4');
  await new Promise((r) => sock.bind(0, '127.0.0.1', r));
  const port = sock.address().port;
  const proto = new MavLinkProtocolV2(1, 1);
  let seq = 0;
  let peer = null;
  const send = (m) => { if (peer) sock.send(proto.serialize(m, (seq++) & 255), peer.port, peer.address); };
  // A vehicle numbers every message it sends, also those fly does not decode (SYS_STATUS here);
  // now and then a number is skipped, as a frame lost on the way would be. A v1-only ground
  // station (system 2) is heard too.
  let skipped = 0;
  let failedOdometry = 0;
  let v1Sent = 0;
  const v1 = new MavLinkProtocolV1(2, 190);
  const sendV1 = (m) => { if (peer) { sock.send(v1.serialize(m, v1Sent & 255), peer.port, peer.address); v1Sent += 1; } };
  let odometryTicks = 0;
  const hoverNed = { x: 0, y: 0, z: -1 };  // hover_no_wind.yaml: 1 m up, at the origin
  let streaming = 0;
  const got = { setpoints: [], heartbeats: [], commands: [], timesyncs: 0, crc: 0 };
  const start = Date.now();

  const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { got.crc += 1; } });
  const parser = splitter.pipe(new MavLinkPacketParser());
  parser.on('data', (p) => {
    const id = p.header.msgid;
    if (id === minimal.Heartbeat.MSG_ID) {
      got.heartbeats.push({ h: p.protocol.data(p.payload, minimal.Heartbeat), comp: p.header.compid });
    } else if (id === common.CommandLong.MSG_ID) {
      const c = p.protocol.data(p.payload, common.CommandLong);
      got.commands.push(c);
      if (c._command === 511 || c.command === 511) streaming = c._param2 || c.param2 || 10000;
      const ack = new common.CommandAck();
      ack.command = c._command ?? c.command;
      ack.result = 0;
      ack.targetSystem = p.header.sysid;
      ack.targetComponent = p.header.compid;
      send(ack);
    } else if (id === common.TimeSync.MSG_ID) {
      const t = p.protocol.data(p.payload, common.TimeSync);
      got.timesyncs += 1;
      if (BigInt(t.tc1) === 0n) {
        const a = new common.TimeSync();
        a.tc1 = BigInt(Date.now() - start) * 1000000n;
        a.ts1 = t.ts1;
        send(a);
      }
    } else if (id === common.SetAttitudeTarget.MSG_ID) {
      got.setpoints.push({ s: p.protocol.data(p.payload, common.SetAttitudeTarget), sys: p.header.sysid,
        comp: p.header.compid, t: Date.now() });
    }
  });
  sock.on('message', (msg, rinfo) => { peer = rinfo; splitter.write(msg); });

  const out = path.join(args.work, 'fly_vs_node');
  const fly = spawn(args.mavmpc, ['fly', '--scenario',
    path.join(args.source, 'config', 'scenarios', 'hover_no_wind.yaml'), '--controller', 'lmpc',
    '--mavlink', `udpout://127.0.0.1:${port}`, '--out', out, '--duration', '3',
    '--heartbeat-timeout', '5'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let flyText = '';
  fly.stdout.on('data', (d) => { flyText += d; });
  fly.stderr.on('data', (d) => { flyText += d; });
  const exited = new Promise((r) => fly.on('exit', (code) => r(code)));

  const heartbeat = setInterval(() => {
    const hb = new minimal.Heartbeat();
    hb.type = 13; hb.autopilot = 12; hb.baseMode = 1 | 128; hb.customMode = 3 << 16;
    hb.systemStatus = 4; hb.mavlinkVersion = 3;
    send(hb);
    const gcs = new minimal.Heartbeat();
    gcs.type = 6; gcs.autopilot = 8; gcs.mavlinkVersion = 3;
    sendV1(gcs);
  }, 1000);
  const odometry = setInterval(() => {
    if (!streaming) return;
    const o = new common.Odometry();
    o.timeUsec = BigInt(Date.now() - start) * 1000n;
    o.frameId = 1; o.childFrameId = 12;
    o.x = hoverNed.x; o.y = hoverNed.y; o.z = hoverNed.z;
    // Facing east (mavmpc's yaw 0, the reference's heading) is a NED heading of +90 deg.
    o.q = [Math.SQRT1_2, 0, 0, Math.SQRT1_2];
    o.vx = 0; o.vy = 0; o.vz = 0; o.rollspeed = 0; o.pitchspeed = 0; o.yawspeed = 0;
    o.poseCovariance = [NaN, ...Array(20).fill(0)];
    o.velocityCovariance = [NaN, ...Array(20).fill(0)];
    o.resetCounter = 0; o.estimatorType = 0; o.quality = 0;
    send(o);
    odometryTicks += 1;
    if (odometryTicks % 5 === 0) {
      const status = new common.SysStatus();
      status.voltageBattery = 16000; status.batteryRemaining = 80;
      send(status);
    }
    if (odometryTicks % 50 === 0) { seq += 1; skipped += 1; }
    // Now and then, in the flight's first 2 s (all before it ends), the same estimate marked
    // failed (quality -1): fly skips it and counts it in results.json.
    if (odometryTicks % 40 === 20 && odometryTicks < 200) {
      o.quality = -1;
      send(o);
      failedOdometry += 1;
    }
  }, 10);
  const timeout = setTimeout(() => fly.kill('SIGKILL'), 30000);
  const code = await exited;
  clearTimeout(timeout);
  clearInterval(heartbeat);
  clearInterval(odometry);
  sock.close();
  console.log(flyText.trim());

  check(code === 0, `mavmpc fly exits 0 against the node vehicle (${code})`);
  check(got.crc === 0, 'no CRC errors in what fly sent');
  const hb = got.heartbeats[0];
  check(!!hb && hb.h.type === 18 && hb.h.autopilot === 8 && hb.comp === 191,
    'fly sends heartbeats as an onboard controller (type 18, autopilot invalid, component 191)');
  check(got.commands.some((c) => (c._command ?? c.command) === 511 && (c._param1 ?? c.param1) === 331),
    'fly asks for ODOMETRY with SET_MESSAGE_INTERVAL');
  check(got.timesyncs > 0, 'fly synchronises clocks with TIMESYNC');
  const sp = got.setpoints;
  check(sp.length > 200 && sp.length < 480, `about 100 set-points per second for 3 s plus the hover stop (${sp.length})`);
  const bad = sp.filter(({ s, sys, comp }) => {
    const n = Math.hypot(...s.q);
    return !(s.q.every(Number.isFinite) && Math.abs(n - 1) < 1e-5 && Number.isFinite(s.thrust) &&
      s.thrust >= 0 && s.thrust <= 1 && Number.isFinite(s.bodyYawRate) && s.typeMask === 3 &&
      s.targetSystem === 1 && s.targetComponent === 1 && sys === 1 && comp === 191);
  });
  check(bad.length === 0, `every set-point is well-formed: unit quaternion, finite, throttle in [0, 1], ` +
    `mask attitude + yaw rate + thrust, addressed to the vehicle (${bad.length} bad)`);
  // At the reference with no disturbance the command is level at hover throttle (neo: 0.634).
  const last = sp.slice(-50);
  // Tilt: the angle of the body z axis from the vertical, R33 = 1 - 2 (x^2 + y^2).
  const tilt = Math.max(...last.map(({ s }) => Math.acos(Math.min(1, 1 - 2 * (s.q[1] ** 2 + s.q[2] ** 2)))));
  const thr = last.map(({ s }) => s.thrust);
  check(tilt < 0.05, `level set-points while hovering at the reference (max tilt ${tilt.toFixed(4)} rad)`);
  // A wrong heading conversion would leave a yaw error of 90 deg and a saturated yaw rate.
  const yawRate = Math.max(...last.map(({ s }) => Math.abs(s.bodyYawRate)));
  check(yawRate < 0.01, `no yaw rate demanded when facing the reference's heading (${yawRate.toFixed(4)} rad/s)`);
  const results = JSON.parse(fs.readFileSync(path.join(out, 'results.json'), 'utf8'));
  check(results.saturation_fraction === 0 && results.link.messages_in.ODOMETRY > 250,
    `no command saturated, odometry used (${results.saturation_fraction}, ${results.link.messages_in.ODOMETRY})`);
  const link = results.link;
  check(link.unknown_messages > 40, `SYS_STATUS frames were heard and skipped (${link.unknown_messages})`);
  check(link.sequence_gaps === skipped && link.senders.length === 1 && link.senders[0].system_id === 1 &&
    link.senders[0].sequence_gaps === skipped,
    `lost frames are the skipped numbers only, also over frames fly does not decode (${link.sequence_gaps} ` +
    `of ${skipped}; senders ${JSON.stringify(link.senders)})`);
  check(link.unusable_state_messages === failedOdometry && failedOdometry === 5,
    `each failed estimate (quality -1) skipped and counted (${link.unusable_state_messages} of ${failedOdometry})`);
  check(v1Sent > 0 && link.v1_markers >= v1Sent, `v1 frames counted in results.json (${link.v1_markers} of ${v1Sent})`);
  check(Math.min(...thr) > 0.6 && Math.max(...thr) < 0.67, `hover throttle near 0.634 (${Math.min(...thr).toFixed(3)}..${Math.max(...thr).toFixed(3)})`);
}

await codecCrosscheck();
await vehicleAgainstFly();
console.log(failures === 0 ? 'node-mavlink cross-check: all passed' : `node-mavlink cross-check: ${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
