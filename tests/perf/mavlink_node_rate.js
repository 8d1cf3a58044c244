// node-mavlink's rate for the two operations of mavlink_bench.cpp, to report
// beside it: encoding SET_POSITION_TARGET_LOCAL_NED (MavLinkProtocolV2
// serialize) and decoding a stream of LOCAL_POSITION_NED frames
// (MavLinkPacketSplitter -> MavLinkPacketParser -> protocol.data).
//   tests/mavlink/peer/setup.sh build/ci
//   node tests/perf/mavlink_node_rate.js build/ci/mavlink-peer [SECONDS]
// Prints one JSON line: each rate per second of wall-clock time (*_frames_per_s)
// and per second of the process's CPU time (*_frames_per_cpu_s: user + system
// of every thread, node's garbage collector's included), the latter being
// Google Benchmark's measure (its rate counters divide by CPU time).
'use strict';
const path = require('path');
const { Readable } = require('stream');

const [peerDir, secondsArg] = process.argv.slice(2);
if (!peerDir) {
  process.stderr.write('usage: node mavlink_node_rate.js PEER_DIR [SECONDS]\n');
  process.exit(2);
}
const seconds = Number(secondsArg || 2);
const { common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser } = require(
  path.resolve(peerDir, 'node_modules', 'node-mavlink'));

// Frames per second of `step` (returning how many frames it did) run for
// `seconds` (awaited, so that it may be async): { wall, cpu }, per second of
// wall-clock time and per second of the process's CPU time.
async function timedRate(step) {
  const cpuStart = process.cpuUsage();
  const start = process.hrtime.bigint();
  const end = start + BigInt(Math.round(seconds * 1e9));
  let frames = 0;
  let now = start;
  while (now < end) {
    frames += await step();
    now = process.hrtime.bigint();
  }
  const cpu = process.cpuUsage(cpuStart);
  return { wall: frames / (Number(now - start) / 1e9),
           cpu: frames / ((cpu.user + cpu.system) / 1e6) };
}
function encodeRate() {
  const protocol = new MavLinkProtocolV2(255, 190);
  const msg = new common.SetPositionTargetLocalNed();
  Object.assign(msg, {
    timeBootMs: 0, targetSystem: 1, targetComponent: 1, coordinateFrame: 1, typeMask: 3527,
    x: 0, y: 0, z: 0, vx: 3.5, vy: -1.25, vz: 0.5, afx: 0, afy: 0, afz: 0, yaw: 0, yawRate: 0,
  });
  let frames = 0;
  const rate = timedRate(() => {
    for (let i = 0; i < 1000; ++i) {
      msg.timeBootMs = (msg.timeBootMs + 1) >>> 0;
      msg.vx += 0.001;
      protocol.serialize(msg, frames & 0xff);
      ++frames;
    }
    return 1000;
  });
  return rate;
}

async function decodeRate() {
  const protocol = new MavLinkProtocolV2(1, 1);
  const frames = [];
  for (let i = 0; i < 10000; ++i) {
    const msg = new common.LocalPositionNed();
    const t = i * 0.02;
    Object.assign(msg, { timeBootMs: i * 20, x: 100 + t, y: -50 + 0.5 * t, z: -30, vx: 1, vy: 0.5,
                         vz: 0.01 });
    frames.push(protocol.serialize(msg, i & 0xff));
  }
  const stream = Buffer.concat(frames);
  const clazz = common.REGISTRY[32];
  let sum = 0;
  return timedRate(async () => {
    // 4 KiB chunks, as a socket delivers them.
    const chunks = [];
    for (let at = 0; at < stream.length; at += 4096) chunks.push(stream.subarray(at, at + 4096));
    const reader = Readable.from(chunks).pipe(new MavLinkPacketSplitter())
      .pipe(new MavLinkPacketParser());
    let decoded = 0;
    for await (const packet of reader) {
      sum += packet.protocol.data(packet.payload, clazz).x;
      ++decoded;
    }
    if (decoded !== 10000) throw new Error(`decoded ${decoded} of 10000 frames`);
    return decoded;
  });
}

(async () => {
  const e = await encodeRate();
  const d = await decodeRate();
  console.log(JSON.stringify({
    node: process.version,
    node_mavlink: require(path.resolve(peerDir, 'node_modules', 'node-mavlink', 'package.json')).version,
    seconds,
    encode_set_position_target_local_ned_frames_per_s: Math.round(e.wall),
    decode_local_position_ned_frames_per_s: Math.round(d.wall),
    encode_set_position_target_local_ned_frames_per_cpu_s: Math.round(e.cpu),
    decode_local_position_ned_frames_per_cpu_s: Math.round(d.cpu),
  }));
})();
