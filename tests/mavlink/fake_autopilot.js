// A fake PX4 autopilot for the agent's MAVLink tests, written with npm's
// node-mavlink (a peer written by others, installed by peer/setup.sh), over
// UDP like PX4 SITL: from its own port it sends HEARTBEAT at 1 Hz and
// LOCAL_POSITION_NED to 127.0.0.1:PORT (the agent's offboard port) and takes
// the agent's frames on its own port.
//
//   node fake_autopilot.js PEER_DIR PORT [--offboard-loss S] [--delay-ms D] [--omega W]
//
// Its behaviour is PX4's as far as the agent sees it:
//   - modes POSCTL (main mode 3) and OFFBOARD (6) in HEARTBEAT custom_mode
//     bits 16–23 (px4_custom_mode.h), MAV_MODE_FLAG_CUSTOM_MODE_ENABLED set;
//   - MAV_CMD_DO_SET_MODE to OFFBOARD is accepted only after at least 1 s of
//     setpoints, the last one less than 0.5 s old; refused
//     (MAV_RESULT_TEMPORARILY_REJECTED) otherwise;
//   - OFFBOARD is left for POSCTL when no setpoint came for --offboard-loss
//     seconds (PX4's COM_OF_LOSS_T; default 1);
//   - MAV_CMD_REQUEST_MESSAGE 49 answers GPS_GLOBAL_ORIGIN: the EKF origin
//     1 km north and 1 km east of 48.3538 N 11.7861 E;
//   - MAV_CMD_SET_MESSAGE_INTERVAL 32 sets the LOCAL_POSITION_NED rate.
// Its velocity loop is not the paper's first-order model: a second-order
// response (natural frequency --omega rad/s, damping 0.7) to the setpoint as
// it was --delay-ms ago (default 80 ms), integrated at 200 Hz.
// SIGHUP switches to POSCTL (the pilot takes over); setpoints_since_pilot
// then counts the setpoints that arrive after the next HEARTBEAT (the first
// that shows it). SIGUSR2 prints {"mode","setpoints","setpoints_since_pilot",
// "mode_requests","x","y"} on stdout. SIGWINCH cuts the link (nothing sent,
// everything received dropped, the autopilot running on) and restores it;
// SIGSTOP/SIGCONT stop the whole process (the kernel keeps what arrives).
'use strict';
const dgram = require('dgram');
const path = require('path');

const argv = process.argv.slice(2);
const [peerDir, portText] = argv;
const option = (name, fallback) => {
  const i = argv.indexOf(name);
  return i >= 0 ? Number(argv[i + 1]) : fallback;
};
if (!peerDir || !portText) {
  process.stderr.write('usage: node fake_autopilot.js PEER_DIR PORT [--offboard-loss S] ' +
                       '[--delay-ms D] [--omega W]\n');
  process.exit(2);
}
const agentPort = Number(portText);
const offboardLossS = option('--offboard-loss', 1.0);
const delayS = option('--delay-ms', 80) / 1000;
const omega = option('--omega', 4.0);

const mavlink = require(path.resolve(peerDir, 'node_modules', 'node-mavlink'));
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } = mavlink;
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

const POSCTL = 3, OFFBOARD = 6;
const MAV_CMD_DO_SET_MODE = 176, MAV_CMD_SET_MESSAGE_INTERVAL = 511, MAV_CMD_REQUEST_MESSAGE = 512;
const now = () => Number(process.hrtime.bigint()) / 1e9;

const state = {
  mode: POSCTL,
  firstSetpoint: 0,   // of the current stream
  lastSetpoint: 0,
  setpoints: 0,
  setpointsSincePilot: 0,
  modeRequests: 0,
  positionRateHz: 0,  // until asked
  x: 0, y: 0, z: 0, vx: 0, vy: 0, ax: 0, ay: 0,
  history: [],        // [time, vx, vy] of the setpoints, for the delay
};

let pilotPending = false;  // SIGHUP came: reset the count at the next HEARTBEAT
let muted = false;         // SIGWINCH toggles: the link cut, nothing in or out
const protocol = new MavLinkProtocolV2(1, 1);  // system 1, MAV_COMP_ID_AUTOPILOT1
let seq = 0;
const socket = dgram.createSocket('udp4');
function send(msg) {
  if (muted) return;
  const frame = protocol.serialize(msg, seq);
  seq = (seq + 1) & 0xff;
  socket.send(frame, agentPort, '127.0.0.1');
}

function heartbeat() {
  const h = new minimal.Heartbeat();
  h.type = 2;           // MAV_TYPE_QUADROTOR
  h.autopilot = 12;     // MAV_AUTOPILOT_PX4
  h.baseMode = 1 | 128; // CUSTOM_MODE_ENABLED | SAFETY_ARMED
  h.customMode = state.mode << 16;
  h.systemStatus = 4;   // MAV_STATE_ACTIVE
  h.mavlinkVersion = 3;
  send(h);
  if (pilotPending) {
    pilotPending = false;
    state.setpointsSincePilot = 0;
  }
}

function ack(command, result) {
  const a = new common.CommandAck();
  a.command = command;
  a.result = result;
  a.progress = 0;
  a.resultParam2 = 0;
  a.targetSystem = 1;
  a.targetComponent = 191;
  send(a);
}

function origin() {
  const o = new common.GpsGlobalOrigin();
  // 1 km north and east of the airspace origin (48.3538, 11.7861).
  o.latitude = Math.round((48.3538 + 0.0089932) * 1e7);
  o.longitude = Math.round((11.7861 + 0.0135163) * 1e7);
  o.altitude = 453000;
  o.timeUsec = 0n;
  send(o);
}

function onCommand(c) {
  if (c.command === MAV_CMD_DO_SET_MODE) {
    ++state.modeRequests;
    const t = now();
    const streaming = state.firstSetpoint > 0 && t - state.firstSetpoint >= 1.0 &&
                      t - state.lastSetpoint < 0.5;
    if (c._param2 === OFFBOARD && streaming) {
      state.mode = OFFBOARD;
      ack(c.command, 0);  // MAV_RESULT_ACCEPTED
    } else {
      ack(c.command, 1);  // MAV_RESULT_TEMPORARILY_REJECTED
    }
  } else if (c.command === MAV_CMD_REQUEST_MESSAGE && c._param1 === 49) {
    ack(c.command, 0);
    origin();
  } else if (c.command === MAV_CMD_SET_MESSAGE_INTERVAL && c._param1 === 32) {
    state.positionRateHz = c._param2 > 0 ? 1e6 / c._param2 : 0;
    ack(c.command, 0);
  } else {
    ack(c.command, 3);  // MAV_RESULT_UNSUPPORTED
  }
}

function onSetpoint(s) {
  const t = now();
  if (state.lastSetpoint === 0 || t - state.lastSetpoint > 0.5) state.firstSetpoint = t;
  state.lastSetpoint = t;
  ++state.setpoints;
  ++state.setpointsSincePilot;
  state.history.push([t, s.vx, s.vy]);
}

const splitter = new MavLinkPacketSplitter();
const parser = splitter.pipe(new MavLinkPacketParser());
parser.on('data', (packet) => {
  const clazz = REGISTRY[packet.header.msgid];
  if (!clazz) return;
  const data = packet.protocol.data(packet.payload, clazz);
  if (clazz === common.CommandLong) onCommand(data);
  else if (clazz === common.SetPositionTargetLocalNed) onSetpoint(data);
});
socket.on('message', (buffer) => {
  if (!muted) splitter.write(buffer);
});

// The vehicle: a second-order velocity loop on the delayed setpoint (OFFBOARD),
// holding still otherwise (POSCTL with centred sticks).
let last = now();
setInterval(() => {
  const t = now();
  const dt = Math.min(t - last, 0.05);
  last = t;
  if (state.mode === OFFBOARD && state.lastSetpoint > 0 && t - state.lastSetpoint > offboardLossS) {
    state.mode = POSCTL;  // PX4's offboard loss failsafe
  }
  let cx = 0, cy = 0;
  if (state.mode === OFFBOARD) {
    while (state.history.length > 1 && state.history[1][0] <= t - delayS) state.history.shift();
    if (state.history.length > 0 && state.history[0][0] <= t - delayS) {
      [, cx, cy] = state.history[0];
    }
  }
  const zeta = 0.7;
  state.ax += (omega * omega * (cx - state.vx) - 2 * zeta * omega * state.ax) * dt;
  state.ay += (omega * omega * (cy - state.vy) - 2 * zeta * omega * state.ay) * dt;
  state.vx += state.ax * dt;
  state.vy += state.ay * dt;
  state.x += state.vx * dt;
  state.y += state.vy * dt;
}, 5);

setInterval(heartbeat, 1000);
let lastPosition = 0;
setInterval(() => {
  const t = now();
  if (state.positionRateHz <= 0 || t - lastPosition < 1 / state.positionRateHz - 0.002) return;
  lastPosition = t;
  const p = new common.LocalPositionNed();
  p.timeBootMs = Math.round(t * 1000) >>> 0;
  p.x = state.x; p.y = state.y; p.z = state.z;
  p.vx = state.vx; p.vy = state.vy; p.vz = 0;
  send(p);
}, 5);

// Signals, since the test drives it as a child without stdin: SIGHUP, the
// pilot takes over (POSCTL); SIGUSR2, print the counters.
process.on('SIGHUP', () => {
  state.mode = POSCTL;
  pilotPending = true;
});
process.on('SIGWINCH', () => {
  muted = !muted;
});
process.on('SIGUSR2', () => {
  process.stdout.write(JSON.stringify({
    mode: state.mode === OFFBOARD ? 'OFFBOARD' : 'POSCTL',
    setpoints: state.setpoints,
    setpoints_since_pilot: state.setpointsSincePilot,
    mode_requests: state.modeRequests,
    x: state.x,
    y: state.y,
  }) + '\n');
});
socket.bind(0, '127.0.0.1', () => heartbeat());
