// Foxglove's own client (@foxglove/ws-protocol), CDR decoder (@foxglove/omgidl-*) and
// JSON schemas (@foxglove/schemas, checked with ajv) against a running pbi-foxglove.
// Prints one line per finding for the gtest side (tests/e2e/foxglove) to read; a line
// starting with FAIL fails the test.
//   node client.js URL watch SECONDS TOPIC...   every channel's schema parses; decoded
//                                               robot states and task statuses as MSG lines
//   node client.js URL scene SECONDS            the derived scene against the raw topics
//   node client.js URL publish TOKEN|- JSON     a TaskRequest from the client; STATUS lines
//   node client.js URL malformed                malformed messages, a second client served
//   node client.js URL vanish TOPIC              ADVERTISED, then UNADVERTISED when it goes
//   node client.js URL replay SECONDS           a replay: its time messages, and every
//                                               robot state with its message time
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const schemas = require("@foxglove/schemas/jsonschema");
const Ajv = require("ajv");
const WebSocket = require("ws");

const [url, mode, ...args] = process.argv.slice(2);
const say = (line) => process.stdout.write(line + "\n");
const fail = (why) => {
  say("FAIL " + why);
  process.exit(1);
};
setTimeout(() => fail("the client ran out of time (120 s)"), 120000).unref();

function connect(target = url) {
  const ws = new WebSocket(target, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const channels = new Map(); // id -> channel
  client.on("advertise", (list) => list.forEach((c) => channels.set(c.id, c)));
  client.on("unadvertise", (ids) => ids.forEach((id) => channels.delete(id)));
  client.on("error", (e) => fail("client error: " + e));
  const info = new Promise((resolve) => client.on("serverInfo", resolve));
  return { ws, client, channels, info };
}

// Resolves once every topic in `topics` is advertised (checked at each advertise message).
function advertised(conn, topics, seconds = 30) {
  return new Promise((resolve) => {
    const have = () => new Set([...conn.channels.values()].map((c) => c.topic));
    const check = () => topics.every((t) => have().has(t)) && (conn.client.off("advertise", check), resolve(), true);
    conn.client.on("advertise", check);
    setTimeout(() => fail(`not advertised within ${seconds} s: ${topics.join(",")} (have ${[...have()].join(",")})`),
      seconds * 1000).unref();
    check();
  });
}

// A decoder per channel: CDR with the omgidl schema, or JSON checked against Foxglove's schema.
const ajv = new Ajv({ strict: false, allErrors: false });
function decoder(channel) {
  if (channel.encoding === "cdr") {
    if (channel.schemaEncoding !== "omgidl") fail(`${channel.topic}: schemaEncoding ${channel.schemaEncoding}`);
    const defs = parseIDL(channel.schema);
    const reader = new MessageReader(channel.schemaName, defs);
    const byName = new Map(defs.map((d) => [d.name, d]));
    return (view) => plain(reader.readMessage(view), byName.get(channel.schemaName), byName);
  }
  if (channel.encoding === "json") {
    const name = channel.schemaName.replace(/^foxglove\./, "");
    if (!schemas[name] || schemas[name].title !== channel.schemaName) fail(`${channel.topic}: unknown schema ${channel.schemaName}`);
    const advertisedSchema = JSON.parse(channel.schema);
    if (JSON.stringify(advertisedSchema) !== JSON.stringify(schemas[name])) fail(`${channel.topic}: schema differs from @foxglove/schemas`);
    const validate = ajv.compile(schemas[name]);
    return (view) => {
      const msg = JSON.parse(Buffer.from(view.buffer, view.byteOffset, view.byteLength).toString("utf8"));
      if (!validate(msg)) fail(`${channel.topic}: not a valid ${channel.schemaName}: ${ajv.errorsText(validate.errors)}`);
      return msg;
    };
  }
  fail(`${channel.topic}: encoding ${channel.encoding}`);
}

// A decoded value as plain JSON: int64 as a decimal string, typed arrays as arrays, enums by name.
function plain(value, def, byName) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, (v) => (typeof v === "bigint" ? v.toString() : v));
  if (Array.isArray(value)) return value.map((v) => plain(v, def, byName));
  if (value === null || typeof value !== "object" || !def) return value;
  const out = {};
  for (const field of def.definitions.filter((f) => !f.isConstant)) {
    let v = value[field.name];
    if (field.enumType) {
      const e = byName.get(field.enumType);
      const name = (x) => (e.definitions.find((c) => c.value === x) || { name: x }).name;
      v = Array.isArray(v) || ArrayBuffer.isView(v) ? Array.from(v, name) : name(v);
    } else if (field.isComplex) {
      v = plain(v, byName.get(field.type), byName);
    } else {
      v = plain(v);
    }
    out[field.name] = v;
  }
  return out;
}

// Subscribes to `topics` (all advertised channels when empty); calls on(topic, decoded, receive time).
function subscribe(conn, topics, on) {
  const bySub = new Map();
  for (const c of conn.channels.values()) {
    if (topics.length && !topics.includes(c.topic)) continue;
    const decode = decoder(c);
    bySub.set(conn.client.subscribe(c.id), { topic: c.topic, decode });
  }
  conn.client.on("message", ({ subscriptionId, timestamp, data }) => {
    const s = bySub.get(subscriptionId);
    if (!s) fail("a message for unknown subscription " + subscriptionId);
    on(s.topic, s.decode(data), timestamp);
  });
}

const sleep = (s) => new Promise((r) => setTimeout(r, s * 1000));
const stamp = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nsec);

async function watch(seconds, topics) {
  const conn = connect();
  await conn.info;
  await advertised(conn, topics);
  for (const c of conn.channels.values()) {
    decoder(c); // every schema parses
    say(`CHANNEL ${c.topic} ${c.encoding} ${c.schemaName}`);
  }
  const counts = {};
  subscribe(conn, [], (topic, msg) => {
    counts[topic] = (counts[topic] || 0) + 1;
    if (topic === "pbi/robot/state" || topic === "pbi/task/status") say(`MSG ${topic} ${JSON.stringify(msg)}`);
  });
  await sleep(seconds);
  for (const [t, n] of Object.entries(counts)) say(`COUNT ${t} ${n}`);
  say("DONE");
  process.exit(0);
}

async function scene(seconds) {
  const conn = connect();
  await conn.info;
  const topics = ["pbi/robot/state", "pbi/robot/map", "/pbi/scene", "/pbi/tf", "/pbi/map"];
  await advertised(conn, topics);
  const states = new Map(), maps = new Map(), scenes = [], tfs = [], grids = [];
  subscribe(conn, topics, (topic, msg) => {
    if (topic === "pbi/robot/state") states.set(msg.stamp, msg);
    else if (topic === "pbi/robot/map") maps.set(msg.stamp, msg);
    else if (topic === "/pbi/scene") scenes.push(...msg.entities.filter((e) => e.id === "robot/cye"));
    else if (topic === "/pbi/tf") tfs.push(...msg.transforms);
    else grids.push(msg);
  });
  await sleep(seconds);
  const near = (a, b, what) => {
    if (Math.abs(a - b) > 1e-6) fail(`${what}: ${a} against ${b}`);
  };
  const theta = (q) => 2 * Math.atan2(q.z, q.w);
  const angle = (a, b, what) => near(Math.atan2(Math.sin(a - b), Math.cos(a - b)), 0, what);
  let sceneMatch = 0, tfMatch = 0, gridMatch = 0;
  for (const e of scenes) {
    const s = states.get(stamp(e.timestamp).toString());
    if (!s) continue;
    const c = e.cylinders[0], a = e.arrows[0];
    near(c.pose.position.x, s.pose.x, "scene x"), near(c.pose.position.y, s.pose.y, "scene y");
    angle(theta(a.pose.orientation), s.pose.theta, "scene heading");
    sceneMatch++;
  }
  for (const t of tfs) {
    const s = states.get(stamp(t.timestamp).toString());
    if (!s) continue;
    if (t.parent_frame_id !== "world" || t.child_frame_id !== s.robot_id) fail("tf frames " + JSON.stringify(t));
    near(t.translation.x, s.pose.x, "tf x"), near(t.translation.y, s.pose.y, "tf y");
    angle(theta(t.rotation), s.pose.theta, "tf heading");
    tfMatch++;
  }
  for (const g of grids) {
    const m = maps.get(stamp(g.timestamp).toString());
    if (!m) continue;
    if (g.column_count !== m.width) fail(`grid columns ${g.column_count} against width ${m.width}`);
    near(g.cell_size.x, m.resolution, "grid cell"), near(g.pose.position.x, m.origin.x, "grid origin x");
    near(g.pose.position.y, m.origin.y, "grid origin y");
    const bytes = Buffer.from(g.data, "base64");
    if (bytes.length !== m.occupancy.length * 4) fail(`grid of ${bytes.length} bytes for ${m.occupancy.length} cells`);
    for (let i = 0; i < m.occupancy.length; i++) {
      if (bytes.readFloatLE(i * 4) !== Math.fround(m.occupancy[i])) fail(`grid cell ${i}: ${bytes.readFloatLE(i * 4)} against ${m.occupancy[i]}`);
    }
    gridMatch++;
  }
  say(`SCENE_MATCH ${sceneMatch}`);
  say(`TF_MATCH ${tfMatch}`);
  say(`GRID_MATCH ${gridMatch}`);
  say("DONE");
  process.exit(0);
}

// Resolves with the status messages the server sent until it answered a subscription to
// a channel nobody advertised: the server handles a client's messages in order, so by
// then it has handled every earlier one.
function statuses_until_processed(conn) {
  return new Promise((resolve) => {
    const seen = [];
    conn.client.on("status", (s) => {
      if (s.message.includes("no channel 4000000000")) resolve(seen);
      else seen.push(s);
    });
    conn.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 4000000000, channelId: 4000000000 }] }));
  });
}

async function publish(token, json) {
  const conn = connect(token === "-" ? url : `${url}?token=${token}`);
  await conn.info;
  const id = conn.client.advertise({ topic: "pbi/task/request", encoding: "json", schemaName: "pbi::msg::TaskRequest" });
  conn.client.sendMessage(id, new TextEncoder().encode(json));
  for (const s of await statuses_until_processed(conn)) say(`STATUS ${s.level} ${s.message}`);
  say("DONE");
  process.exit(0);
}

async function malformed() {
  const a = connect(), b = connect();
  await a.info, await b.info;
  await advertised(a, ["pbi/robot/state"]);
  await advertised(b, ["pbi/robot/state"]);
  let bAfter = 0, errorsDone = false, servedAfter;
  const bServed = new Promise((resolve) => (servedAfter = resolve));
  subscribe(b, ["pbi/robot/state"], () => errorsDone && ++bAfter && servedAfter());
  a.ws.send("{not json");
  a.ws.send(JSON.stringify({ op: "fly" }));
  a.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999999 }] }));
  a.ws.send(Buffer.from([0x01, 0x00]));
  for (const s of await statuses_until_processed(a)) say(`STATUS ${s.level} ${s.message}`);
  errorsDone = true;
  const got = new Promise((resolve) => subscribe(a, ["pbi/robot/state"], resolve));
  await got;
  say("A_SERVED");
  await bServed;
  say(`B_AFTER ${bAfter}`);
  say("DONE");
  process.exit(0);
}

async function replay(seconds) {
  const conn = connect();
  const info = await conn.info;
  if (!info.capabilities.includes("time")) fail("a replay without the time capability: " + info.capabilities);
  await advertised(conn, ["pbi/robot/state", "/pbi/scene"]);
  let times = 0, last = 0n, backwards = 0;
  conn.client.on("time", ({ timestamp }) => {
    if (timestamp < last) backwards++;
    last = timestamp;
    times++;
  });
  subscribe(conn, ["pbi/robot/state", "/pbi/scene"], (topic, msg, timestamp) => {
    if (timestamp > last) fail(`a message at ${timestamp} after the server's time ${last}`);
    if (topic === "pbi/robot/state") say(`MSG ${topic} ${timestamp} ${JSON.stringify(msg)}`);
  });
  await sleep(seconds);
  say(`TIME ${times}`);
  say(`TIME_BACKWARDS ${backwards}`);
  say("DONE");
  process.exit(0);
}

async function vanish(topic) {
  const conn = connect();
  await conn.info;
  await advertised(conn, [topic]);
  const id = [...conn.channels.values()].find((c) => c.topic === topic).id;
  const gone = new Promise((resolve) => conn.client.on("unadvertise", (ids) => ids.includes(id) && resolve()));
  say("ADVERTISED");
  await gone;
  say("UNADVERTISED");
  say("DONE");
  process.exit(0);
}

const modes = {
  vanish: () => vanish(args[0]),
  replay: () => replay(Number(args[0])),
  watch: () => watch(Number(args[0]), args.slice(1)),
  scene: () => scene(Number(args[0])),
  publish: () => publish(args[0], args[1]),
  malformed: () => malformed(),
};
if (!modes[mode]) fail("unknown mode " + mode);
modes[mode]().catch((e) => fail(e.stack || String(e)));
