// A fake autopilot for the agent's MAVLink tests, written with npm's
// node-mavlink (a peer written by others, installed by peer/setup.sh): PX4 by
// default, or ArduPilot (ArduCopter) with --autopilot ardupilot, as a ground
// station sees them.
//
//   node fake_autopilot.js PEER_DIR PORT [--autopilot px4|ardupilot] [--tcp]
//        [--offboard-loss S] [--guided-timeout S] [--delay-ms D] [--omega W]
//        [--start N,E] [--start-alt M] [--disarmed] [--origin N,E] [--home N,E]
//        [--adsb ICAO,N,E,VN,VE,ALT_M]... [--log FILE] [--heartbeat-log FILE]
//
//   --autopilot px4|ardupilot  the flavour (default px4)
//   --tcp                 TCP instead of UDP (below); PORT 0: a free port
//   --offboard-loss S     PX4 only: COM_OF_LOSS_T (default 1)
//   --guided-timeout S    ArduPilot only: GUID_TIMEOUT (default 3)
//   --delay-ms D          actuator delay of the velocity loop (default 80)
//   --omega W             natural frequency of the velocity loop, rad/s (default 4)
//   --start N,E           initial local NED x (north), y (east), m from the
//                         EKF origin (default 0,0)
//   --start-alt M         initial altitude, m (default 10 ArduPilot, 0 PX4)
//   --disarmed            ArduPilot only: start disarmed on the ground
//                         (altitude 0, --start-alt ignored)
//   --origin N,E          the EKF origin, m north and east of the airspace
//                         origin (default 1000,1000)
//   --home N,E            HOME_POSITION, m north and east of the EKF origin
//                         (default -300,-400: 500 m from it, as home and the
//                         EKF origin can be)
//   --adsb ICAO,N,E,VN,VE,ALT_M  an intruder from the onboard ADS-B receiver
//                         (below); may be repeated
//   --log FILE            append a JSON line per 20 ms of simulated time (below)
//   --heartbeat-log FILE  append a line per HEARTBEAT sent: the wall-clock
//                         time (ms since the UNIX epoch, 3 decimals) when the
//                         link took it (the send's callback)
// Options of the other flavour are accepted and ignored; an unknown option or
// a malformed value exits with the usage and status 2.
//
// The link. UDP (default), like PX4 SITL: from its own port it sends to
// 127.0.0.1:PORT (the agent's offboard port) and takes the agent's frames on
// its own port. --tcp, like ArduPilot SITL's tcp:5760: it listens on
// 127.0.0.1:PORT and, once listening, prints one line {"tcp_port": N} on
// stdout. One client at a time: a second one is held (connected, unread and
// unanswered) until the first disconnects, then served; nothing is sent while
// no client is served, and the autopilot runs on between clients. HEARTBEAT
// goes out at 1 Hz and once at start (UDP) or when a client is served (TCP);
// LOCAL_POSITION_NED and GLOBAL_POSITION_INT at the rates asked for (none
// until then: a new process has forgotten what the last one was asked).
// Commands are answered with a COMMAND_ACK addressed to their sender.
// time_boot_ms counts from the process's start.
//
// Both flavours:
//   - MAV_CMD_REQUEST_MESSAGE 49 answers GPS_GLOBAL_ORIGIN: the EKF origin
//     (--origin; 453 m above MSL) from the airspace origin 48.3538 N 11.7861 E;
//   - MAV_CMD_REQUEST_MESSAGE 242 answers HOME_POSITION (--home, 453 m);
//   - MAV_CMD_SET_MESSAGE_INTERVAL 32 sets the LOCAL_POSITION_NED rate, 33
//     the GLOBAL_POSITION_INT rate (its position the EKF origin plus the
//     local x, y; alt the origin's less z);
//   - other commands: MAV_RESULT_UNSUPPORTED.
//
// PX4 (HEARTBEAT type QUADROTOR, autopilot PX4, always armed and ACTIVE):
//   - modes POSCTL (main mode 3) and OFFBOARD (6) in HEARTBEAT custom_mode
//     bits 16–23 (px4_custom_mode.h), MAV_MODE_FLAG_CUSTOM_MODE_ENABLED set;
//     it starts in POSCTL;
//   - MAV_CMD_DO_SET_MODE to OFFBOARD is accepted only after at least 1 s of
//     setpoints, the last one less than 0.5 s old; refused
//     (MAV_RESULT_TEMPORARILY_REJECTED) otherwise;
//   - OFFBOARD is left for POSCTL when no setpoint came for --offboard-loss
//     seconds (PX4's COM_OF_LOSS_T);
//   - in OFFBOARD it flies the setpoints' vx, vy; its altitude never changes.
//
// ArduPilot (HEARTBEAT type QUADROTOR, autopilot ARDUPILOTMEGA, base_mode
// CUSTOM_MODE_ENABLED | SAFETY_ARMED when armed, system_status ACTIVE when
// armed else STANDBY, custom_mode the ArduCopter mode number, mode.h):
//   - modes STABILIZE 0, GUIDED 4, LOITER 5, RTL 6, LAND 9; it starts in
//     LOITER, armed and hovering at --start-alt (--disarmed: disarmed on the
//     ground);
//   - MAV_CMD_DO_SET_MODE, param1 with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED and
//     param2 one of those modes: accepted at once (no setpoint stream first);
//     another param2: MAV_RESULT_DENIED; param1 without the flag:
//     MAV_RESULT_UNSUPPORTED;
//   - MAV_CMD_COMPONENT_ARM_DISARM: param1 1 arms in GUIDED or LOITER (already
//     armed: accepted), param1 0 disarms when landed (altitude < 0.2 m);
//     refused with MAV_RESULT_FAILED otherwise;
//   - MAV_CMD_NAV_TAKEOFF: armed and in GUIDED only (MAV_RESULT_FAILED
//     otherwise, or when param7 is not a positive altitude): climbs to param7
//     metres (z = -param7);
//   - in GUIDED, armed and airborne (altitude > 0.5 m), it flies the setpoints'
//     vx, vy and their z (unless type_mask has POSITION_TARGET_TYPEMASK_Z_IGNORE);
//     setpoints that come in another mode or on the ground are counted but not
//     flown. No setpoint for --guided-timeout seconds (GUID_TIMEOUT): it stops
//     and holds its altitude, and stays in GUIDED;
//   - LOITER, STABILIZE and RTL hold position and altitude (RTL does not fly
//     home); LAND descends to the ground. The vertical speed is at most 1 m/s;
//     on reaching the ground it is landed (armed until disarmed).
//
// The vehicle's horizontal velocity loop is not the paper's first-order model:
// a second-order response (natural frequency --omega rad/s, damping 0.7) to
// the setpoint as it was --delay-ms ago, integrated at 200 Hz (the step capped
// at 50 ms: simulated time lags when the process was stopped). Setpoints are
// SET_POSITION_TARGET_LOCAL_NED, their vx, vy taken as north and east
// velocities whatever the frame and the rest of type_mask.
//
// --adsb ICAO,N,E,VN,VE,ALT_M: an aircraft, ICAO its 24-bit address in hex, at
// N, E metres north and east of the airspace origin (not the EKF origin) when
// the fake starts and moving at VN, VE m/s, at ALT_M metres (geometric, above
// MSL): ADSB_VEHICLE at 2 Hz from the autopilot (heading and hor_velocity from
// VN, VE, ver_velocity 0, callsign TEST1, emitter LIGHT, tslc 0, squawk 1200,
// flags LATLON | ALTITUDE | HEADING | VELOCITY | CALLSIGN). Metres are turned
// into degrees with 0.0089930° of latitude and 0.0134928° of longitude per km (WGS-84 radii of curvature there).
//
// --log FILE: per 20 ms of simulated time one line {"t" (s of simulated time
// since start), "cmd_vx", "cmd_vy" (the last setpoint's, as received: not
// delayed, 0 before the first), "vx", "vy", "x", "y", "z" (NED, m), "mode"}.
//
// Signals, since the test drives it as a child without stdin: SIGHUP switches
// to POSCTL (PX4) or LOITER (ArduPilot): the pilot takes over;
// setpoints_since_pilot then counts the setpoints that arrive after the next
// HEARTBEAT (the first that shows it). SIGUSR2 prints {"mode", "setpoints",
// "setpoints_since_pilot", "mode_requests", "x", "y", "autopilot" ("PX4" or
// "ARDUPILOT"), "armed", "z", "vx", "vy", "connections" (TCP clients served so
// far; 0 over UDP), "position_rate_hz", "global_rate_hz" (as asked; 0 before),
// "origin_requests", "home_requests"} on stdout, "mode" being OFFBOARD or POSCTL (PX4) or
// STABILIZE, GUIDED, LOITER, RTL or LAND (ArduPilot). SIGWINCH cuts the link
// (nothing sent, everything received dropped, the autopilot running on) and
// restores it; SIGSTOP/SIGCONT stop the whole process (the kernel keeps what
// arrives). SIGTERM and SIGINT end it.
'use strict';
const dgram = require('dgram');
const fs = require('fs');
const net = require('net');
const path = require('path');

// ---------------------------------------------------------------- command line

const USAGE = 'usage: node fake_autopilot.js PEER_DIR PORT [--autopilot px4|ardupilot] [--tcp]\n' +
              '       [--offboard-loss S] [--guided-timeout S] [--delay-ms D] [--omega W]\n' +
              '       [--start N,E] [--start-alt M] [--disarmed] [--origin N,E] [--home N,E]\n' +
              '       [--adsb ICAO,N,E,VN,VE,ALT_M]... [--log FILE] [--heartbeat-log FILE]\n';
function usage(why) {
  process.stderr.write((why ? `fake_autopilot.js: ${why}\n` : '') + USAGE);
  process.exit(2);
}

// `count` finite numbers separated by commas.
function numbers(name, text, count) {
  const parts = text.split(',');
  const values = parts.map(Number);
  if (parts.length !== count || parts.some((p) => p.trim() === '') ||
      !values.every(Number.isFinite)) {
    usage(`${name}: expected ${count} number${count > 1 ? 's' : ''}, got '${text}'`);
  }
  return values;
}

function parseAdsb(text) {
  const [icaoText, ...rest] = text.split(',');
  if (!/^[0-9a-f]{1,6}$/i.test(icaoText || '')) usage(`--adsb: ICAO must be 24-bit hex, got '${text}'`);
  const [n, e, vn, ve, altM] = numbers('--adsb N,E,VN,VE,ALT_M', rest.join(','), 5);
  return { icao: parseInt(icaoText, 16), n, e, vn, ve, altM };
}

function parseCommandLine(argv) {
  const [peerDir, portText] = argv;
  if (!peerDir || !portText) usage();
  const o = {
    peerDir,
    port: Number(portText),
    autopilot: 'px4',
    tcp: false,
    offboardLossS: 1.0,
    guidedTimeoutS: 3.0,
    delayS: 0.08,
    omega: 4.0,
    start: [0, 0],
    startAlt: null,  // the flavour's default
    disarmed: false,
    origin: [1000, 1000],
    home: [-300, -400],
    adsb: [],
    log: null,
    heartbeatLog: null,
  };
  for (let i = 2; i < argv.length; ++i) {
    const name = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${name} needs a value`);
      return argv[++i];
    };
    const number = () => numbers(name, value(), 1)[0];
    const positive = () => {
      const x = number();
      if (!(x > 0)) usage(`${name} must be positive`);
      return x;
    };
    switch (name) {
      case '--autopilot':
        o.autopilot = value();
        if (o.autopilot !== 'px4' && o.autopilot !== 'ardupilot') {
          usage(`--autopilot must be px4 or ardupilot, got '${o.autopilot}'`);
        }
        break;
      case '--tcp': o.tcp = true; break;
      case '--offboard-loss': o.offboardLossS = positive(); break;
      case '--guided-timeout': o.guidedTimeoutS = positive(); break;
      case '--delay-ms':
        o.delayS = number() / 1000;
        if (o.delayS < 0) usage('--delay-ms must not be negative');
        break;
      case '--omega': o.omega = positive(); break;
      case '--start': o.start = numbers(name, value(), 2); break;
      case '--start-alt':
        o.startAlt = number();
        if (o.startAlt < 0) usage('--start-alt must not be negative');
        break;
      case '--disarmed': o.disarmed = true; break;
      case '--origin': o.origin = numbers(name, value(), 2); break;
      case '--home': o.home = numbers(name, value(), 2); break;
      case '--heartbeat-log': o.heartbeatLog = value(); break;
      case '--adsb': o.adsb.push(parseAdsb(value())); break;
      case '--log': o.log = value(); break;
      default: usage(`unknown option '${name}'`);
    }
  }
  if (!Number.isInteger(o.port) || o.port < (o.tcp ? 0 : 1) || o.port > 65535) {
    usage(`PORT '${portText}'`);
  }
  return o;
}

const opts = parseCommandLine(process.argv.slice(2));
const ardupilot = opts.autopilot === 'ardupilot';

const mavlink = require(path.resolve(opts.peerDir, 'node_modules', 'node-mavlink'));
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } = mavlink;
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

// ------------------------------------------------------------------- constants

const PX4_POSCTL = 3, PX4_OFFBOARD = 6;  // px4_custom_mode.h main modes
const STABILIZE = 0, GUIDED = 4, LOITER = 5, RTL = 6, LAND = 9;  // ArduCopter/mode.h
const ARDUCOPTER_MODES = { [STABILIZE]: 'STABILIZE', [GUIDED]: 'GUIDED', [LOITER]: 'LOITER',
                           [RTL]: 'RTL', [LAND]: 'LAND' };
const MAV_CMD_NAV_TAKEOFF = 22, MAV_CMD_DO_SET_MODE = 176, MAV_CMD_COMPONENT_ARM_DISARM = 400;
const MAV_CMD_SET_MESSAGE_INTERVAL = 511, MAV_CMD_REQUEST_MESSAGE = 512;
const ACCEPTED = 0, TEMPORARILY_REJECTED = 1, DENIED = 2, UNSUPPORTED = 3, FAILED = 4;  // MAV_RESULT
const MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1, MAV_MODE_FLAG_SAFETY_ARMED = 128;
const POSITION_TARGET_TYPEMASK_Z_IGNORE = 4;

const AIRSPACE_LAT = 48.3538, AIRSPACE_LON = 11.7861;  // the airspace origin
const LAT_DEG_PER_KM = 0.0089930, LON_DEG_PER_KM = 0.0134928;  // at that latitude
const CLIMB_RATE = 1.0;        // m/s, ArduPilot's vertical speed limit here
const AIRBORNE_ALT = 0.5;      // m: above it, GUIDED flies the setpoints
const LANDED_ALT = 0.2;        // m: below it, ArduPilot may be disarmed
const LOG_PERIOD_MS = 20;

const now = () => Number(process.hrtime.bigint()) / 1e9;
const bootTime = now();
const timeBootMs = (t) => Math.round((t - bootTime) * 1000) >>> 0;
// Degrees E7 of a point `n`, `e` m north and east of the airspace origin.
const latE7 = (n) => Math.round((AIRSPACE_LAT + n / 1000 * LAT_DEG_PER_KM) * 1e7);
const lonE7 = (e) => Math.round((AIRSPACE_LON + e / 1000 * LON_DEG_PER_KM) * 1e7);
const ORIGIN_ALT_MM = 453000;

// ----------------------------------------------------------------------- state

const startAlt = opts.startAlt ?? (ardupilot ? 10 : 0);
const onGround = ardupilot && (opts.disarmed || startAlt === 0);
const startZ = onGround || startAlt === 0 ? 0 : -startAlt;
const state = {
  mode: ardupilot ? LOITER : PX4_POSCTL,
  armed: !(ardupilot && opts.disarmed),
  flying: !onGround,  // ArduPilot: in the air or taking off
  firstSetpoint: 0,   // of the current stream
  lastSetpoint: 0,
  setpoints: 0,
  setpointsSincePilot: 0,
  modeRequests: 0,
  positionRateHz: 0,  // until asked
  globalRateHz: 0,    // until asked
  originRequests: 0,
  homeRequests: 0,
  x: opts.start[0], y: opts.start[1], z: startZ, vx: 0, vy: 0, vz: 0, ax: 0, ay: 0,
  zTarget: startZ,    // ArduPilot's altitude target (NED z)
  guidedSetpoint: 0,  // ArduPilot: arrival of the last setpoint GUIDED flies (0: none yet)
  cmdVx: 0, cmdVy: 0, // the last setpoint's, undelayed
  history: [],        // [time, vx, vy] of the setpoints flown, for the delay
  connections: 0,     // TCP clients served
  simTime: 0,         // s integrated since start
};

const modeName = () => (ardupilot ? ARDUCOPTER_MODES[state.mode]
                                  : state.mode === PX4_OFFBOARD ? 'OFFBOARD' : 'POSCTL');
const altitude = () => -state.z;

// -------------------------------------------------------------------- the link

let pilotPending = false;  // SIGHUP came: reset the count at the next HEARTBEAT
let muted = false;         // SIGWINCH toggles: the link cut, nothing in or out
const protocol = new MavLinkProtocolV2(1, 1);  // system 1, MAV_COMP_ID_AUTOPILOT1
let seq = 0;
let transmit;  // (frame, sent) → void: to the agent (sent() once the link took it), or nowhere

function send(msg, sent) {
  if (muted) return;
  const frame = protocol.serialize(msg, seq);
  seq = (seq + 1) & 0xff;
  transmit(frame, sent);
}

// MAVLink bytes in, messages handled; a fresh one per TCP connection. Nothing
// that arrives may end the process: a packet the peer's parser or a handler
// chokes on is reported on stderr and the parser rebuilt.
function frameReader() {
  let splitter = null;
  const complain = (error) => process.stderr.write(`fake_autopilot.js: dropped input: ${error}\n`);
  const open = () => {
    const s = new MavLinkPacketSplitter();
    const parser = s.pipe(new MavLinkPacketParser());
    const broken = (error) => {
      complain(error);
      if (splitter === s) splitter = null;
    };
    s.on('error', broken);
    parser.on('error', broken);
    parser.on('data', (packet) => {
      try {
        onPacket(packet);
      } catch (error) {
        complain(error);
      }
    });
    return s;
  };
  return {
    write(bytes) {
      try {
        splitter = splitter || open();
        splitter.write(bytes);
      } catch (error) {
        complain(error);
        splitter = null;
      }
    },
  };
}

function onPacket(packet) {
  const clazz = REGISTRY[packet.header.msgid];
  if (!clazz) return;
  const data = packet.protocol.data(packet.payload, clazz);
  if (clazz === common.CommandLong) onCommand(data, packet.header);
  else if (clazz === common.SetPositionTargetLocalNed) onSetpoint(data);
}

function openUdp() {
  const socket = dgram.createSocket('udp4');
  const reader = frameReader();
  transmit = (frame, sent) => socket.send(frame, opts.port, '127.0.0.1', () => sent && sent());
  socket.on('message', (buffer) => {
    if (!muted) reader.write(buffer);
  });
  socket.bind(0, '127.0.0.1', () => heartbeat());
}

function openTcp() {
  let client = null;   // the one served
  const waiting = [];  // connected, held until it goes
  transmit = (frame, sent) => {
    if (client && client.writable) client.write(frame, () => sent && sent());
  };
  const serveNext = () => {
    if (client || waiting.length === 0) return;
    client = waiting.shift();
    ++state.connections;
    const reader = frameReader();
    client.on('data', (bytes) => {
      if (!muted) reader.write(bytes);
    });
    client.resume();
    heartbeat();
  };
  const server = net.createServer((socket) => {
    socket.pause();
    socket.setNoDelay(true);
    socket.on('error', () => {});  // a reset: 'close' follows
    socket.on('close', () => {
      const i = waiting.indexOf(socket);
      if (i >= 0) waiting.splice(i, 1);
      if (socket === client) {
        client = null;
        serveNext();
      }
    });
    waiting.push(socket);
    serveNext();
  });
  server.on('error', (error) => {
    process.stderr.write(`fake_autopilot.js: TCP: ${error.message}\n`);
    process.exit(1);
  });
  server.listen(opts.port, '127.0.0.1', () => {
    process.stdout.write(`{"tcp_port": ${server.address().port}}\n`);
  });
}

// ----------------------------------------------------------- messages it sends

function heartbeat() {
  const h = new minimal.Heartbeat();
  h.type = 2;  // MAV_TYPE_QUADROTOR
  if (ardupilot) {
    h.autopilot = 3;  // MAV_AUTOPILOT_ARDUPILOTMEGA
    h.baseMode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (state.armed ? MAV_MODE_FLAG_SAFETY_ARMED : 0);
    h.customMode = state.mode;
    h.systemStatus = state.armed ? 4 : 3;  // MAV_STATE_ACTIVE, MAV_STATE_STANDBY
  } else {
    h.autopilot = 12;  // MAV_AUTOPILOT_PX4
    h.baseMode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | MAV_MODE_FLAG_SAFETY_ARMED;
    h.customMode = state.mode << 16;
    h.systemStatus = 4;  // MAV_STATE_ACTIVE
  }
  h.mavlinkVersion = 3;
  send(h, opts.heartbeatLog === null ? undefined : () => {
    const wallMs = performance.timeOrigin + performance.now();
    fs.appendFileSync(opts.heartbeatLog, wallMs.toFixed(3) + '\n');
  });
  if (pilotPending) {
    pilotPending = false;
    state.setpointsSincePilot = 0;
  }
}

function ack(command, result, to) {
  const a = new common.CommandAck();
  a.command = command;
  a.result = result;
  a.progress = 0;
  a.resultParam2 = 0;
  a.targetSystem = to.sysid;
  a.targetComponent = to.compid;
  send(a);
}

function origin() {
  const o = new common.GpsGlobalOrigin();
  o.latitude = latE7(opts.origin[0]);
  o.longitude = lonE7(opts.origin[1]);
  o.altitude = ORIGIN_ALT_MM;
  o.timeUsec = 0n;
  send(o);
}

// Home: not the EKF origin (--home from it); the agent must not place by it.
function homePosition() {
  const h = new common.HomePosition();
  h.latitude = latE7(opts.origin[0] + opts.home[0]);
  h.longitude = lonE7(opts.origin[1] + opts.home[1]);
  h.altitude = ORIGIN_ALT_MM;
  h.x = opts.home[0]; h.y = opts.home[1]; h.z = 0;
  h.q = [1, 0, 0, 0];
  h.approachX = 0; h.approachY = 0; h.approachZ = 0;
  h.timeUsec = 0n;
  send(h);
}

function globalPosition(t) {
  const g = new common.GlobalPositionInt();
  g.timeBootMs = timeBootMs(t);
  g.lat = latE7(opts.origin[0] + state.x);
  g.lon = lonE7(opts.origin[1] + state.y);
  g.alt = Math.round(ORIGIN_ALT_MM - state.z * 1000);
  g.relativeAlt = Math.round(-state.z * 1000);
  g.vx = Math.round(state.vx * 100); g.vy = Math.round(state.vy * 100);
  g.vz = Math.round(state.vz * 100);
  g.hdg = 65535;
  send(g);
}

function localPosition(t) {
  const p = new common.LocalPositionNed();
  p.timeBootMs = timeBootMs(t);
  p.x = state.x; p.y = state.y; p.z = state.z;
  p.vx = state.vx; p.vy = state.vy; p.vz = state.vz;
  send(p);
}

// An aircraft of --adsb, `elapsed` seconds after the start.
function adsbVehicle(aircraft, elapsed) {
  const { icao, vn, ve, altM } = aircraft;
  const n = aircraft.n + vn * elapsed, e = aircraft.e + ve * elapsed;
  const m = new common.AdsbVehicle();
  m.ICAOAddress = icao;  // sic: node-mavlink's name for ICAO_address
  m.lat = latE7(n);
  m.lon = lonE7(e);
  m.altitudeType = 1;  // ADSB_ALTITUDE_TYPE_GEOMETRIC
  m.altitude = Math.round(altM * 1000);
  const headingDeg = (Math.atan2(ve, vn) * 180 / Math.PI + 360) % 360;
  m.heading = Math.round(headingDeg * 100) % 36000;
  m.horVelocity = Math.min(Math.round(Math.hypot(vn, ve) * 100), 0xffff);
  m.verVelocity = 0;
  m.callsign = 'TEST1';  // node-mavlink NUL-fills the rest of char[9]
  m.emitterType = 1;     // ADSB_EMITTER_TYPE_LIGHT
  m.tslc = 0;
  m.flags = 1 | 2 | 4 | 8 | 16;  // LATLON, ALTITUDE, HEADING, VELOCITY, CALLSIGN valid
  m.squawk = 1200;
  send(m);
}

// ------------------------------------------------------- commands and setpoints

function onCommand(c, from) {
  const reply = (result) => ack(c.command, result, from);
  if (c.command === MAV_CMD_REQUEST_MESSAGE && c._param1 === 49) {
    ++state.originRequests;
    reply(ACCEPTED);
    origin();
  } else if (c.command === MAV_CMD_REQUEST_MESSAGE && c._param1 === 242) {
    ++state.homeRequests;
    reply(ACCEPTED);
    homePosition();
  } else if (c.command === MAV_CMD_SET_MESSAGE_INTERVAL && (c._param1 === 32 || c._param1 === 33)) {
    const hz = c._param2 > 0 ? 1e6 / c._param2 : 0;
    if (c._param1 === 32) state.positionRateHz = hz;
    else state.globalRateHz = hz;
    reply(ACCEPTED);
  } else if (c.command === MAV_CMD_DO_SET_MODE) {
    ++state.modeRequests;
    reply(ardupilot ? arduSetModeCommand(c) : px4SetModeCommand(c));
  } else if (ardupilot && c.command === MAV_CMD_COMPONENT_ARM_DISARM) {
    reply(arduArmDisarm(c._param1));
  } else if (ardupilot && c.command === MAV_CMD_NAV_TAKEOFF) {
    reply(arduTakeoff(c._param7));
  } else {
    reply(UNSUPPORTED);
  }
}

function px4SetModeCommand(c) {
  const t = now();
  const streaming = state.firstSetpoint > 0 && t - state.firstSetpoint >= 1.0 &&
                    t - state.lastSetpoint < 0.5;
  if (c._param2 !== PX4_OFFBOARD || !streaming) return TEMPORARILY_REJECTED;
  state.mode = PX4_OFFBOARD;
  return ACCEPTED;
}

function arduSetModeCommand(c) {
  if ((c._param1 & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) === 0) return UNSUPPORTED;
  if (!Object.hasOwn(ARDUCOPTER_MODES, c._param2)) return DENIED;
  arduSetMode(c._param2);
  return ACCEPTED;
}

// Entering a mode (not re-entering it, as ArduCopter's set_mode): position
// and altitude held, LAND going down, GUIDED waiting for setpoints.
function arduSetMode(mode) {
  if (mode === state.mode) return;
  state.mode = mode;
  state.guidedSetpoint = 0;
  state.history = [];
  state.zTarget = mode === LAND ? 0 : state.z;
}

function arduArmDisarm(param1) {
  if (param1 === 1) {
    if (state.armed) return ACCEPTED;
    if (state.mode !== GUIDED && state.mode !== LOITER) return FAILED;
    state.armed = true;
    return ACCEPTED;
  }
  if (param1 === 0) {
    if (!state.armed) return ACCEPTED;
    if (altitude() >= LANDED_ALT) return FAILED;
    Object.assign(state, { armed: false, flying: false, z: 0, zTarget: 0, vz: 0 });
    return ACCEPTED;
  }
  return UNSUPPORTED;
}

function arduTakeoff(altitudeM) {
  if (!state.armed || state.mode !== GUIDED || !(altitudeM > 0)) return FAILED;
  state.flying = true;
  state.zTarget = -altitudeM;
  state.guidedSetpoint = 0;  // the take-off, not the last setpoint, until the next one
  state.history = [];
  return ACCEPTED;
}

function onSetpoint(s) {
  const t = now();
  if (state.lastSetpoint === 0 || t - state.lastSetpoint > 0.5) state.firstSetpoint = t;
  state.lastSetpoint = t;
  ++state.setpoints;
  ++state.setpointsSincePilot;
  if (!Number.isFinite(s.vx) || !Number.isFinite(s.vy)) return;
  state.cmdVx = s.vx;
  state.cmdVy = s.vy;
  if (ardupilot) {
    const flown = state.mode === GUIDED && state.armed && state.flying && altitude() > AIRBORNE_ALT;
    if (!flown) return;
    state.guidedSetpoint = t;
    if ((s.typeMask & POSITION_TARGET_TYPEMASK_Z_IGNORE) === 0 && Number.isFinite(s.z)) {
      state.zTarget = Math.min(s.z, 0);
    }
  }
  state.history.push([t, s.vx, s.vy]);
}

// ------------------------------------------------------------------ the vehicle

// The setpoint as it was --delay-ms ago (0, 0 before the first).
function delayedSetpoint(t) {
  const h = state.history;
  while (h.length > 1 && h[1][0] <= t - opts.delayS) h.shift();
  return h.length > 0 && h[0][0] <= t - opts.delayS ? [h[0][1], h[0][2]] : [0, 0];
}

// The horizontal velocity commanded now.
function px4Command(t) {
  if (state.mode === PX4_OFFBOARD && state.lastSetpoint > 0 &&
      t - state.lastSetpoint > opts.offboardLossS) {
    state.mode = PX4_POSCTL;  // PX4's offboard loss failsafe
  }
  const delayed = delayedSetpoint(t);
  return state.mode === PX4_OFFBOARD ? delayed : [0, 0];
}

function arduCommand(t) {
  if (state.mode !== GUIDED || state.guidedSetpoint === 0) return [0, 0];
  if (t - state.guidedSetpoint > opts.guidedTimeoutS) {
    state.zTarget = state.z;  // GUID_TIMEOUT: stops, holds its altitude
    return [0, 0];
  }
  return delayedSetpoint(t);
}

// ArduPilot's climb or descent toward the target, and the touchdown.
function arduVertical(dt) {
  if (!state.flying) return;
  const error = state.zTarget - state.z;
  const step = Math.sign(error) * Math.min(Math.abs(error), CLIMB_RATE * dt);
  state.z += step;
  state.vz = dt > 0 ? step / dt : 0;
  if (state.z >= 0 && state.zTarget >= 0) {
    Object.assign(state, { flying: false, z: 0, zTarget: 0, vz: 0 });  // landed
  }
}

// The second-order velocity loop (damping 0.7) toward (cx, cy).
function horizontal(cx, cy, dt) {
  const { omega } = opts, zeta = 0.7;
  state.ax += (omega * omega * (cx - state.vx) - 2 * zeta * omega * state.ax) * dt;
  state.ay += (omega * omega * (cy - state.vy) - 2 * zeta * omega * state.ay) * dt;
  state.vx += state.ax * dt;
  state.vy += state.ay * dt;
  state.x += state.vx * dt;
  state.y += state.vy * dt;
}

// Integrates dt seconds with the velocity commanded (cx, cy).
function integrate(cx, cy, dt) {
  if (dt <= 0) return;
  state.simTime += dt;
  if (!ardupilot) {
    horizontal(cx, cy, dt);
    return;
  }
  arduVertical(dt);
  if (state.flying) horizontal(cx, cy, dt);
  else Object.assign(state, { vx: 0, vy: 0, ax: 0, ay: 0 });  // on the ground
}

let logFd = null;
let logged = 0;  // lines written: the next is due at logged * LOG_PERIOD_MS
function logLine() {
  fs.writeSync(logFd, JSON.stringify({
    t: state.simTime,
    cmd_vx: state.cmdVx,
    cmd_vy: state.cmdVy,
    vx: state.vx,
    vy: state.vy,
    x: state.x,
    y: state.y,
    z: state.z,
    mode: modeName(),
  }) + '\n');
}

// A step of the 200 Hz loop, the command taken at its start; with --log, cut
// at each multiple of 20 ms of simulated time to write the line there.
function step(t, dt) {
  const [cx, cy] = ardupilot ? arduCommand(t) : px4Command(t);
  let left = dt;
  while (logFd !== null && state.simTime + left >= logged * LOG_PERIOD_MS / 1000) {
    const due = logged * LOG_PERIOD_MS / 1000;
    const part = Math.max(due - state.simTime, 0);
    integrate(cx, cy, part);
    left -= part;
    state.simTime = due;
    logLine();
    ++logged;
  }
  integrate(cx, cy, left);
}

// --------------------------------------------------------------------- running

if (opts.log !== null) {
  try {
    logFd = fs.openSync(opts.log, 'a');
  } catch (error) {
    usage(`--log: ${error.message}`);
  }
}

const started = now();
let last = started;
setInterval(() => {
  const t = now();
  const dt = Math.min(t - last, 0.05);
  last = t;
  step(t, dt);
}, 5);

setInterval(heartbeat, 1000);
// A stream at the rate SET_MESSAGE_INTERVAL asked for (rateHz(); none at 0).
function stream(rateHz, sendAt) {
  let lastSent = 0;
  setInterval(() => {
    const t = now(), hz = rateHz();
    if (hz <= 0 || t - lastSent < 1 / hz - 0.002) return;
    lastSent = t;
    sendAt(t);
  }, 5);
}
stream(() => state.positionRateHz, localPosition);
stream(() => state.globalRateHz, globalPosition);
if (opts.adsb.length > 0) {
  setInterval(() => {
    const elapsed = now() - started;
    for (const aircraft of opts.adsb) adsbVehicle(aircraft, elapsed);
  }, 500);
}

process.on('SIGHUP', () => {
  if (ardupilot) arduSetMode(LOITER);
  else state.mode = PX4_POSCTL;
  pilotPending = true;
});
process.on('SIGWINCH', () => {
  muted = !muted;
});
process.on('SIGUSR2', () => {
  process.stdout.write(JSON.stringify({
    mode: modeName(),
    setpoints: state.setpoints,
    setpoints_since_pilot: state.setpointsSincePilot,
    mode_requests: state.modeRequests,
    x: state.x,
    y: state.y,
    autopilot: ardupilot ? 'ARDUPILOT' : 'PX4',
    armed: state.armed,
    z: state.z,
    vx: state.vx,
    vy: state.vy,
    connections: state.connections,
    position_rate_hz: state.positionRateHz,
    global_rate_hz: state.globalRateHz,
    origin_requests: state.originRequests,
    home_requests: state.homeRequests,
  }) + '\n');
});

if (opts.tcp) openTcp();
else openUdp();
