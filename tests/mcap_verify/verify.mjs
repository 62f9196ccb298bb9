// Independent check of a recording with readers nobody here wrote: @mcap/core (McapIndexedReader for a
// closed file, McapStreamReader for a killed one) and @foxglove/rosmsg + @foxglove/rosmsg2-serialization
// decoding every message from the schema embedded in the file; zstd and lz4 chunks are decompressed with
// @foxglove/wasm-zstd and @foxglove/wasm-lz4 (LZ4 frame format). Messages of the recorder test publisher
// (tests/integration/recorder/rec_test_pub.cpp, same formulas) are compared field by field.
//   node verify.mjs FILE --mode indexed|stream [--expect TOPIC=COUNT]... [--test-topics]
//                   [--compression none|zstd|lz4] [--rosbag2-metadata]
// --rosbag2-metadata (indexed mode) requires rosbag2's Metadata record "rosbag2": ROS_DISTRO, and a
// serialized_metadata that js-yaml parses as a metadata.yaml naming this file with the file's topics, types and
// message counts.
// Prints "verify: TOPIC COUNT" per topic, "verify: chunks COMPRESSION=N ..." (stream mode counts the Chunk
// records, indexed mode the Chunk Index records), then "verify: OK"; exit 1 on any mismatch. --compression
// requires every chunk to use that compression.
import { open } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";
import { load as loadYaml } from "js-yaml";
import { basename } from "node:path";

await zstd.isLoaded;
await lz4.isLoaded;
const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => lz4(buffer, Number(size)),
};

const args = process.argv.slice(2);
const file = args[0];
let mode = "indexed";
const expect = new Map();
let testTopics = false;
let wantCompression;
let wantRosbag2Metadata = false;
for (let i = 1; i < args.length; i++) {
  if (args[i] === "--mode") mode = args[++i];
  else if (args[i] === "--expect") {
    const [t, n] = args[++i].split("=");
    expect.set(t, Number(n));
  } else if (args[i] === "--test-topics") testTopics = true;
  else if (args[i] === "--compression") wantCompression = args[++i] === "none" ? "" : args[i];
  else if (args[i] === "--rosbag2-metadata") wantRosbag2Metadata = true;
  else throw new Error(`unknown argument ${args[i]}`);
}

const errors = [];
const fail = (msg) => {
  if (errors.length < 20) console.error(`verify: ${msg}`);
  errors.push(msg);
};

// --- what rec_test_pub published ---
const BASE = 1000n * 1000000000n;
const stampNs = (s) => BigInt(s.sec) * 1000000000n + BigInt(s.nanosec);
const indexOf = (msg, periodNs) => {
  const d = stampNs(msg.header.stamp) - BASE;
  if (d < 0n || d % periodNs !== 0n) return -1;
  return Number(d / periodNs);
};
const eq = (a, b, what) => {
  if (a !== b) fail(`${what}: ${a} != ${b}`);
};
const near = (a, b, what) => {
  if (!(Math.abs(a - b) <= 1e-12)) fail(`${what}: ${a} != ${b}`);
};
const checks = {
  "/camera/image_raw": {
    period: 1000000000n / 30n,
    check(m, i) {
      eq(m.header.frame_id, "camera", "image frame_id");
      eq(m.height, 480, "image height");
      eq(m.width, 640, "image width");
      eq(m.encoding, "bgr8", "image encoding");
      eq(m.is_bigendian, 0, "image is_bigendian");
      eq(m.step, 1920, "image step");
      eq(m.data.length, 921600, "image data size");
      const idx = m.data[0] | (m.data[1] << 8) | (m.data[2] << 16) | (m.data[3] << 24);
      eq(idx, i, "image data[0..3]");
      for (let k = 4; k < m.data.length; k += 4099) eq(m.data[k], (k * 7) & 255, `image data[${k}]`);
    },
  },
  "/robot/imu": {
    period: 1000000000n / 200n,
    check(m, i) {
      eq(m.header.frame_id, "imu", "imu frame_id");
      eq(m.orientation.x, 0, "orientation.x");
      near(m.orientation.z, Math.sin(i * 0.001), "orientation.z");
      near(m.orientation.w, Math.cos(i * 0.001), "orientation.w");
      eq(m.orientation_covariance.length, 9, "orientation_covariance size");
      eq(m.orientation_covariance[0], i, "orientation_covariance[0]");
      eq(m.angular_velocity.x, i * 0.001, "angular_velocity.x");
      eq(m.angular_velocity.y, -i * 0.002, "angular_velocity.y");
      eq(m.angular_velocity.z, 0.5, "angular_velocity.z");
      eq(m.linear_acceleration.x, 0.1, "linear_acceleration.x");
      eq(m.linear_acceleration.y, 0.2, "linear_acceleration.y");
      eq(m.linear_acceleration.z, 9.81 + i * 1e-4, "linear_acceleration.z");
    },
  },
  "/robot/joint_states": {
    period: 1000000000n / 100n,
    check(m, i) {
      eq(m.header.frame_id, "base_link", "joints frame_id");
      eq(m.name.join(","), "left_wheel,right_wheel,kicker", "joint names");
      eq(m.position[0], i * 0.01, "position[0]");
      eq(m.position[1], -i * 0.01, "position[1]");
      eq(m.position[2], i * 0.001, "position[2]");
      eq(Array.from(m.velocity).join(","), "1,-1,0.1", "velocity");
      eq(m.effort.length, 0, "effort size");
    },
  },
};

// --- decoding from the embedded schema ---
const schemas = new Map();
const channels = new Map();
const decoders = new Map();
const counts = new Map();
const nextIndex = new Map();
const decoderFor = (channelId) => {
  let d = decoders.get(channelId);
  if (d) return d;
  const channel = channels.get(channelId);
  const schema = schemas.get(channel.schemaId);
  if (!schema || schema.encoding !== "ros2msg") throw new Error(`channel ${channel.topic}: no ros2msg schema`);
  if (channel.messageEncoding !== "cdr") throw new Error(`channel ${channel.topic}: encoding ${channel.messageEncoding}`);
  if (!channel.metadata.get("offered_qos_profiles")) fail(`channel ${channel.topic}: no offered_qos_profiles`);
  const text = new TextDecoder().decode(schema.data);
  if (schema.name !== channel.schemaName && !/^[a-z0-9_]+\/msg\/[A-Za-z0-9_]+$/.test(schema.name))
    fail(`schema name ${schema.name} is not pkg/msg/Type`);
  // Parsed exactly as written: @foxglove/rosmsg matches the "MSG:" names to the field types literally.
  d = new MessageReader(parse(text, { ros2: true }));
  decoders.set(channelId, d);
  return d;
};
const onMessage = (msg) => {
  const channel = channels.get(msg.channelId);
  if (!channel) return fail(`message on unknown channel ${msg.channelId}`);
  let decoded;
  try {
    decoded = decoderFor(msg.channelId).readMessage(msg.data);
  } catch (e) {
    return fail(`${channel.topic}: cannot decode: ${e.message}`);
  }
  counts.set(channel.topic, (counts.get(channel.topic) ?? 0) + 1);
  const c = testTopics ? checks[channel.topic] : undefined;
  if (!c) return;
  const i = indexOf(decoded, c.period);
  const want = nextIndex.get(channel.topic) ?? 0;
  if (i !== want) fail(`${channel.topic}: message ${want} has stamp index ${i} (lost, duplicated or reordered)`);
  nextIndex.set(channel.topic, i + 1);
  c.check(decoded, i);
  if (msg.publishTime === 0n || msg.logTime === 0n) fail(`${channel.topic}: zero log or publish time`);
};

const chunkCounts = new Map();
const countChunk = (compression) => chunkCounts.set(compression, (chunkCounts.get(compression) ?? 0) + 1);

const handle = await open(file, "r");
const size = (await handle.stat()).size;
if (mode === "indexed") {
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await handle.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  for (const ci of reader.chunkIndexes) countChunk(ci.compression);
  eq(reader.header.profile, "ros2", "header profile");
  for (const [id, s] of reader.schemasById) schemas.set(id, s);
  for (const [id, c] of reader.channelsById) channels.set(id, c);
  let n = 0n;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    onMessage(msg);
    n++;
  }
  if (!reader.statistics) fail("no statistics record");
  else eq(reader.statistics.messageCount, n, "statistics message_count");
  if (wantRosbag2Metadata) {
    const records = [];
    for await (const m of reader.readMetadata({ name: "rosbag2" })) records.push(m);
    if (records.length !== 1) fail(`${records.length} Metadata records named rosbag2, expected 1`);
    for (const m of records) {
      if (!m.metadata.get("ROS_DISTRO")) fail("rosbag2 metadata without ROS_DISTRO");
      const yaml = m.metadata.get("serialized_metadata");
      let info;
      try {
        info = loadYaml(yaml ?? "").rosbag2_bagfile_information;
      } catch (e) {
        fail(`serialized_metadata is not YAML: ${e.message}`);
      }
      if (!info) {
        fail("serialized_metadata has no rosbag2_bagfile_information");
        continue;
      }
      eq(info.storage_identifier, "mcap", "metadata storage_identifier");
      eq(BigInt(info.message_count), n, "metadata message_count");
      eq(info.files?.[0]?.path, basename(file), "metadata files[0].path");
      eq(info.relative_file_paths?.[0], basename(file), "metadata relative_file_paths[0]");
      const byTopic = new Map();
      for (const c of channels.values()) byTopic.set(c.topic, schemas.get(c.schemaId)?.name);
      eq(info.topics_with_message_count.length, byTopic.size, "metadata topic count");
      for (const t of info.topics_with_message_count) {
        const name = t.topic_metadata.name;
        eq(t.topic_metadata.type, byTopic.get(name), `metadata type of ${name}`);
        eq(t.message_count, counts.get(name) ?? 0, `metadata message_count of ${name}`);
        if (!t.topic_metadata.offered_qos_profiles) fail(`metadata of ${name} without offered_qos_profiles`);
      }
      console.log(`verify: rosbag2 metadata ${info.topics_with_message_count.length} topics, ${info.message_count} messages`);
    }
  }
} else {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers, includeChunks: true });
  const block = new Uint8Array(8 << 20);
  let offset = 0;
  let sawHeader = false;
  while (offset < size) {
    const { bytesRead } = await handle.read(block, 0, block.length, offset);
    if (bytesRead === 0) break;
    offset += bytesRead;
    reader.append(block.slice(0, bytesRead));
    for (let r; (r = reader.nextRecord()); ) {
      if (r.type === "Header") {
        sawHeader = true;
        eq(r.profile, "ros2", "header profile");
      } else if (r.type === "Schema") schemas.set(r.id, r);
      else if (r.type === "Channel") channels.set(r.id, r);
      else if (r.type === "Message") onMessage(r);
      else if (r.type === "Chunk") countChunk(r.compression);
    }
  }
  if (!sawHeader) fail("no header");
  console.log(`verify: stream reader done=${reader.done()} unparsed_bytes=${reader.bytesRemaining()}`);
}
await handle.close();

for (const [topic, n] of [...counts].sort()) console.log(`verify: ${topic} ${n}`);
console.log(`verify: chunks ${[...chunkCounts].map(([c, n]) => `${c || "none"}=${n}`).join(" ") || "none"}`);
if (wantCompression !== undefined) {
  if (chunkCounts.size === 0) fail("no chunk in the file");
  for (const [c, n] of chunkCounts)
    if (c !== wantCompression) fail(`${n} chunks compressed with '${c}', expected '${wantCompression}'`);
}
for (const [topic, n] of expect) eq(counts.get(topic) ?? 0, n, `count of ${topic}`);
if (errors.length) {
  console.error(`verify: FAILED (${errors.length} problems)`);
  process.exit(1);
}
console.log("verify: OK");
