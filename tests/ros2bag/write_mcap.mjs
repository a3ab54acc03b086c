// Converts a EuRoC ASL folder (as `dsvio sim --output DIR` writes it) into a ROS 2 MCAP bag with
// the public libraries (@mcap/core writes the file, @foxglove/rosmsg2-serialization the CDR), to
// check dsvio's own readers against them.
//
// usage: node write_mcap.mjs NPM_PREFIX ASL_DIR OUT.mcap [zstd|lz4|none] [raw|png] [imu|split]
//   NPM_PREFIX: where `npm install --prefix` put the packages; zstd (default) compresses the
//   chunks with @foxglove/wasm-zstd; raw (default) writes sensor_msgs/msg/Image mono8 (the PNGs
//   decoded here), png writes sensor_msgs/msg/CompressedImage holding the PNG files' bytes.
// Topics /cam0/image_raw, /cam1/image_raw, /imu0; header stamps and log times are the ASL stamps.
// split: the IMU as a RealSense camera publishes it, on two topics: /camera/gyro/sample (every
// ASL row, angular_velocity only) and /camera/accel/sample (every second row, linear_acceleration
// only), instead of /imu0.
import fs from "node:fs";
import path from "node:path";
import zlib from "node:zlib";
import { createRequire } from "node:module";

const [prefix, asl, out, compression = "zstd", images = "raw", imuMode = "imu"] =
  process.argv.slice(2);
if (!prefix || !asl || !out) {
  console.error("usage: node write_mcap.mjs NPM_PREFIX ASL_DIR OUT.mcap [zstd|lz4|none] [raw|png]");
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(prefix), "package.json"));
const { McapWriter } = require("@mcap/core");
const { MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { parse } = require("@foxglove/rosmsg");

const header = `
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec`;
const vector3 = `
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z`;
const definitions = {
  "sensor_msgs/msg/Image": `std_msgs/Header header
uint32 height
uint32 width
string encoding
uint8 is_bigendian
uint32 step
uint8[] data${header}`,
  "sensor_msgs/msg/CompressedImage": `std_msgs/Header header
string format
uint8[] data${header}`,
  "sensor_msgs/msg/Imu": `std_msgs/Header header
geometry_msgs/Quaternion orientation
float64[9] orientation_covariance
geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance
geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance${header}
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w${vector3}`,
};

// An 8-bit grayscale PNG (as dsvio writes them) to its pixels: inflate and unfilter the rows.
function decodeGrayPng(bytes, file) {
  let pos = 8;
  let width = 0, height = 0;
  const idat = [];
  while (pos < bytes.length) {
    const length = bytes.readUInt32BE(pos);
    const type = bytes.toString("latin1", pos + 4, pos + 8);
    const data = bytes.subarray(pos + 8, pos + 8 + length);
    if (type === "IHDR") {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[9] !== 0) throw new Error(`${file}: not 8-bit grayscale`);
    } else if (type === "IDAT") {
      idat.push(data);
    }
    pos += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const pixels = Buffer.alloc(width * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (width + 1)];
    const src = raw.subarray(y * (width + 1) + 1, (y + 1) * (width + 1));
    for (let x = 0; x < width; ++x) {
      const a = x > 0 ? pixels[y * width + x - 1] : 0;
      const b = y > 0 ? pixels[(y - 1) * width + x] : 0;
      const c = x > 0 && y > 0 ? pixels[(y - 1) * width + x - 1] : 0;
      let predictor = 0;
      if (filter === 1) predictor = a;
      else if (filter === 2) predictor = b;
      else if (filter === 3) predictor = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      pixels[y * width + x] = (src[x] + predictor) & 0xff;
    }
  }
  return { width, height, pixels };
}

function stamp(ns) {
  return { sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) };
}

function csvRows(file) {
  return fs.readFileSync(file, "utf8").split("\n")
    .filter((line) => line.trim() !== "" && !line.startsWith("#"))
    .map((line) => line.split(",").map((s) => s.trim()));
}

let compressChunk;
if (compression === "zstd") {
  const zstd = require("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  compressChunk = (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) });
} else if (compression === "lz4") {
  const lz4 = require("lz4js");
  compressChunk = (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4.compress(data)) });
}

const fd = fs.openSync(out, "w");
let position = 0n;
const writable = {
  position: () => position,
  write: async (data) => {
    fs.writeSync(fd, data);
    position += BigInt(data.byteLength);
  },
};
const writer = new McapWriter({ writable, useChunks: true, chunkSize: 1 << 20, compressChunk });
await writer.start({ profile: "ros2", library: "dsvio tests/ros2bag/write_mcap.mjs" });

const channels = {};
async function channel(topic, type) {
  const schemaId = await writer.registerSchema({
    name: type, encoding: "ros2msg", data: new TextEncoder().encode(definitions[type]),
  });
  const id = await writer.registerChannel({
    topic, schemaId, messageEncoding: "cdr", metadata: new Map(),
  });
  channels[topic] = { id, writer: new MessageWriter(parse(definitions[type], { ros2: true })), sequence: 0 };
}
const imageType = images === "png" ? "sensor_msgs/msg/CompressedImage" : "sensor_msgs/msg/Image";
await channel("/cam0/image_raw", imageType);
await channel("/cam1/image_raw", imageType);
if (imuMode === "split") {
  await channel("/camera/gyro/sample", "sensor_msgs/msg/Imu");
  await channel("/camera/accel/sample", "sensor_msgs/msg/Imu");
} else {
  await channel("/imu0", "sensor_msgs/msg/Imu");
}

// Every message, in stamp order (IMU before an image of the same stamp).
const events = [];
function imuMessage(s, frame, w, a) {
  return {
    header: { stamp: s, frame_id: frame },
    orientation: { x: 0, y: 0, z: 0, w: 1 },
    orientation_covariance: [-1, 0, 0, 0, 0, 0, 0, 0, 0],
    angular_velocity: { x: w[0], y: w[1], z: w[2] },
    angular_velocity_covariance: new Array(9).fill(0),
    linear_acceleration: { x: a[0], y: a[1], z: a[2] },
    linear_acceleration_covariance: new Array(9).fill(0),
  };
}
const zero = [0, 0, 0];
csvRows(path.join(asl, "mav0", "imu0", "data.csv")).forEach((row, k) => {
  const v = row.slice(1, 7).map(Number);
  const ns = BigInt(row[0]);
  if (imuMode !== "split") {
    events.push({ ns, order: 0, topic: "/imu0",
      message: (s) => imuMessage(s, "imu0", v.slice(0, 3), v.slice(3, 6)) });
    return;
  }
  events.push({ ns, order: 0, topic: "/camera/gyro/sample",
    message: (s) => imuMessage(s, "camera_gyro_optical_frame", v.slice(0, 3), zero) });
  if (k % 2 === 0) {
    events.push({ ns, order: 0, topic: "/camera/accel/sample",
      message: (s) => imuMessage(s, "camera_accel_optical_frame", zero, v.slice(3, 6)) });
  }
});
for (const cam of ["cam0", "cam1"]) {
  for (const row of csvRows(path.join(asl, "mav0", cam, "data.csv"))) {
    const file = path.join(asl, "mav0", cam, "data", row[1]);
    events.push({ ns: BigInt(row[0]), order: cam === "cam0" ? 1 : 2, topic: `/${cam}/image_raw`,
      message: (s) => {
        const bytes = fs.readFileSync(file);
        if (images === "png") return { header: { stamp: s, frame_id: cam }, format: "png", data: bytes };
        const img = decodeGrayPng(bytes, file);
        return { header: { stamp: s, frame_id: cam }, height: img.height, width: img.width,
          encoding: "mono8", is_bigendian: 0, step: img.width, data: img.pixels };
      } });
  }
}
events.sort((a, b) => (a.ns < b.ns ? -1 : a.ns > b.ns ? 1 : a.order - b.order));
for (const e of events) {
  const c = channels[e.topic];
  await writer.addMessage({
    channelId: c.id, sequence: c.sequence++, logTime: e.ns, publishTime: e.ns,
    data: c.writer.writeMessage(e.message(stamp(e.ns))),
  });
}
await writer.end();
fs.closeSync(fd);
console.log(`${out}: ${events.length} messages`);
