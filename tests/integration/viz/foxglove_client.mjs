// A Foxglove WebSocket client of vdr-viz, run by viz_foxglove_test: it
// connects with @foxglove/ws-protocol's FoxgloveClient over `ws`, checks the
// handshake, serverInfo and the advertised channels, subscribes to every
// channel and records what arrives; a second, raw connection checks that bad
// ops get an error status and that the connection stays up. It prints
// "subscribed to N channels" once subscribed, and ends when /tf has been
// quiet for --quiet-s seconds after the pipeline ran, or when the server
// closes. It writes what it received to --out (JSON), prints every failed
// check, and exits 1 if there was one.
//
//   node foxglove_client.mjs --url ws://127.0.0.1:PORT --out client.json [--quiet-s 3] [--max-s 120]

import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";
import { parseArgs } from "node:util";

const require = createRequire(import.meta.url);
let FoxgloveClient, WebSocket;
try {
  ({ FoxgloveClient } = require("@foxglove/ws-protocol"));
  WebSocket = require("ws");
} catch (error) {
  console.error(
    `node packages missing (${error.message}): run \`npm ci --prefix tests/integration/viz\``,
  );
  process.exit(2);
}

const { values: args } = parseArgs({
  options: {
    url: { type: "string" },
    out: { type: "string" },
    "quiet-s": { type: "string", default: "3" },
    "max-s": { type: "string", default: "120" },
  },
});
if (!args.url || !args.out) {
  console.error("usage: node foxglove_client.mjs --url ws://host:port --out file.json");
  process.exit(2);
}
const quietMs = Number(args["quiet-s"]) * 1000;
const maxMs = Number(args["max-s"]) * 1000;

const kExpectedChannels = {
  "/tf": "foxglove.FrameTransforms",
  "/scene": "foxglove.SceneUpdate",
  "/vdr/hand_state": "vdr.HandState",
  "/vdr/contact_set": "vdr.ContactSet",
  "/vdr/contact_forces": "vdr.ContactForces",
  "/vdr/grasp_status": "vdr.GraspStatus",
  "/vdr/grasp_event": "vdr.GraspEvent",
  "/vdr/object_state": "vdr.ObjectState",
  "/vdr/topic_stats": "vdr.TopicStats",
};
const kRed = { r: 1, g: 0, b: 0, a: 1 };

const failures = [];
const check = (ok, what) => {
  if (!ok) failures.push(what);
  return ok;
};
const decoder = new TextDecoder();
const stampNs = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nsec);
const isRed = (c) => c && c.r === kRed.r && c.g === kRed.g && c.b === kRed.b && c.a === kRed.a;

const out = {
  subprotocol: null,
  server_info: null,
  channels: [],
  counts: {},
  tf: [],
  scene_updates: 0,
  first_scene_entities: 0,
  red_links: [],
  event_kinds: [],
  last_topic_stats: null,
  last_grasp_status: null,
  statuses: [],
};

// --- Bad ops on a connection of their own --------------------------------
function checkBadOps() {
  return new Promise((resolve) => {
    const ws = new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    ws.binaryType = "arraybuffer";
    let step = 0;
    let sceneChannel = null;
    const timer = setTimeout(() => {
      check(false, `bad-op connection: stuck at step ${step}`);
      ws.terminate();
      resolve();
    }, 10000);
    ws.on("message", (data, isBinary) => {
      if (isBinary) {
        // Step 3: the connection still serves after two errors.
        check(step === 3, `bad-op connection: binary frame at step ${step}`);
        const view = new DataView(data);
        check(view.getUint8(0) === 1, "bad-op connection: opcode of message data is not 1");
        check(view.getUint32(1, true) === 42, "bad-op connection: subscription id is not 42");
        clearTimeout(timer);
        ws.close();
        resolve();
        return;
      }
      const m = JSON.parse(decoder.decode(new Uint8Array(data)));
      if (m.op === "advertise") {
        sceneChannel = m.channels.find((c) => c.topic === "/scene")?.id;
        step = 1;
        ws.send('{"op":"nope"}');
      } else if (m.op === "status" && step === 1) {
        check(m.level === 2 && /unknown op 'nope'/.test(m.message), `status for a bad op: ${JSON.stringify(m)}`);
        step = 2;
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 41, channelId: 999 }] }));
      } else if (m.op === "status" && step === 2) {
        check(m.level === 2 && /unknown channel 999/.test(m.message), `status for a bad channel: ${JSON.stringify(m)}`);
        step = 3;
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 42, channelId: sceneChannel }] }));
      }
    });
    ws.on("error", (e) => {
      check(false, `bad-op connection: ${e.message}`);
      clearTimeout(timer);
      resolve();
    });
  });
}

// --- The main client -------------------------------------------------------
function checkChannels(channels) {
  const topics = channels.map((c) => c.topic).sort();
  check(
    JSON.stringify(topics) === JSON.stringify(Object.keys(kExpectedChannels).sort()),
    `advertised topics ${topics.join(", ")}`,
  );
  for (const c of channels) {
    check(kExpectedChannels[c.topic] === c.schemaName, `${c.topic}: schemaName ${c.schemaName}`);
    check(c.encoding === "json", `${c.topic}: encoding ${c.encoding}`);
    check(c.schemaEncoding === "jsonschema", `${c.topic}: schemaEncoding ${c.schemaEncoding}`);
    let schema = null;
    try {
      schema = JSON.parse(c.schema);
    } catch (e) {
      check(false, `${c.topic}: schema is not JSON (${e.message})`);
    }
    check(schema && schema.type === "object", `${c.topic}: schema is not an object schema`);
  }
}

function onTf(timestamp, payload) {
  check(Array.isArray(payload.transforms), "/tf without transforms");
  const stamps = new Set();
  for (const t of payload.transforms) {
    check(typeof t.parent_frame_id === "string" && typeof t.child_frame_id === "string", "/tf: frame ids");
    check(t.translation && t.rotation && t.timestamp, `/tf: fields of ${t.child_frame_id}`);
    stamps.add(stampNs(t.timestamp));
  }
  check(stamps.has(timestamp), `/tf message stamp ${timestamp} is none of its transforms' stamps`);
  out.tf.push({ timestamp: timestamp.toString(), transforms: payload.transforms });
}

function onScene(payload) {
  out.scene_updates += 1;
  check(Array.isArray(payload.entities) && payload.entities.length > 0, "/scene without entities");
  if (out.scene_updates === 1) out.first_scene_entities = payload.entities.length;
  for (const e of payload.entities) {
    check(e.frame_id === e.id && e.frame_locked === true, `/scene entity ${e.id}: frame`);
    const meta = Object.fromEntries(e.metadata.map((kv) => [kv.key, kv.value]));
    check(["hand", "object", "support"].includes(meta.kind), `/scene entity ${e.id}: kind ${meta.kind}`);
    const primitives = [...e.cubes, ...e.spheres, ...e.cylinders, ...e.models];
    check(primitives.length > 0, `/scene entity ${e.id}: no primitives`);
    const allRed = primitives.every((p) => isRed(p.color));
    if (meta.kind === "hand") {
      check(allRed === (meta.in_contact === "true"), `/scene entity ${e.id}: red ${allRed} but in_contact ${meta.in_contact}`);
      if (meta.in_contact === "true" && !out.red_links.includes(e.id)) out.red_links.push(e.id);
    }
  }
}

async function main() {
  await checkBadOps();

  const ws = new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const topicBySubscription = new Map();
  let lastTf = 0;
  let pipelineSeen = false;
  let done;
  const finished = new Promise((resolve) => (done = resolve));

  client.on("open", () => {
    out.subprotocol = ws.protocol;
    check(ws.protocol === FoxgloveClient.SUPPORTED_SUBPROTOCOL, `subprotocol '${ws.protocol}'`);
  });
  client.on("serverInfo", (info) => {
    out.server_info = info;
    check(info.name === "vdr-viz", `serverInfo name ${info.name}`);
    check(info.supportedEncodings?.includes("json"), "serverInfo: json not supported");
  });
  client.on("status", (s) => check(false, `status on the main connection: ${JSON.stringify(s)}`));
  client.on("error", (e) => check(false, `client error: ${e.message}`));
  client.on("close", () => done());
  client.on("advertise", (channels) => {
    out.channels = channels.map(({ id, topic, schemaName }) => ({ id, topic, schemaName }));
    checkChannels(channels);
    for (const c of channels) topicBySubscription.set(client.subscribe(c.id), c.topic);
    console.log(`subscribed to ${channels.length} channels`);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const topic = topicBySubscription.get(subscriptionId);
    if (!check(topic !== undefined, `frame for unknown subscription ${subscriptionId}`)) return;
    out.counts[topic] = (out.counts[topic] ?? 0) + 1;
    let payload;
    try {
      payload = JSON.parse(decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
    } catch (e) {
      check(false, `${topic}: payload is not JSON (${e.message})`);
      return;
    }
    if (topic === "/tf") {
      lastTf = Date.now();
      if (payload.transforms.length > 2) pipelineSeen = true;
      onTf(timestamp, payload);
    } else if (topic === "/scene") {
      onScene(payload);
    } else if (topic === "/vdr/grasp_event") {
      out.event_kinds.push(payload.kind);
    } else if (topic === "/vdr/topic_stats") {
      out.last_topic_stats = payload;
    } else if (topic === "/vdr/grasp_status") {
      out.last_grasp_status = payload;
      out.statuses.push(payload.sequence);
    }
  });

  const started = Date.now();
  const poll = setInterval(() => {
    const now = Date.now();
    if ((pipelineSeen && now - lastTf > quietMs) || now - started > maxMs) done();
  }, 100);
  await finished;
  clearInterval(poll);
  client.close();

  check(pipelineSeen, "no /tf with the hand arrived");
  check(out.first_scene_entities > 0, "no /scene at subscription");
  check(out.red_links.length > 0, "no hand link ever turned red");
  for (const kind of ["attached", "detached"]) {
    check(out.event_kinds.includes(kind), `no '${kind}' grasp event (${out.event_kinds.join(", ")})`);
  }
  for (const topic of Object.keys(kExpectedChannels)) {
    check((out.counts[topic] ?? 0) > 0, `nothing on ${topic}`);
  }
  check(out.last_topic_stats?.topics?.length === 7, "topic stats without the seven topics");
  for (let i = 1; i < out.statuses.length; ++i) {
    check(out.statuses[i] > out.statuses[i - 1], `grasp status ${out.statuses[i]} after ${out.statuses[i - 1]}`);
  }
  out.failures = failures;
  writeFileSync(args.out, JSON.stringify(out));
  for (const f of failures) console.error(`FAILED: ${f}`);
  console.log(`frames: ${JSON.stringify(out.counts)}; red links: ${out.red_links.join(" ")}`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(`FAILED: ${e.stack}`);
  process.exit(1);
});
