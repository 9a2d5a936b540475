// Reads an MCAP file of vdr-record with the reference readers and checks it:
//   - @mcap/core's McapStreamReader: every record in order, the CRC of each
//     chunk, and here the data section's CRC (DataEnd) and the layout
//     (Header first, MessageIndex records after each Chunk, summary groups);
//   - @mcap/core's McapIndexedReader: the summary (summary CRC, Statistics,
//     ChunkIndex, SummaryOffset) and every message through the index;
//   - @foxglove/omgidl-parser and @foxglove/omgidl-serialization: each
//     channel's schema parses and every message decodes with it; with
//     --expected, the decoded values equal the published ones.
// Prints one JSON object (counts, and the decoded values of --dump topics)
// on stdout or to --out; exits 1 with the reason on the first failure.
//
// usage: node check_recording.mjs --file F.mcap [--expected E.json] [--out R.json]
//          [--subsequence TOPIC,...] (topics whose recording may skip published values)
//          [--dump TOPIC,...] (topics whose decoded values go into the report)

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress as zstdDecompress } from "fzstd";
import { readFileSync, writeFileSync } from "node:fs";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => {
    if (a.startsWith("--")) pairs.push([a.slice(2), all[i + 1]]);
    return pairs;
  }, []),
);
if (!args.file) {
  console.error("usage: node check_recording.mjs --file F.mcap [--expected E.json] [--out R.json]");
  process.exit(2);
}

function fail(message) {
  console.error(`check_recording: ${args.file}: ${message}`);
  process.exit(1);
}
function check(condition, message) {
  if (!condition) fail(message);
}

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = zstdDecompress(buffer);
    check(BigInt(out.byteLength) === size, `zstd chunk gave ${out.byteLength} bytes, not ${size}`);
    return out;
  },
};

const bytes = new Uint8Array(readFileSync(args.file));

// ---- every record, in file order
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
stream.append(bytes);
const records = [];
for (let r; (r = stream.nextRecord()); ) records.push(r);
check(stream.done(), "the stream reader did not reach the closing magic");
const kinds = {};
for (const r of records) kinds[r.type] = (kinds[r.type] ?? 0) + 1;
check(records[0].type === "Header", `first record is ${records[0].type}, not Header`);
check(records.at(-1).type === "Footer", `last record is ${records.at(-1).type}, not Footer`);
// With includeChunks, a Chunk's messages follow it; then its MessageIndex records.
let inChunk = null;
let chunkMessages = 0;
let indexed = 0;
const closeChunk = () => {
  if (inChunk !== null) {
    check(indexed === chunkMessages, `a chunk of ${chunkMessages} messages has ${indexed} index entries`);
  }
};
for (const r of records) {
  if (r.type === "Chunk") {
    closeChunk();
    inChunk = r;
    chunkMessages = 0;
    indexed = 0;
  } else if (r.type === "Message") {
    check(inChunk !== null, "a Message outside every Chunk");
    chunkMessages++;
  } else if (r.type === "MessageIndex") {
    check(inChunk !== null, "a MessageIndex before any Chunk");
    indexed += r.records.length;
  } else if (r.type === "DataEnd") {
    closeChunk();
    inChunk = null;
  }
}
for (const needed of ["Header", "Schema", "Channel", "Chunk", "MessageIndex", "DataEnd", "Statistics", "ChunkIndex", "SummaryOffset", "Footer"]) {
  check(kinds[needed] > 0, `no ${needed} record`);
}
const streamMessages = records.filter((r) => r.type === "Message");

// ---- the summary and the index
const indexedReader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  },
  decompressHandlers,
});
const dataEnd = records.find((r) => r.type === "DataEnd");
check(dataEnd.dataSectionCrc !== 0, "DataEnd carries no CRC");
const dataCrc = crc32(bytes.subarray(0, Number(indexedReader.dataEndOffset)));
check(dataCrc === dataEnd.dataSectionCrc, `data section CRC ${dataCrc}, DataEnd says ${dataEnd.dataSectionCrc}`);
check(indexedReader.footer.summaryCrc !== 0, "the Footer carries no summary CRC");
const stats = indexedReader.statistics;
check(stats !== undefined, "no Statistics in the summary");
check(stats.messageCount === BigInt(streamMessages.length), `Statistics says ${stats.messageCount} messages, the file has ${streamMessages.length}`);
check(stats.chunkCount === indexedReader.chunkIndexes.length, "Statistics' chunk count differs from the ChunkIndex records");
check(stats.chunkCount === kinds.Chunk, "ChunkIndex records differ from the chunks in the file");
for (const op of [0x03, 0x04, 0x08, 0x0b]) {
  check(indexedReader.summaryOffsetsByOpcode.has(op), `no SummaryOffset for opcode 0x${op.toString(16)}`);
}
const viaIndex = [];
for await (const m of indexedReader.readMessages()) viaIndex.push(m);
check(viaIndex.length === streamMessages.length, `the index gives ${viaIndex.length} messages, the file has ${streamMessages.length}`);
const key = (m) => `${m.channelId}/${m.sequence}`;
const byKey = new Map(streamMessages.map((m) => [key(m), m]));
for (const m of viaIndex) {
  const s = byKey.get(key(m));
  check(s !== undefined, `message ${key(m)} of the index is not in the file`);
  check(s.logTime === m.logTime && s.publishTime === m.publishTime && Buffer.compare(s.data, m.data) === 0,
    `message ${key(m)} differs between the index and the file`);
}
for (const [id, count] of stats.channelMessageCounts) {
  const n = streamMessages.filter((m) => m.channelId === id).length;
  check(BigInt(n) === count, `channel ${id}: Statistics says ${count}, the file has ${n}`);
}

// ---- decode every message with its schema
// JSON-friendly values: BigInt as text, typed arrays as arrays.
function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v !== null && typeof v === "object") {
    return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  }
  return v;
}
function diff(a, b, path) {
  if (typeof a !== typeof b) return `${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  if (Array.isArray(a)) {
    if (!Array.isArray(b) || a.length !== b.length) return `${path}: length ${a.length} vs ${b?.length}`;
    for (let i = 0; i < a.length; i++) {
      const d = diff(a[i], b[i], `${path}[${i}]`);
      if (d) return d;
    }
    return null;
  }
  if (a !== null && typeof a === "object") {
    const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
    for (const k of keys) {
      const d = diff(a[k], b[k], `${path}.${k}`);
      if (d) return d;
    }
    return null;
  }
  return a === b ? null : `${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}

const expected = args.expected ? JSON.parse(readFileSync(args.expected, "utf8")) : null;
const dump = new Set((args.dump ?? "").split(",").filter(Boolean));
const subsequence = new Set((args.subsequence ?? "").split(",").filter(Boolean));
const topics = {};
const decoded = {};
for (const [id, channel] of indexedReader.channelsById) {
  const schema = indexedReader.schemasById.get(channel.schemaId);
  check(schema !== undefined, `channel ${channel.topic} has no schema`);
  check(schema.encoding === "omgidl", `schema ${schema.name}: encoding ${schema.encoding}, not omgidl`);
  check(channel.messageEncoding === "cdr", `channel ${channel.topic}: message encoding ${channel.messageEncoding}`);
  const text = new TextDecoder().decode(schema.data);
  let reader;
  try {
    reader = new MessageReader(schema.name, parseIDL(text));
  } catch (e) {
    fail(`schema ${schema.name} of ${channel.topic} does not parse: ${e.message}`);
  }
  const messages = streamMessages.filter((m) => m.channelId === id);
  const values = [];
  let payload = 0;
  for (const m of messages) {
    try {
      values.push(plain(reader.readMessage(m.data)));
    } catch (e) {
      fail(`${channel.topic} message ${m.sequence} does not decode as ${schema.name}: ${e.message}`);
    }
    payload += m.data.byteLength;
  }
  if (expected && expected[channel.topic] !== undefined) {
    const want = expected[channel.topic];
    if (subsequence.has(channel.topic)) {
      // A keep-last-1 topic: a reader may miss updates that a newer one
      // replaced, never reorder or alter them; the newest always arrives.
      let j = 0;
      for (let i = 0; i < values.length; i++, j++) {
        while (j < want.length && diff(values[i], want[j], "") !== null) j++;
        check(j < want.length, `${channel.topic}[${i}] equals no published value after the previous one`);
      }
      check(values.length > 0 && diff(values.at(-1), want.at(-1), "") === null,
        `${channel.topic}: the last value published was not recorded`);
    } else {
      check(values.length === want.length, `${channel.topic}: ${values.length} messages decoded, ${want.length} published`);
      for (let i = 0; i < want.length; i++) {
        const d = diff(values[i], want[i], `${channel.topic}[${i}]`);
        check(d === null, `decoded value differs from the published one at ${d}`);
      }
    }
  }
  topics[channel.topic] = { type: schema.name, messages: messages.length, payload_bytes: payload,
                            metadata: Object.fromEntries(channel.metadata),
                            compared: expected?.[channel.topic] !== undefined };
  if (dump.has(channel.topic)) decoded[channel.topic] = values;
}
if (expected) {
  for (const topic of Object.keys(expected)) check(topics[topic] !== undefined, `no channel for published topic ${topic}`);
}

const report = {
  file: args.file,
  file_bytes: bytes.byteLength,
  records: kinds,
  messages: streamMessages.length,
  chunks: indexedReader.chunkIndexes.length,
  uncompressed_chunk_bytes: indexedReader.chunkIndexes.reduce((s, c) => s + Number(c.uncompressedSize), 0),
  compressed_chunk_bytes: indexedReader.chunkIndexes.reduce((s, c) => s + Number(c.compressedSize), 0),
  topics,
  decoded,
};
const text = JSON.stringify(report, null, 1);
if (args.out) writeFileSync(args.out, text);
else console.log(text);
