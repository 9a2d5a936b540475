// A Foxglove WebSocket client of vdr-viz, run by viz_foxglove_test: it
// connects with @foxglove/ws-protocol's FoxgloveClient over `ws`, checks the
// handshake, serverInfo and the advertised channels (every schema against the
// official JSON schemas of @foxglove/schemas), subscribes to every channel and
// records what arrives (message timestamps never go back on a channel; every
// /vdr/grasp_state is one consistent state); a second, raw connection checks that bad
// ops get an error status and that the connection stays up. It prints
// "subscribed to N channels" once subscribed, and ends when /tf has been
// quiet for --quiet-s seconds after the pipeline ran, or when the server
// closes. With ?token= in --url, a third connection without it must be
// refused (401). It writes what it received to --out (JSON), prints every failed
// check, and exits 1 if there was one.
//
//   node foxglove_client.mjs --url ws://127.0.0.1:PORT --out client.json [--quiet-s 3] [--max-s 120]

import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";
import { isDeepStrictEqual } from "node:util";
import { parseArgs } from "node:util";

const require = createRequire(import.meta.url);
let FoxgloveClient, WebSocket, officialSchemas;
try {
  ({ FoxgloveClient } = require("@foxglove/ws-protocol"));
  WebSocket = require("ws");
  officialSchemas = require("@foxglove/schemas/jsonschema");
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
  "/vdr/grasp_state": "vdr.GraspState",
  "/robot/tf": "foxglove.FrameTransforms",
  "/robot/scene": "foxglove.SceneUpdate",
  "/robot/state": "vdr.RobotState",
  "/robot/command_ack": "vdr.CommandAck",
  "/robot/predictive": "vdr.PredictiveDisplay",
};
const kRed = { r: 1, g: 0, b: 0, a: 1 };

// --- The official schemas ---------------------------------------------------
// Descriptions are documentation, not structure: everything else (titles,
// types, properties, required lists, enums, bounds, encodings) must be equal.
const structural = (v) =>
  Array.isArray(v)
    ? v.map(structural)
    : v && typeof v === "object"
      ? Object.fromEntries(
          Object.entries(v)
            .filter(([k]) => k !== "description" && k !== "$comment")
            .map(([k, x]) => [k, structural(x)]),
        )
      : v;
// Every titled sub-schema of the official schemas, by title ("foxglove.Vector3": [variants]).
const officialByTitle = new Map();
function collectOfficial(schema) {
  if (Array.isArray(schema)) return schema.forEach(collectOfficial);
  if (!schema || typeof schema !== "object") return;
  if (typeof schema.title === "string" && schema.title.startsWith("foxglove.")) {
    const variants = officialByTitle.get(schema.title) ?? [];
    const s = structural(schema);
    if (!variants.some((v) => isDeepStrictEqual(v, s))) variants.push(s);
    officialByTitle.set(schema.title, variants);
  }
  for (const value of Object.values(schema)) collectOfficial(value);
}
collectOfficial(Object.values(officialSchemas));

// The first difference between two schemas, as a path, or null.
function firstDifference(a, b, path = "") {
  if (isDeepStrictEqual(a, b)) return null;
  if (a && b && typeof a === "object" && typeof b === "object" && !Array.isArray(a) && !Array.isArray(b)) {
    for (const k of new Set([...Object.keys(a), ...Object.keys(b)])) {
      if (!(k in a)) return `${path}.${k}: missing (official: ${JSON.stringify(b[k]).slice(0, 120)})`;
      if (!(k in b)) return `${path}.${k}: not in the official schema`;
      const d = firstDifference(a[k], b[k], `${path}.${k}`);
      if (d) return d;
    }
  }
  return `${path}: ${JSON.stringify(a).slice(0, 120)} vs official ${JSON.stringify(b).slice(0, 120)}`;
}

// An advertised schema: a foxglove.* schemaName must be the official schema
// itself; in every schema, each sub-schema titled foxglove.* must equal the
// official one of that title. Returns how many sub-schemas were compared.
function compareWithOfficial(topic, schemaName, schema) {
  let compared = 0;
  if (schemaName.startsWith("foxglove.")) {
    const official = officialSchemas[schemaName.slice("foxglove.".length)];
    if (check(official !== undefined, `${topic}: no official schema ${schemaName}`)) {
      const d = firstDifference(structural(schema), structural(official), schemaName);
      check(d === null, `${topic}: ${schemaName} differs from @foxglove/schemas at ${d}`);
      compared += 1;
    }
  }
  const walk = (node, path) => {
    if (Array.isArray(node)) return node.forEach((n, i) => walk(n, `${path}[${i}]`));
    if (!node || typeof node !== "object") return;
    if (typeof node.title === "string" && node.title.startsWith("foxglove.")) {
      const variants = officialByTitle.get(node.title);
      const s = structural(node);
      if (check(variants !== undefined, `${topic}: ${path} is titled ${node.title}, which is no official schema`)) {
        check(
          variants.some((v) => isDeepStrictEqual(v, s)),
          `${topic}: ${path} (${node.title}) differs from @foxglove/schemas: ${firstDifference(s, variants[0], node.title)}`,
        );
        compared += 1;
      }
    }
    for (const [k, v] of Object.entries(node)) walk(v, `${path}.${k}`);
  };
  walk(schema, "schema");
  return compared;
}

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
  grasp_states: [],
  schemas_compared: 0,
  // Message timestamps that were earlier than the one before: on the same
  // channel (must be none), and on the connection across channels.
  backwards_on_channel: 0,
  backwards_on_connection: 0,
  max_back_on_connection_ms: 0,
};

// --- With a token in the URL: without it the upgrade is refused -----------
function checkTokenRequired() {
  const url = new URL(args.url);
  if (!url.searchParams.has("token")) return Promise.resolve();
  url.searchParams.delete("token");
  return new Promise((resolve) => {
    const ws = new WebSocket(url.toString(), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const timer = setTimeout(() => {
      check(false, "connection without the token: no answer within 10 s");
      ws.terminate();
      resolve();
    }, 10000);
    ws.on("unexpected-response", (request, response) => {
      check(response.statusCode === 401, `connection without the token: HTTP ${response.statusCode}, expected 401`);
      console.log(`connection without the token: HTTP ${response.statusCode}`);
      clearTimeout(timer);
      request.destroy();
      resolve();
    });
    ws.on("open", () => {
      check(false, "connection without the token was accepted");
      clearTimeout(timer);
      ws.close();
      resolve();
    });
    ws.on("error", () => {});
  });
}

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
    if (schema) out.schemas_compared += compareWithOfficial(c.topic, c.schemaName, schema);
  }
}

// One state of the grasp service: both halves of one glove sample, and the
// object's transform as the state says.
function onGraspState(payload) {
  const { sequence, status, object, transform } = payload;
  const where = `/vdr/grasp_state ${sequence}`;
  check(Number.isInteger(sequence), `${where}: no sequence`);
  check(object && typeof object.parent_frame === "string", `${where}: no object half`);
  check(transform?.child_frame_id === object?.object_id, `${where}: transform of ${transform?.child_frame_id}`);
  check(transform?.parent_frame_id === object?.parent_frame, `${where}: transform parent ${transform?.parent_frame_id} vs ${object?.parent_frame}`);
  const t = transform?.translation ?? {};
  const p = object?.T_parent_object?.position ?? {};
  check(t.x === p.x && t.y === p.y && t.z === p.z, `${where}: transform is not T_parent_object`);
  check(object?.attached === (object?.parent_frame !== "world"), `${where}: attached ${object?.attached} with parent ${object?.parent_frame}`);
  if (status !== null) {
    check(status.sequence === sequence, `${where}: status of sample ${status.sequence}`);
    check(status.attached === object.attached, `${where}: status attached ${status.attached}, object ${object.attached}`);
    check(status.parent_frame === object.parent_frame, `${where}: status parent ${status.parent_frame}, object ${object.parent_frame}`);
  }
  const previous = out.grasp_states.at(-1);
  // Strictly newer, but for a pair after the object alone (before any status).
  if (previous) {
    check(sequence > previous.sequence || (previous.status === null && sequence === previous.sequence),
      `${where} after ${previous.sequence}`);
  }
  out.grasp_states.push({
    sequence,
    status: status === null ? null : { segment: status.segment, attached: status.attached, parent_frame: status.parent_frame },
    object: { parent_frame: object.parent_frame, attached: object.attached },
    transform,
  });
}

function onTf(timestamp, payload) {
  check(Array.isArray(payload.transforms), "/tf without transforms");
  const stamps = new Set();
  for (const t of payload.transforms) {
    check(typeof t.parent_frame_id === "string" && typeof t.child_frame_id === "string", "/tf: frame ids");
    check(t.translation && t.rotation && t.timestamp, `/tf: fields of ${t.child_frame_id}`);
    stamps.add(stampNs(t.timestamp));
  }
  // The message time is the reception time: never before the data's own time
  // (the glove sample's source stamp, on the same clock).
  for (const stamp of stamps) check(stamp <= timestamp, `/tf message stamp ${timestamp} before a transform's stamp ${stamp}`);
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
  await checkTokenRequired();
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
    // The spec: supportedEncodings only with the clientPublish or services capability.
    const publishing = ["clientPublish", "services"].some((c) => info.capabilities?.includes(c));
    check(Array.isArray(info.capabilities), "serverInfo: capabilities is not an array");
    check(publishing || !("supportedEncodings" in info),
      `serverInfo: supportedEncodings ${JSON.stringify(info.supportedEncodings)} without clientPublish or services`);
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
  const lastStamp = new Map(); // topic -> BigInt ns
  let lastOnConnection = -1n;
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const topic = topicBySubscription.get(subscriptionId);
    if (!check(topic !== undefined, `frame for unknown subscription ${subscriptionId}`)) return;
    out.counts[topic] = (out.counts[topic] ?? 0) + 1;
    const before = lastStamp.get(topic);
    if (before !== undefined && timestamp < before) {
      out.backwards_on_channel += 1;
      check(false, `${topic}: message timestamp ${timestamp} after ${before} (${Number(before - timestamp) / 1e6} ms back)`);
    }
    lastStamp.set(topic, timestamp);
    if (timestamp < lastOnConnection) {
      out.backwards_on_connection += 1;
      out.max_back_on_connection_ms = Math.max(out.max_back_on_connection_ms, Number(lastOnConnection - timestamp) / 1e6);
    } else {
      lastOnConnection = timestamp;
    }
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
    } else if (topic === "/vdr/grasp_state") {
      onGraspState(payload);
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
  // The robot's channels carry frames only when a vdr-robot runs; this pipeline has none.
  for (const topic of Object.keys(kExpectedChannels).filter((t) => !t.startsWith("/robot/"))) {
    check((out.counts[topic] ?? 0) > 0, `nothing on ${topic}`);
  }
  check(out.last_topic_stats?.topics?.length === 9, "topic stats without the nine topics of vdr::topics::kAll");
  check(out.schemas_compared >= 2, `only ${out.schemas_compared} schemas compared with @foxglove/schemas`);
  check(out.grasp_states.some((g) => g.object.attached) && out.grasp_states.some((g) => g.status && !g.object.attached),
    "no grasp state with the object attached and none with it free");
  for (let i = 1; i < out.statuses.length; ++i) {
    check(out.statuses[i] > out.statuses[i - 1], `grasp status ${out.statuses[i]} after ${out.statuses[i - 1]}`);
  }
  out.failures = failures;
  writeFileSync(args.out, JSON.stringify(out));
  for (const f of failures) console.error(`FAILED: ${f}`);
  console.log(`frames: ${JSON.stringify(out.counts)}; red links: ${out.red_links.join(" ")}`);
  console.log(`schemas compared with @foxglove/schemas: ${out.schemas_compared}; grasp states: ${out.grasp_states.length}; ` +
    `message timestamps back on a channel: ${out.backwards_on_channel}, across channels: ${out.backwards_on_connection} ` +
    `(at most ${out.max_back_on_connection_ms} ms, latched frames at subscription)`);
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(`FAILED: ${e.stack}`);
  process.exit(1);
});
