// Reads an MCAP file written by `dsvio run --mcap` back with the public libraries, to check dsvio's
// writer against them: @mcap/core's McapIndexedReader (through the summary: Statistics, Schemas,
// Channels, Chunk Indexes; the summary's and the chunks' CRCs checked) and McapStreamReader (record
// by record, CRCs checked), @foxglove/rosmsg2-serialization's MessageReader on each channel's
// embedded ros2msg schema. The data section's CRC is recomputed here.
//
// usage: node read_mcap.mjs NPM_PREFIX FILE.mcap
// Prints one JSON document: the header, the statistics, per topic its type and count, every
// /dsvio/odometry message decoded, the last /dsvio/path's length and the first image's head.
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";

const [prefix, file] = process.argv.slice(2);
if (!prefix || !file) {
  console.error("usage: node read_mcap.mjs NPM_PREFIX FILE.mcap");
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(prefix), "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const { parse } = require("@foxglove/rosmsg");
const { crc32 } = require("@foxglove/crc");
const zstd = require("@foxglove/wasm-zstd");
await zstd.isLoaded;
const decompressHandlers = { zstd: (data, size) => zstd.decompress(data, Number(size)) };

const bytes = new Uint8Array(fs.readFileSync(file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
if (reader.dataSectionCrc !== undefined && reader.dataSectionCrc !== dataCrc) {
  throw new Error(`data section CRC ${reader.dataSectionCrc}, computed ${dataCrc}`);
}

// Record by record, every CRC checked.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const streamCounts = {};
for (let record; (record = stream.nextRecord()); ) {
  streamCounts[record.type] = (streamCounts[record.type] ?? 0) + 1;
}
if (!stream.done()) throw new Error("McapStreamReader: file not complete");

const readers = new Map();
const topics = {};
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  const text = new TextDecoder().decode(schema.data);
  readers.set(id, new MessageReader(parse(text, { ros2: true })));
  topics[channel.topic] = { type: schema.name, encoding: schema.encoding,
    message_encoding: channel.messageEncoding, metadata: Object.fromEntries(channel.metadata),
    count: 0 };
}
const odometry = [];
let pathLength = null, image = null, tfCount = 0;
for await (const m of reader.readMessages()) {
  const channel = reader.channelsById.get(m.channelId);
  const msg = readers.get(m.channelId).readMessage(m.data);
  topics[channel.topic].count += 1;
  if (channel.topic === "/dsvio/odometry") {
    const p = msg.pose.pose.position, q = msg.pose.pose.orientation;
    odometry.push({ sec: msg.header.stamp.sec, nanosec: msg.header.stamp.nanosec,
      log_time: m.logTime.toString(), frame_id: msg.header.frame_id,
      child_frame_id: msg.child_frame_id, p: [p.x, p.y, p.z], q: [q.x, q.y, q.z, q.w],
      covariance: Array.from(msg.pose.covariance),
      v: [msg.twist.twist.linear.x, msg.twist.twist.linear.y, msg.twist.twist.linear.z] });
  } else if (channel.topic === "/dsvio/path") {
    pathLength = msg.poses.length;
  } else if (channel.topic === "/tf") {
    tfCount += msg.transforms.length;
  } else if (channel.topic === "/dsvio/track_image" && image === null) {
    image = { width: msg.width, height: msg.height, encoding: msg.encoding, step: msg.step,
      bytes: msg.data.length };
  }
}
const s = reader.statistics;
console.log(JSON.stringify({
  profile: reader.header.profile, library: reader.header.library,
  statistics: { messages: Number(s.messageCount), schemas: s.schemaCount,
    channels: s.channelCount, chunks: s.chunkCount },
  chunk_indexes: reader.chunkIndexes.length, stream_records: streamCounts,
  topics, odometry, path_length: pathLength, tf_transforms: tfCount, image,
}));
