// The page's modules that need no browser, under node's test runner: the Foxglove WebSocket
// client (frame decoding, subscriptions, bad input, reconnects) against an in-memory socket,
// the frame tree of /tf (parent chains, bad transforms, cycles) and the force plot's window.
//
// usage: node --test tests/integration/viz_browser/web_modules_test.mjs
// (three.js from services/viz/web/node_modules: npm ci --prefix services/viz/web)

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

const WEB = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../services/viz/web');
if (!fs.existsSync(path.join(WEB, 'node_modules/three/build/three.module.js'))) {
  console.error(`three.js is not installed for the page: npm ci --prefix ${WEB}`);
  process.exit(1);
}
const { FoxgloveClient, SUBPROTOCOL, decodeMessageData } = await import(`${WEB}/foxglove_client.js`);
const { FrameTree } = await import(`${WEB}/frame_tree.js`);
const { ForcePlot } = await import(`${WEB}/force_plot.js`);
const { NEAR_CONTACT_M, contactState, signedDistance, sphereGap } = await import(`${WEB}/proximity.js`);
const THREE = await import(`${WEB}/node_modules/three/build/three.module.js`);

// A message data frame as the server sends it.
function dataFrame(subscriptionId, stampNs, payload) {
  const body = new TextEncoder().encode(payload);
  const bytes = new Uint8Array(13 + body.length);
  const view = new DataView(bytes.buffer);
  bytes[0] = 0x01;
  view.setUint32(1, subscriptionId, true);
  view.setBigUint64(5, stampNs, true);
  bytes.set(body, 13);
  return bytes.buffer;
}

// In-memory stand-in for the browser's WebSocket: the test plays the server.
class MemorySocket {
  static instances = [];

  constructor(url, protocols) {
    this.url = url;
    this.protocols = protocols;
    this.protocol = '';
    this.sent = [];
    this.closed = false;
    MemorySocket.instances.push(this);
  }

  send(text) {
    this.sent.push(JSON.parse(text));
  }

  close() {
    if (this.closed) return;
    this.closed = true;
    this.onclose?.({});
  }

  // Server side.
  accept() {
    this.protocol = this.protocols[0];
    this.onopen?.({});
  }

  deliver(data) {
    this.onmessage?.({ data: typeof data === 'string' ? data : data });
  }
}

function makeClient(overrides = {}) {
  MemorySocket.instances = [];
  const seen = { messages: [], statuses: [], connection: [], infos: [] };
  const dut = new FoxgloveClient({
    url: 'ws://127.0.0.1:1/',
    reconnectDelayMs: 5,
    WebSocketImpl: MemorySocket,
    onMessage: (channel, message, stampNs) => seen.messages.push({ topic: channel.topic, message, stampNs }),
    onStatus: (level, text) => seen.statuses.push({ level, text }),
    onConnectionChange: (connected) => seen.connection.push(connected),
    onServerInfo: (info) => seen.infos.push(info),
    ...overrides,
  });
  return { dut, seen };
}

const advertise = (channels) => JSON.stringify({
  op: 'advertise',
  channels: channels.map(([id, topic, encoding = 'json']) => ({ id, topic, encoding, schemaName: 'x', schema: '{}', schemaEncoding: 'jsonschema' })),
});

test('decodeMessageData splits a frame into subscription id, stamp and payload', () => {
  const frame = decodeMessageData(dataFrame(7, 1_700_000_000_123_456_789n, '{"a":1}'));
  assert.equal(frame.subscriptionId, 7);
  assert.equal(frame.timestampNs, 1_700_000_000_123_456_789n);
  assert.equal(frame.payload, '{"a":1}');
});

test('decodeMessageData names what is wrong with a bad frame', () => {
  assert.throws(() => decodeMessageData(new Uint8Array([1, 0, 0]).buffer), /3 bytes is shorter than the 13-byte/);
  const wrongOp = new Uint8Array(dataFrame(1, 0n, '{}'));
  wrongOp[0] = 0x02;
  assert.throws(() => decodeMessageData(wrongOp.buffer), /opcode 0x02, expected 0x01/);
  const badUtf8 = new Uint8Array(14);
  badUtf8[0] = 1;
  badUtf8[13] = 0xff;
  assert.throws(() => decodeMessageData(badUtf8.buffer), TypeError);
});

test('the client asks for the subprotocol and subscribes to every JSON channel advertised', () => {
  const { dut, seen } = makeClient();
  dut.start();
  const socket = MemorySocket.instances[0];
  assert.deepEqual(socket.protocols, [SUBPROTOCOL]);
  socket.accept();
  assert.equal(dut.connected, true);
  socket.deliver(JSON.stringify({ op: 'serverInfo', name: 'vdr-viz', sessionId: 's1' }));
  socket.deliver(advertise([[1, '/tf'], [2, '/scene'], [3, '/raw', 'cdr']]));
  assert.equal(seen.infos[0].sessionId, 's1');
  assert.equal(socket.sent.length, 1);
  const { op, subscriptions } = socket.sent[0];
  assert.equal(op, 'subscribe');
  assert.deepEqual(subscriptions.map((s) => s.channelId), [1, 2]);
  assert.notEqual(subscriptions[0].id, subscriptions[1].id);
  assert.ok(seen.statuses.some((s) => s.level === 1 && s.text.includes('/raw')), 'the unsupported encoding is reported');
  // A channel advertised again keeps its one subscription.
  socket.deliver(advertise([[1, '/tf']]));
  assert.equal(socket.sent.length, 1);
  dut.stop();
});

test('message data reaches onMessage parsed, with its stamp; bad frames are reported, not thrown', () => {
  const { dut, seen } = makeClient();
  dut.start();
  const socket = MemorySocket.instances[0];
  socket.accept();
  socket.deliver(advertise([[4, '/vdr/grasp_status']]));
  const subscription = socket.sent[0].subscriptions[0].id;
  socket.deliver(dataFrame(subscription, 42n, '{"segment":"grasp","attached":true}'));
  assert.deepEqual(seen.messages, [{ topic: '/vdr/grasp_status', message: { segment: 'grasp', attached: true }, stampNs: 42n }]);
  assert.equal(dut.framesReceived, 1);

  socket.deliver(dataFrame(subscription, 43n, '{"segment":'));
  socket.deliver(new Uint8Array([9]).buffer);
  socket.deliver('not json');
  socket.deliver(JSON.stringify({ op: 'status', level: 2, message: 'unknown op "x"' }));
  socket.deliver(dataFrame(subscription + 100, 44n, '{}')); // no such subscription: dropped quietly
  assert.equal(seen.messages.length, 1);
  assert.equal(dut.framesReceived, 1);
  const texts = seen.statuses.map((s) => s.text);
  assert.ok(texts.some((t) => t.startsWith('/vdr/grasp_status: payload is not JSON')), texts.join('\n'));
  assert.ok(texts.some((t) => t.includes('shorter than the 13-byte')), texts.join('\n'));
  assert.ok(texts.some((t) => t.startsWith('text frame is not JSON')), texts.join('\n'));
  assert.ok(texts.includes('unknown op "x"'), texts.join('\n'));
  dut.stop();
});

test('unadvertise drops the channel; frames for it are ignored', () => {
  const { dut, seen } = makeClient();
  dut.start();
  const socket = MemorySocket.instances[0];
  socket.accept();
  socket.deliver(advertise([[1, '/tf'], [2, '/scene']]));
  const [tf] = socket.sent[0].subscriptions;
  socket.deliver(JSON.stringify({ op: 'unadvertise', channelIds: [1] }));
  assert.deepEqual([...dut.channels.values()].map((c) => c.topic), ['/scene']);
  socket.deliver(dataFrame(tf.id, 1n, '{}'));
  assert.equal(seen.messages.length, 0);
  dut.stop();
});

test('a lost connection shows disconnected and is tried again until the server is back', async () => {
  const { dut, seen } = makeClient();
  dut.start();
  const first = MemorySocket.instances[0];
  first.accept();
  first.deliver(advertise([[1, '/tf']]));
  first.close(); // the server went away
  assert.equal(dut.connected, false);
  assert.deepEqual(seen.connection, [true, false]);
  assert.equal(dut.channels.size, 0);
  // A refused attempt (closed without opening) is followed by another.
  await new Promise((resolve) => setTimeout(resolve, 30));
  assert.ok(MemorySocket.instances.length >= 2, 'reconnected');
  MemorySocket.instances[1].close();
  await new Promise((resolve) => setTimeout(resolve, 30));
  const latest = MemorySocket.instances.at(-1);
  assert.ok(MemorySocket.instances.length >= 3, 'tried again after a refused attempt');
  latest.accept();
  latest.deliver(advertise([[1, '/tf']]));
  assert.equal(dut.connected, true);
  assert.equal(latest.sent[0].op, 'subscribe', 'subscribes again on the new connection');
  dut.stop();
  const count = MemorySocket.instances.length;
  await new Promise((resolve) => setTimeout(resolve, 30));
  assert.equal(MemorySocket.instances.length, count, 'no attempt after stop()');
});

const identity = { x: 0, y: 0, z: 0, w: 1 };
const tf = (parent, child, translation, rotation = identity) => ({ parent_frame_id: parent, child_frame_id: child, translation, rotation });

test('the frame tree composes parent chains: an object on the palm follows the palm', () => {
  const dut = new FrameTree('world');
  // T_world_palm: 0.1 m along x, turned 90 deg about z; T_palm_cylinder: 0.02 m along the palm's x.
  const s = Math.SQRT1_2;
  assert.equal(dut.update([tf('world', 'palm', { x: 0.1, y: 0, z: 0 }, { x: 0, y: 0, z: s, w: s }),
    tf('palm', 'cylinder', { x: 0.02, y: 0, z: 0 })]), 0);
  const m = new THREE.Matrix4();
  assert.equal(dut.worldMatrix('cylinder', m), true);
  const p = new THREE.Vector3().setFromMatrixPosition(m);
  assert.ok(p.distanceTo(new THREE.Vector3(0.1, 0.02, 0)) < 1e-12, `cylinder at ${p.toArray()}`);
  // The palm moves; the cylinder's own transform is not sent again.
  dut.update([tf('world', 'palm', { x: 0.2, y: 0, z: 0.05 }, { x: 0, y: 0, z: s, w: s })]);
  dut.worldMatrix('cylinder', m);
  p.setFromMatrixPosition(m);
  assert.ok(p.distanceTo(new THREE.Vector3(0.2, 0.02, 0.05)) < 1e-12, `cylinder at ${p.toArray()}`);
  // Released: back on the world.
  dut.update([tf('world', 'cylinder', { x: 0.1, y: 0, z: 0.06 })]);
  assert.equal(dut.parentOf('cylinder'), 'world');
  dut.worldMatrix('cylinder', m);
  assert.ok(new THREE.Vector3().setFromMatrixPosition(m).distanceTo(new THREE.Vector3(0.1, 0, 0.06)) < 1e-12);
});

test('the frame tree places nothing it cannot reach from the root, and skips bad transforms', () => {
  const dut = new FrameTree('world');
  const m = new THREE.Matrix4();
  dut.update([tf('palm', 'index_tip', { x: 0, y: 0, z: 0.1 })]);
  assert.equal(dut.worldMatrix('index_tip', m), false, 'the palm is not known yet');
  assert.equal(dut.worldMatrix('nowhere', m), false);
  dut.update([tf('a', 'b', { x: 0, y: 0, z: 0 }), tf('b', 'a', { x: 0, y: 0, z: 0 })]);
  assert.equal(dut.worldMatrix('a', m), false, 'a cycle');
  const rejected = dut.update([
    tf('world', 'nan', { x: NaN, y: 0, z: 0 }),
    tf('world', 'zero_rotation', { x: 0, y: 0, z: 0 }, { x: 0, y: 0, z: 0, w: 0 }),
    tf('', 'no_parent', { x: 0, y: 0, z: 0 }),
    tf('self', 'self', { x: 0, y: 0, z: 0 }),
    { child_frame_id: 'missing_parent' },
    null,
  ]);
  assert.equal(rejected, 6);
  for (const frame of ['nan', 'zero_rotation', 'no_parent', 'self', 'missing_parent']) assert.equal(dut.has(frame), false, frame);
  assert.equal(dut.worldMatrix('world', m), true);
  assert.ok(m.equals(new THREE.Matrix4()));
});

test('the force plot keeps the last 10 s of source time per link, and restarts when time goes back', () => {
  const dut = new ForcePlot(null, { windowS: 10 });
  const force = (link, n) => ({ link, object: 'cylinder', total_force_n: n });
  dut.add(100.0, [force('thumb_tip', 5)]);
  dut.add(105.0, [force('thumb_tip', 6), force('index_tip', 4)]);
  dut.add(112.0, [force('index_tip', 3), { link: 'bad', total_force_n: NaN }]);
  // thumb_tip is still in the window (105 s > 102 s) but not in contact now: 0 N.
  assert.deepEqual([...dut.current()], [['thumb_tip', 0], ['index_tip', 3]]);
  dut.add(116.0, [force('index_tip', 2)]);
  // 105 s is the last sample at or before 106 s, kept as the line's start; 100 s is gone.
  assert.deepEqual(dut.samples_.map((s) => s.tS), [105.0, 112.0, 116.0]);
  dut.add(1.0, [force('middle_tip', 1)]);
  assert.deepEqual([...dut.current()], [['middle_tip', 1]]);
  assert.notEqual(dut.colorOf('thumb_tip'), dut.colorOf('index_tip'));
  assert.equal(dut.colorOf('thumb_tip'), dut.colorOf('thumb_tip'));
});

test('near contact: signed distances to cubes, spheres and cylinders, and the state a link is drawn in', () => {
  const close = (a, b) => assert.ok(Math.abs(a - b) < 1e-12, `${a} vs ${b}`);
  // A cylinder of diameter 60 mm and length 120 mm along z.
  const cylinder = { x: 0.06, y: 0.06, z: 0.12 };
  close(signedDistance('cylinder', cylinder, { x: 0.04, y: 0, z: 0 }), 0.01);   // beside it
  close(signedDistance('cylinder', cylinder, { x: 0, y: 0, z: 0.08 }), 0.02);   // above it
  close(signedDistance('cylinder', cylinder, { x: 0.033, y: 0, z: 0.064 }), 0.005); // off the rim
  close(signedDistance('cylinder', cylinder, { x: 0.02, y: 0, z: 0 }), -0.01);  // inside
  close(signedDistance('cube', { x: 0.2, y: 0.1, z: 0.02 }, { x: 0, y: 0, z: 0.03 }), 0.02);
  close(signedDistance('cube', { x: 0.2, y: 0.1, z: 0.02 }, { x: 0, y: 0, z: 0 }), -0.01);
  close(signedDistance('sphere', { x: 0.02, y: 0.02, z: 0.02 }, { x: 0, y: 0.03, z: 0 }), 0.02);
  assert.equal(signedDistance('model', cylinder, { x: 0, y: 0, z: 0 }), null);
  // A fingertip sphere of radius 8 mm, 5 mm from the cylinder's side: near, not in contact.
  const gap = sphereGap('cylinder', cylinder, { x: 0.043, y: 0, z: 0 }, 0.008);
  close(gap, 0.005);
  assert.equal(contactState(false, gap), 'near');
  assert.equal(contactState(true, gap), 'contact', 'the server\'s contact wins');
  assert.equal(contactState(false, NEAR_CONTACT_M + 1e-6), 'none');
  assert.equal(contactState(false, null), 'none');
});
