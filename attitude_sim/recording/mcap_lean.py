# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
An MCAP writer for the recorder's hot path: messages appended as pre-packed bytes.

``mcap.writer.Writer.add_message`` costs about 3.4 us a message here (a record object, field
by field writes, statistics); at eight state messages a sample that alone is as much as the
node's whole loop. This writer keeps the open chunk as one ``bytearray`` and packs each Message
record with a single ``struct`` call (0.4 us). Everything else, the header, schemas, channels,
message indexes, chunk indexes, metadata, statistics, summary offsets and footer, is written
with the ``mcap`` library's own record classes, in the same layout as its Writer (chunked,
indexed, uncompressed, summary with CRC), except the MessageIndex records, packed in one
``struct``/``array`` call each, and the Chunk record's fixed fields, packed around the chunk's
buffer (no copy). Tests read the result with three readers.
"""

from array import array
from collections import defaultdict
import struct
import sys
import zlib

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (Channel, ChunkIndex, DataEnd, Footer, Header, Metadata,
                          MetadataIndex, Schema, Statistics, SummaryOffset)

MAGIC = b'\x89MCAP0\r\n'
# the MCAP Message record, defined here only: its prefix (opcode, record length, channel,
# sequence), then log time and publish time, then the payload; the record length counts what
# follows the opcode and the length field
MESSAGE_PREFIX = struct.Struct('<BQHI')
MESSAGE_HEADER = struct.Struct(MESSAGE_PREFIX.format + 'QQ')
MESSAGE_FIXED = MESSAGE_HEADER.size - 9  # channel, sequence, the two times: 22 bytes
# Chunk record: opcode, record length, message start/end time, uncompressed size, uncompressed
# CRC, compression (a string: u32 length, here 0) and the records (u64 length, then the bytes)
_CHUNK_HEAD = struct.Struct('<BQQQQIIQ')
_CHUNK_FIXED = _CHUNK_HEAD.size - 9
_MSG, _MSG_FIXED = MESSAGE_HEADER, MESSAGE_FIXED


def _index_array():
    return array('Q')


def _message_index(channel_id, flat):
    """
    One MessageIndex record, packed in one go (the record class writes entry by entry).

    ``flat`` is an ``array('Q')`` of the entries' (log time, offset) pairs, flattened.
    """
    if sys.byteorder != 'little':
        flat = array('Q', flat)
        flat.byteswap()
    body = struct.pack('<HI', channel_id, 8 * len(flat)) + flat.tobytes()
    return struct.pack('<BQ', Opcode.MESSAGE_INDEX, len(body)) + body


class LeanWriter:
    """Chunked, indexed MCAP writer with a fast ``add_message`` (profile-agnostic)."""

    def __init__(self, stream, chunk_size=1 << 20):
        self._s = stream
        self._rb = RecordBuilder()
        self._chunk_size = chunk_size
        self._schemas = {}
        self._channels = {}
        self._chunk = bytearray()
        self._index = defaultdict(_index_array)
        self._t0 = None
        self._t1 = None
        self._chunk_messages = 0
        self._chunk_indexes = []
        self._metadata_indexes = []
        self._counts = defaultdict(int)
        self._n_messages = 0
        self._t_start = None
        self._t_end = 0
        self._n_chunks = 0

    def _flush_records(self):
        self._s.write(self._rb.end())

    def start(self, profile, library):
        """Write the magic and the Header record."""
        self._s.write(MAGIC)
        Header(profile=profile, library=library).write(self._rb)
        self._flush_records()

    def _into_chunk(self, record):
        rb = RecordBuilder()
        record.write(rb)
        self._chunk += rb.end()

    def register_schema(self, name, encoding, data):
        """Add a Schema (into the open chunk, as mcap's Writer does); return its id."""
        sid = len(self._schemas) + 1
        schema = Schema(id=sid, name=name, encoding=encoding, data=data)
        self._schemas[sid] = schema
        self._into_chunk(schema)
        return sid

    def register_channel(self, topic, message_encoding, schema_id, metadata=None):
        """Add a Channel (into the open chunk); return its id."""
        cid = len(self._channels) + 1
        ch = Channel(id=cid, topic=topic, message_encoding=message_encoding,
                     schema_id=schema_id, metadata=dict(metadata or {}))
        self._channels[cid] = ch
        self._into_chunk(ch)
        return cid

    def add_message(self, channel_id, log_time, data, publish_time, sequence=0):
        """Append one Message record to the open chunk (the hot path)."""
        chunk = self._chunk
        self._index[channel_id].extend((log_time, len(chunk)))
        chunk += _MSG.pack(Opcode.MESSAGE, _MSG_FIXED + len(data), channel_id, sequence,
                           log_time, publish_time)
        chunk += data
        self._counts[channel_id] += 1
        self._account(log_time, 1)

    def add_run(self, channel_ids, lengths, times, blob):
        """
        Append a run of samples: for each time, one complete Message record per channel.

        ``blob`` holds the records sample after sample, each sample the channels in order with
        the record lengths ``lengths``; ``times`` is an ``array('Q')``. Indexing is arithmetic
        on arrays, no Python work per message (the writer process's path).
        """
        stride = sum(lengths)
        n = len(times)
        if len(blob) != n * stride:
            raise ValueError(f'run of {n} samples of {stride} bytes: got {len(blob)} bytes')
        chunk = self._chunk
        off = len(chunk)
        chunk += blob
        flat = array('Q', bytes(16 * n))
        flat[0::2] = times
        for cid, length in zip(channel_ids, lengths):
            flat[1::2] = array('Q', range(off, off + stride * n, stride))
            self._index[cid] += flat
            self._counts[cid] += n
            off += length
        self._account(min(times), n * len(lengths), max(times))

    def _account(self, log_time, n, last=None):
        """Update the open chunk's time window and message count; close it when full."""
        last = log_time if last is None else last
        if self._chunk_messages == 0:
            self._t0, self._t1 = log_time, last
        else:
            self._t0 = min(self._t0, log_time)
            self._t1 = max(self._t1, last)
        self._chunk_messages += n
        if len(self._chunk) > self._chunk_size:
            self.flush_chunk()

    def count(self, channel_id):
        """Messages written on a channel so far."""
        return self._counts[channel_id]

    def add_metadata(self, name, data):
        """Write a Metadata record (outside chunks) and remember its index."""
        self._flush_records()
        offset = self._s.tell()
        Metadata(name=name, metadata=dict(data)).write(self._rb)
        length = self._rb.count
        self._flush_records()
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    def flush_chunk(self):
        """Close the open chunk: Chunk record, its MessageIndex records, a ChunkIndex."""
        if not self._chunk:
            return
        data = self._chunk
        t0 = self._t0 if self._chunk_messages else 0
        t1 = self._t1 if self._chunk_messages else 0
        self._flush_records()
        start = self._s.tell()
        # the Chunk record (opcode, length, start and end time, uncompressed size and CRC,
        # compression '' and the records' length), written around the open chunk's buffer
        # without copying it (mcap's Chunk.write copies it twice)
        head = _CHUNK_HEAD.pack(Opcode.CHUNK, _CHUNK_FIXED + len(data), t0, t1, len(data),
                                zlib.crc32(data), 0, len(data))
        self._s.write(head)
        self._s.write(data)
        length = len(head) + len(data)
        index_start = self._s.tell()
        offsets = {}
        records = []
        pos = 0
        for cid, entries in self._index.items():
            offsets[cid] = index_start + pos
            rec = _message_index(cid, entries)
            records.append(rec)
            pos += len(rec)
        self._s.write(b''.join(records))
        index_length = pos
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=t0, message_end_time=t1, chunk_start_offset=start,
            chunk_length=length, message_index_offsets=offsets,
            message_index_length=index_length, compression='', compressed_size=len(data),
            uncompressed_size=len(data)))
        if self._chunk_messages:
            self._t_start = t0 if self._t_start is None else min(self._t_start, t0)
            self._t_end = max(self._t_end, t1)
        self._n_messages += self._chunk_messages
        self._n_chunks += 1
        self._chunk = bytearray()
        self._index = defaultdict(_index_array)
        self._chunk_messages = 0

    def flush(self):
        """Close the open chunk and flush the stream (what a crash can still read)."""
        self.flush_chunk()
        self._s.flush()

    def finish(self):
        """Write the data end, the summary (with offsets and CRC), the footer and magic."""
        self.flush_chunk()
        DataEnd(data_section_crc=0).write(self._rb)
        self._flush_records()
        summary_start = self._s.tell()
        sb = RecordBuilder()
        offsets = []

        def group(opcode, records):
            begin = sb.count
            for r in records:
                r.write(sb)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + begin,
                                         group_length=sb.count - begin))

        group(Opcode.SCHEMA, self._schemas.values())
        group(Opcode.CHANNEL, self._channels.values())
        stats = Statistics(
            message_count=self._n_messages, schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=0,
            metadata_count=len(self._metadata_indexes), chunk_count=self._n_chunks,
            message_start_time=self._t_start or 0, message_end_time=self._t_end,
            channel_message_counts={c: self._counts[c] for c in self._channels})
        group(Opcode.STATISTICS, [stats])
        group(Opcode.CHUNK_INDEX, self._chunk_indexes)
        group(Opcode.METADATA_INDEX, self._metadata_indexes)
        summary_offset_start = summary_start + sb.count
        for o in offsets:
            o.write(sb)
        summary = sb.end()
        crc = zlib.crc32(summary)
        crc = zlib.crc32(struct.pack('<BQQQ', Opcode.FOOTER, 8 + 8 + 4, summary_start,
                                     summary_offset_start), crc)
        self._s.write(summary)
        Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
               summary_crc=crc).write(self._rb)
        self._flush_records()
        self._s.write(MAGIC)
