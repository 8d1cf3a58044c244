// The other side of tests/mavlink/mavlink_peer_test: node-mavlink (installed
// by setup.sh into PEER_DIR/node_modules) decoding our frames and encoding
// frames for us. One request per stdin line, one answer per stdout line.
//
//   node peer.js PEER_DIR decode [IDS]   stdin: a byte stream as hex per line;
//     IDS (e.g. 0,1,32) limits the message ids the splitter knows (checks the
//     CRC of) to those, as a codec that knows only them; default: all
//     stdout: {"messages":[{msgid,name,version,seq,sysid,compid,payload_length,
//              incompat,signed,fields:{xml_name:value}}],"valid":n,"invalid":n,"unknown":n}
//   node peer.js PEER_DIR encode   stdin: {"msgid","version":1|2,"seq","sysid","compid",
//              "fields":{xml_name:value}}  stdout: the frame as hex
//
// Field names are the XML's (node-mavlink's `source`); 64-bit integers are
// decimal strings (JSON numbers cannot hold them), char arrays strings,
// floats JSON numbers (a float widened to double prints exactly).
'use strict';
const path = require('path');
const readline = require('readline');

const [peerDir, mode, ids] = process.argv.slice(2);
if (!peerDir || (mode !== 'decode' && mode !== 'encode')) {
  process.stderr.write('usage: node peer.js PEER_DIR decode|encode\n');
  process.exit(2);
}
const mavlink = require(path.resolve(peerDir, 'node_modules', 'node-mavlink'));
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2 } =
  mavlink;
const REGISTRY = {
  ...mavlink.minimal.REGISTRY,
  ...(mavlink.standard ? mavlink.standard.REGISTRY : {}),
  ...mavlink.common.REGISTRY,
};

const { MSG_ID_MAGIC_NUMBER } = require(
  path.resolve(peerDir, 'node_modules', 'mavlink-mappings', 'dist', 'lib', 'magic-numbers'));
const magicNumbers = ids
  ? Object.fromEntries(ids.split(',').map((id) => [id, MSG_ID_MAGIC_NUMBER[id]]))
  : MSG_ID_MAGIC_NUMBER;

const is64 = (type) => type.startsWith('uint64_t') || type.startsWith('int64_t');

function toJson(data, clazz) {
  const fields = {};
  for (const f of clazz.FIELDS) {
    const v = data[f.name];
    if (is64(f.type)) fields[f.source] = Array.isArray(v) ? v.map(String) : String(v);
    else fields[f.source] = v;
  }
  return fields;
}

function decode(bytes) {
  return new Promise((resolve, reject) => {
    const splitter = new MavLinkPacketSplitter({}, { magicNumbers });
    const parser = splitter.pipe(new MavLinkPacketParser());
    const messages = [];
    parser.on('data', (packet) => {
      const h = packet.header;
      const clazz = REGISTRY[h.msgid];
      const data = packet.protocol.data(packet.payload, clazz);
      messages.push({
        msgid: h.msgid,
        name: clazz.MSG_NAME,
        version: packet.protocol instanceof MavLinkProtocolV1 ? 1 : 2,
        seq: h.seq,
        sysid: h.sysid,
        compid: h.compid,
        payload_length: h.payloadLength,
        incompat: h.incompatibilityFlags || 0,
        signed: !!packet.signature,
        fields: toJson(data, clazz),
      });
    });
    parser.on('error', reject);
    parser.on('end', () =>
      resolve({
        messages,
        valid: splitter.validPackages,
        invalid: splitter.invalidPackages,
        unknown: splitter.unknownPackagesCount,
      }));
    splitter.end(bytes);
  });
}

function encode(request) {
  const clazz = REGISTRY[request.msgid];
  if (!clazz) throw new Error(`unknown msgid ${request.msgid}`);
  const msg = new clazz();
  for (const f of clazz.FIELDS) {
    let v = request.fields[f.source];
    if (v === undefined) throw new Error(`${clazz.MSG_NAME}: field ${f.source} missing`);
    if (is64(f.type)) v = Array.isArray(v) ? v.map(BigInt) : BigInt(v);
    msg[f.name] = v;
  }
  const Protocol = request.version === 1 ? MavLinkProtocolV1 : MavLinkProtocolV2;
  return new Protocol(request.sysid, request.compid).serialize(msg, request.seq).toString('hex');
}

async function main() {
  const lines = readline.createInterface({ input: process.stdin, crlfDelay: Infinity });
  for await (const line of lines) {
    if (mode === 'decode') {
      const answer = await decode(Buffer.from(line.trim(), 'hex'));
      process.stdout.write(JSON.stringify(answer) + '\n');
    } else {
      process.stdout.write(encode(JSON.parse(line)) + '\n');
    }
  }
}
main().catch((error) => {
  process.stderr.write(`peer.js: ${error.stack || error}\n`);
  process.exit(1);
});
