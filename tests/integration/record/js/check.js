// node check.js FILE EXPECTED.json: reads FILE with @mcap/core (indexed reader, CRCs
// validated, and the stream reader over every record) and checks every message against
// EXPECTED.json: [{"topic","schema","sequence","log_time","publish_time","data" (hex)}].
// Prints "mcap-check OK <n> messages" and exits 0, else prints what differs and exits 1.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("@foxglove/wasm-lz4");

async function main() {
  const [file, expectedFile] = process.argv.slice(2);
  const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
  await zstd.isLoaded;
  await lz4.isLoaded;
  const decompressHandlers = {
    zstd: (buf, size) => zstd.decompress(buf, Number(size)),
    lz4: (buf, size) => lz4(buf, Number(size)),
  };
  const bytes = fs.readFileSync(file);
  const errors = [];

  // 1. The indexed reader: magic, footer, summary, chunk indexes, message indexes.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const got = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(ch.schemaId);
    got.push({ topic: ch.topic, schema: schema.name, encoding: schema.encoding, message_encoding: ch.messageEncoding,
               sequence: m.sequence, log_time: m.logTime.toString(), publish_time: m.publishTime.toString(),
               data: Buffer.from(m.data).toString("hex") });
  }
  if (reader.statistics && Number(reader.statistics.messageCount) !== expected.length) {
    errors.push(`statistics.messageCount ${reader.statistics.messageCount}, expected ${expected.length}`);
  }
  if (got.length !== expected.length) {
    errors.push(`indexed reader: ${got.length} messages, expected ${expected.length}`);
  }
  for (let i = 0; i < Math.min(got.length, expected.length); i++) {
    const g = got[i], e = expected[i];
    for (const k of ["topic", "schema", "sequence", "log_time", "publish_time", "data"]) {
      if (String(g[k]) !== String(e[k])) {
        errors.push(`message ${i}: ${k} is ${String(g[k]).slice(0, 80)}, expected ${String(e[k]).slice(0, 80)}`);
      }
    }
    if (g.encoding !== "omgidl" || g.message_encoding !== "cdr") {
      errors.push(`message ${i}: encodings ${g.encoding}/${g.message_encoding}`);
    }
    if (errors.length > 20) break;
  }

  // 2. The stream reader: every record in file order, chunk CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0, footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") streamed++;
    if (r.type === "Footer") footer = true;
  }
  if (!stream.done()) errors.push("stream reader: not done at the end of the file");
  if (!footer) errors.push("stream reader: no footer");
  if (streamed !== expected.length) errors.push(`stream reader: ${streamed} messages, expected ${expected.length}`);

  if (errors.length > 0) {
    for (const e of errors) console.log("mcap-check: " + e);
    process.exit(1);
  }
  console.log(`mcap-check OK ${got.length} messages`);
}

main().catch((e) => {
  console.log("mcap-check: " + (e && e.message ? e.message : String(e)));
  process.exit(1);
});
