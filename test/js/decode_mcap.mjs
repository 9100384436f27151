// Copyright 2026 The attitude_sim authors
// SPDX-License-Identifier: Apache-2.0
//
// Decode an MCAP file the way Foxglove Studio / Lichtblick do for ros2msg + cdr channels:
// @mcap/core reads the records, @foxglove/rosmsg parse(text, {ros2: true}) parses each schema,
// @foxglove/rosmsg2-serialization MessageReader decodes every message.
//
//   node decode_mcap.mjs NODE_MODULES_DIR FILE.mcap
//
// Prints one JSON object: per topic the schema name, the number of messages read, decoded and
// failed, and the first error (schema parse error or decode error); exit 0 only if every
// message of every channel decoded. Files cut short (no footer) are read by the stream reader
// up to their last complete record, as Foxglove does for an unindexed file.

import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [modulesDir, file] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modulesDir), 'noop.js'));
const { McapStreamReader, McapIndexedReader } = require('@mcap/core');
const { parse } = require('@foxglove/rosmsg');
const { MessageReader } = require('@foxglove/rosmsg2-serialization');

const bytes = readFileSync(file);
const schemas = new Map();   // id -> {name, encoding, readerOrError}
const channels = new Map();  // id -> {topic, schemaId, encoding}
const topics = {};
let complete = false;
let streamError = '';

function readerFor(schema) {
  if (schema.encoding !== 'ros2msg') {
    return { error: `schema encoding ${schema.encoding}` };
  }
  try {
    const text = new TextDecoder().decode(schema.data);
    return { reader: new MessageReader(parse(text, { ros2: true })) };
  } catch (e) {
    return { error: `schema parse: ${e.message}` };
  }
}

function entry(channel) {
  const schema = schemas.get(channel.schemaId);
  if (!(channel.topic in topics)) {
    topics[channel.topic] = {
      schema: schema ? schema.name : '', messages: 0, decoded: 0, failed: 0,
      trailing_bytes: 0, error: schema && schema.error ? schema.error : '', last: null,
    };
  }
  return topics[channel.topic];
}

function onMessage(channelId, data) {
  const channel = channels.get(channelId);
  const e = entry(channel);
  e.messages += 1;
  const schema = schemas.get(channel.schemaId);
  if (channel.encoding !== 'cdr' || !schema || !schema.reader) {
    e.failed += 1;
    if (!e.error) e.error = `message encoding ${channel.encoding}`;
    return;
  }
  try {
    e.last = schema.reader.readMessage(data);
    e.decoded += 1;
    if (schema.reader.lastReadHadTrailingBytes()) e.trailing_bytes += 1;
  } catch (err) {
    e.failed += 1;
    if (!e.error) e.error = `decode: ${err.message}`;
  }
}

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
try {
  for (let r; (r = stream.nextRecord());) {
    if (r.type === 'Schema') {
      schemas.set(r.id, { name: r.name, encoding: r.encoding, ...readerFor(r) });
    } else if (r.type === 'Channel') {
      channels.set(r.id, { topic: r.topic, schemaId: r.schemaId, encoding: r.messageEncoding });
      entry(channels.get(r.id));
    } else if (r.type === 'Message') {
      onMessage(r.channelId, r.data);
    } else if (r.type === 'Footer') {
      complete = true;
    }
  }
} catch (e) {
  streamError = e.message;
}

// A finished file is opened by Foxglove through its index: read it that way too and count.
let indexed = null;
if (complete) {
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) =>
      new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  try {
    const reader = await McapIndexedReader.Initialize({ readable });
    indexed = {};
    for await (const m of reader.readMessages()) {
      const topic = reader.channelsById.get(m.channelId).topic;
      indexed[topic] = (indexed[topic] || 0) + 1;
    }
  } catch (e) {
    indexed = { error: e.message };
  }
}

const ok = !streamError && Object.values(topics).every((t) => t.failed === 0 && !t.error);
// the last decoded message of each topic, as JSON (typed arrays as arrays, bigints as strings)
function plain(key, value) {
  if (typeof value === 'bigint') return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, (x) => plain('', x));
  return value;
}
process.stdout.write(
  JSON.stringify({ complete, stream_error: streamError, topics, indexed }, plain) + '\n');
process.exit(ok ? 0 : 1);
