/* A reset's or step's reply read in one call: the reader svc_client.compiled_reader binds.
 *
 * Why C: the reply is a Response holding a StepResponse (or ResetResponse) holding a Batch,
 * a dozen fields with 11 metrics inside, and walking that in Python costs more than the
 * client's whole system-call and ZeroMQ work for a step; numpy's cost is per call (thousands
 * of instructions), so its vectorised varint decode is a dozen calls and several passes over
 * the bytes. One pass here reads it all in a few instructions a byte. Loaded with ctypes (no
 * Python headers, nothing from PyPI); without it svc_client.reply_decoder walks the fields in
 * Python and decodes with numpy, same result.
 *
 * Only what the server writes is read: packed fields, each at most once. Anything else makes
 * the reader decline and the caller's Python path decides (it refuses such bytes too, and
 * protobuf's parser reads them). Entries past a batch's copy count are dropped and missing
 * ones read as 0, as protobuf reads a repeated field of another length.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define SVC_MAX_FIELD 64 /* field numbers below this are tracked (each read at most once) */

/* A varint at *pos (before end): its value, or *ok = 0 when it does not end within 10 bytes. */
static uint64_t read_varint(const uint8_t** pos, const uint8_t* end, int* ok) {
  uint64_t value = 0;
  for (unsigned shift = 0; shift < 70 && *pos < end; shift += 7) {
    uint8_t byte = *(*pos)++;
    value |= (uint64_t)(byte & 0x7F) << (shift < 64 ? shift : 63);
    if (byte < 0x80) return value;
  }
  *ok = 0;
  return 0;
}

/* Bytes widened to uint32 (at most count of them); 1 when every one was below 0x80, that is,
 * a varint of one byte: then out holds the values. A loop the compiler vectorises: most
 * metrics of most copies are one byte, and this is the whole decode for them. */
static int widen_one_byte_varints(const uint8_t* in, size_t size, uint32_t* out) {
  uint8_t high = 0;
  for (size_t i = 0; i < size; ++i) {
    out[i] = in[i];
    high |= in[i];
  }
  return high < 0x80;
}

/* One field of a message: its number, wire type and value (a varint's) or bytes (the others'). */
struct field {
  uint64_t number;
  unsigned wire_type;
  uint64_t value;
  const uint8_t* data;
  size_t size;
};

/* The field at *pos, and *pos moved past it; 0 when the bytes are not a field that fits. */
static int next_field(const uint8_t** pos, const uint8_t* end, struct field* out) {
  int ok = 1;
  uint64_t tag = read_varint(pos, end, &ok);
  if (!ok) return 0;
  out->number = tag >> 3;
  out->wire_type = (unsigned)(tag & 7);
  out->value = 0;
  out->data = *pos;
  switch (out->wire_type) {
    case 0:
      out->value = read_varint(pos, end, &ok);
      out->size = 0;
      return ok;
    case 1:
    case 5:
      out->size = out->wire_type == 1 ? 8 : 4;
      break;
    case 2: {
      uint64_t size = read_varint(pos, end, &ok);
      if (!ok || size > (uint64_t)(end - *pos)) return 0;
      out->data = *pos;
      out->size = (size_t)size;
      break;
    }
    default:
      return 0;
  }
  if ((size_t)(end - *pos) < out->size) return 0;
  *pos += out->size;
  return 1;
}

/* An Infos message into n_ints rows of uint32 and n_doubles rows of double, count entries a
 * row. kinds[f]: 1 a uint32 metric (packed varints), 2 a double metric (packed fixed64), 0 any
 * other field of Infos, for field numbers f < kinds_size; rows[f] its row. Every entry is
 * written (0 where nothing was sent). Returns 1 when read, 0 otherwise. */
static int read_infos(const uint8_t* buf, size_t length, size_t count, const uint8_t* kinds,
                      const uint8_t* rows, size_t kinds_size, uint32_t* ints, size_t n_ints,
                      double* doubles, size_t n_doubles) {
  size_t int_filled[SVC_MAX_FIELD] = {0}; /* entries written a row */
  size_t double_filled[SVC_MAX_FIELD] = {0};
  const uint8_t* pos = buf;
  const uint8_t* end = buf + length;
  uint64_t seen = 0; /* a metric sent twice is refused */
  if (n_ints > SVC_MAX_FIELD || n_doubles > SVC_MAX_FIELD) return 0;
  while (pos < end) {
    struct field f;
    if (!next_field(&pos, end, &f)) return 0;
    int kind = f.number < kinds_size ? kinds[f.number] : 0;
    if (!kind) continue; /* not a metric, or one newer than this client */
    if (f.wire_type != 2 || f.number >= SVC_MAX_FIELD || (seen >> f.number & 1)) return 0;
    seen |= (uint64_t)1 << f.number;
    size_t row = rows[f.number];
    if (kind == 2) {
      if (f.size % 8 || row >= n_doubles) return 0;
      size_t n = f.size / 8 < count ? f.size / 8 : count;
      memcpy(doubles + row * count, f.data, n * 8); /* x86-64: little-endian, as the wire */
      double_filled[row] = n;
      continue;
    }
    if (row >= n_ints) return 0;
    uint32_t* out = ints + row * count;
    if (f.size <= count && widen_one_byte_varints(f.data, f.size, out)) {
      int_filled[row] = f.size;
      continue;
    }
    const uint8_t* at = f.data;
    const uint8_t* field_end = f.data + f.size;
    size_t i = 0;
    int ok = 1;
    for (; i < count && at < field_end; ++i) {
      uint32_t value = *at;
      if (value < 0x80) { /* one byte */
        ++at;
      } else if (field_end - at >= 2 && at[1] < 0x80) { /* two: steps, dirt, up to 16383 */
        value = (value & 0x7F) | (uint32_t)at[1] << 7;
        at += 2;
      } else {
        value = (uint32_t)read_varint(&at, field_end, &ok); /* protobuf keeps the low 32 */
        if (!ok) return 0;
      }
      out[i] = value;
    }
    while (at < field_end) { /* entries past count: dropped, but they must be varints */
      read_varint(&at, field_end, &ok);
      if (!ok) return 0;
    }
    int_filled[row] = i;
  }
  for (size_t row = 0; row < n_ints; ++row)
    memset(ints + row * count + int_filled[row], 0, (count - int_filled[row]) * 4);
  for (size_t row = 0; row < n_doubles; ++row)
    memset(doubles + row * count + double_filled[row], 0, (count - double_filled[row]) * 8);
  return 1;
}

/* The rows kinds/rows name: one past the highest row of each kind. */
static void count_rows(const uint8_t* kinds, const uint8_t* rows, size_t kinds_size, size_t* n_ints,
                       size_t* n_doubles) {
  *n_ints = *n_doubles = 0;
  for (size_t f = 0; f < kinds_size; ++f) {
    size_t* n = kinds[f] == 1 ? n_ints : kinds[f] == 2 ? n_doubles : NULL;
    if (n && (size_t)rows[f] + 1 > *n) *n = (size_t)rows[f] + 1;
  }
}

/* The Infos reader alone (svc_client.reply_decoder's walk over a reply uses it): ints and
 * doubles hold count entries a row, every one of them written. Returns 0 when read, 1
 * otherwise. */
int svc_read_infos(const uint8_t* buf, size_t length, size_t count, const uint8_t* kinds,
                   const uint8_t* rows, size_t kinds_size, uint32_t* ints, double* doubles) {
  size_t n_ints, n_doubles;
  count_rows(kinds, rows, kinds_size, &n_ints, &n_doubles);
  return !read_infos(buf, length, count, kinds, rows, kinds_size, ints, n_ints, doubles, n_doubles);
}

/* The field numbers read, from svc_pb2's descriptors (svc_client.compiled_reader fills it once: its
 * _ReplyFields is this struct's ctypes twin). */
struct svc_reply_fields {
  uint32_t response_request_id;
  uint32_t payload_batch; /* StepResponse.batch and ResetResponse.batch */
  uint32_t reset_seeds_applied;
  uint32_t num_copies, observations, rewards, terminated, truncated, infos, final_copies,
      final_observations, final_infos; /* Batch's */
  uint32_t n_ints, n_doubles;          /* the metric rows of each kind */
  uint8_t metric_kinds[SVC_MAX_FIELD]; /* Infos' field number -> 1 uint32, 2 double, 0 other */
  uint8_t metric_rows[SVC_MAX_FIELD];  /* Infos' field number -> its row of that kind */
};

/* What svc_read_reply reports, by index into its out array (svc_client.compiled_reader names them
 * in the same order). Offsets into the frame or the block, in bytes. */
enum {
  OUT_REQUEST_ID,
  OUT_PAYLOAD, /* the Response's payload field number (0: none) */
  OUT_PAYLOAD_AT,
  OUT_PAYLOAD_SIZE,
  OUT_SEEDS_APPLIED,
  OUT_COPIES,
  OUT_OBSERVATIONS_AT,
  OUT_FINALS,
  OUT_FINAL_OBSERVATIONS_AT,
  OUT_BLOCK_SIZE, /* the bytes of block this reply needs */
  OUT_DOUBLES_AT, /* n_doubles rows of double, num_copies entries each */
  OUT_FINAL_DOUBLES_AT,
  OUT_FINAL_COPIES_AT, /* int64 */
  OUT_INTS_AT,         /* n_ints rows of uint32 */
  OUT_FINAL_INTS_AT,
  OUT_REWARDS_AT, /* float */
  OUT_TERMINATED_AT,
  OUT_TRUNCATED_AT, /* one byte a flag, 0 or 1 (numpy's bool) */
  OUT_COUNT
};

enum {
  REPLY_DECLINED = -1,      /* not even the Response's head was read */
  REPLY_READ = 0,           /* all of it */
  REPLY_HEAD = 1,           /* the head only: not the payload expected, or a Batch not read here */
  REPLY_BLOCK_TOO_SMALL = 2 /* out[OUT_BLOCK_SIZE] bytes of block needed */
};

struct segment {
  const uint8_t* data;
  size_t size; /* 0: not sent (proto3 sends no empty field) */
};

/* Packed varints as flags (any value but 0 is true), count of them; the rest false. */
static int read_flags(struct segment s, size_t count, uint8_t* out) {
  if (s.size <= count) { /* one byte a flag, the server's: a loop the compiler vectorises */
    uint8_t high = 0;
    for (size_t i = 0; i < s.size; ++i) {
      out[i] = s.data[i] != 0;
      high |= s.data[i];
    }
    if (high < 0x80) {
      memset(out + s.size, 0, count - s.size);
      return 1;
    }
  }
  const uint8_t* at = s.data;
  const uint8_t* end = s.data + s.size;
  size_t i = 0;
  int ok = 1;
  while (at < end) {
    uint64_t value = *at < 0x80 ? *at++ : read_varint(&at, end, &ok);
    if (!ok) return 0;
    if (i < count) out[i] = value != 0;
    ++i;
  }
  if (i < count) memset(out + i, 0, count - i);
  return 1;
}

/* How many varints a packed field holds; (size_t)-1 when the last one does not end. */
static size_t count_varints(struct segment s) {
  size_t n = 0;
  for (size_t i = 0; i < s.size; ++i) n += s.data[i] < 0x80;
  return s.size && s.data[s.size - 1] >= 0x80 ? (size_t)-1 : n;
}

/* A Response to a reset or step (its payload field number `expected`) from its frame: the
 * head into out (request id, payload), and when the payload is the one expected, its Batch:
 * observations and final observations as offsets into the frame (observation_size bytes a
 * copy), everything else decoded into block (capacity bytes, 8-byte aligned), laid out as
 * out's *_AT entries say. Returns one of REPLY_*.
 *
 * The sizes are ints, not size_t: svc_client.compiled_reader calls this without ctypes'
 * argtypes, whose conversions cost more than the rest of the call, and ctypes passes a Python
 * int as a C int (compiled_reader checks that each fits). */
int svc_read_reply(const uint8_t* frame, int frame_size, int expected, int observation_bytes,
                   const struct svc_reply_fields* numbers, uint8_t* block, int block_size,
                   uint64_t* out) {
  memset(out, 0, OUT_COUNT * sizeof *out);
  if (frame_size < 0 || block_size < 0 || expected < 0) return REPLY_DECLINED;
  size_t length = (size_t)frame_size, capacity = (size_t)block_size;
  size_t observation_size = observation_bytes > 0 ? (size_t)observation_bytes : 0;
  const uint8_t* pos = frame;
  const uint8_t* end = frame + length;
  struct segment payload = {frame, 0};
  struct field f;
  /* As reply_decoder.read_head: the last length-delimited field is the payload. */
  while (pos < end) {
    if (!next_field(&pos, end, &f)) return REPLY_DECLINED;
    if (f.number == numbers->response_request_id && f.wire_type == 0) {
      out[OUT_REQUEST_ID] = f.value;
    } else if (f.wire_type == 2) {
      out[OUT_PAYLOAD] = f.number;
      payload.data = f.data;
      payload.size = f.size;
    }
  }
  out[OUT_PAYLOAD_AT] = (uint64_t)(payload.data - frame);
  out[OUT_PAYLOAD_SIZE] = payload.size;
  if (out[OUT_PAYLOAD] != (uint64_t)expected || observation_size == 0) return REPLY_HEAD;

  struct segment batch = {payload.data, 0}; /* an empty Batch is sent as nothing */
  int have_batch = 0;
  pos = payload.data;
  end = payload.data + payload.size;
  while (pos < end) {
    if (!next_field(&pos, end, &f)) return REPLY_HEAD;
    if (f.number == numbers->payload_batch && f.wire_type == 2) {
      if (have_batch) return REPLY_HEAD;
      have_batch = 1;
      batch.data = f.data;
      batch.size = f.size;
    } else if (f.number == numbers->reset_seeds_applied && f.wire_type == 0) {
      out[OUT_SEEDS_APPLIED] = f.value != 0;
    }
  }

  struct segment observations = {batch.data, 0}, rewards = observations, terminated = observations,
                 truncated = observations, infos = observations, final_copies = observations,
                 final_observations = observations, final_infos = observations;
  struct segment* by_number[SVC_MAX_FIELD] = {NULL};
  const uint32_t wanted[] = {
      numbers->observations,       numbers->rewards,    numbers->terminated,
      numbers->truncated,          numbers->infos,      numbers->final_copies,
      numbers->final_observations, numbers->final_infos};
  struct segment* into[] = {&observations, &rewards,      &terminated,         &truncated,
                            &infos,        &final_copies, &final_observations, &final_infos};
  for (size_t i = 0; i < sizeof wanted / sizeof *wanted; ++i) {
    if (wanted[i] >= SVC_MAX_FIELD) return REPLY_HEAD;
    by_number[wanted[i]] = into[i];
  }
  uint64_t seen = 0; /* a field sent twice goes to the Python path, which refuses it */
  uint64_t copies = 0;
  pos = batch.data;
  end = batch.data + batch.size;
  while (pos < end) {
    if (!next_field(&pos, end, &f)) return REPLY_HEAD;
    if (f.number == numbers->num_copies) {
      if (f.wire_type != 0) return REPLY_HEAD;
      copies = f.value;
      continue;
    }
    if (f.number >= SVC_MAX_FIELD) continue; /* a field newer than this client */
    struct segment* s = by_number[f.number];
    if (f.wire_type != 2) {
      if (s) return REPLY_HEAD; /* unpacked: legal protobuf, never written by the server */
      continue;
    }
    if (seen >> f.number & 1) return REPLY_HEAD;
    seen |= (uint64_t)1 << f.number;
    if (s) {
      s->data = f.data;
      s->size = f.size;
    }
  }

  /* Observations of another size are the Python path's clear ProtocolError. */
  if (copies > UINT32_MAX || observations.size / observation_size != copies ||
      observations.size % observation_size || rewards.size % 4)
    return REPLY_HEAD;
  size_t n = (size_t)copies;
  size_t finals = count_varints(final_copies);
  if (finals == (size_t)-1 || final_observations.size / observation_size != finals ||
      final_observations.size % observation_size)
    return REPLY_HEAD;
  if (finals == 0) final_infos.size = 0; /* no copy ended: the Python path reads none */
  out[OUT_COPIES] = n;
  out[OUT_OBSERVATIONS_AT] = (uint64_t)(observations.data - frame);
  out[OUT_FINALS] = finals;
  out[OUT_FINAL_OBSERVATIONS_AT] = (uint64_t)(final_observations.data - frame);

  /* The block: 8-byte entries first, then 4-byte, then bytes, so that each is aligned. */
  size_t n_ints = numbers->n_ints, n_doubles = numbers->n_doubles;
  size_t at = 0;
  out[OUT_DOUBLES_AT] = at, at += n_doubles * n * 8;
  out[OUT_FINAL_DOUBLES_AT] = at, at += n_doubles * finals * 8;
  out[OUT_FINAL_COPIES_AT] = at, at += finals * 8;
  out[OUT_INTS_AT] = at, at += n_ints * n * 4;
  out[OUT_FINAL_INTS_AT] = at, at += n_ints * finals * 4;
  out[OUT_REWARDS_AT] = at, at += n * 4;
  out[OUT_TERMINATED_AT] = at, at += n;
  out[OUT_TRUNCATED_AT] = at, at += n;
  out[OUT_BLOCK_SIZE] = at;
  if (at > capacity) return REPLY_BLOCK_TOO_SMALL;

  size_t sent = rewards.size / 4 < n ? rewards.size / 4 : n;
  uint8_t* rewards_out = block + out[OUT_REWARDS_AT];
  memcpy(rewards_out, rewards.data, sent * 4); /* x86-64: little-endian, as the wire */
  memset(rewards_out + sent * 4, 0, (n - sent) * 4);
  if (!read_flags(terminated, n, block + out[OUT_TERMINATED_AT]) ||
      !read_flags(truncated, n, block + out[OUT_TRUNCATED_AT]))
    return REPLY_HEAD;
  const uint8_t* kinds = numbers->metric_kinds;
  const uint8_t* rows = numbers->metric_rows;
  if (!read_infos(infos.data, infos.size, n, kinds, rows, SVC_MAX_FIELD,
                  (uint32_t*)(block + out[OUT_INTS_AT]), n_ints,
                  (double*)(block + out[OUT_DOUBLES_AT]), n_doubles) ||
      !read_infos(final_infos.data, final_infos.size, finals, kinds, rows, SVC_MAX_FIELD,
                  (uint32_t*)(block + out[OUT_FINAL_INTS_AT]), n_ints,
                  (double*)(block + out[OUT_FINAL_DOUBLES_AT]), n_doubles))
    return REPLY_HEAD;
  int64_t* copy = (int64_t*)(block + out[OUT_FINAL_COPIES_AT]);
  const uint8_t* c = final_copies.data;
  const uint8_t* c_end = final_copies.data + final_copies.size;
  int ok = 1;
  for (size_t i = 0; i < finals; ++i) /* uint32 on the wire: protobuf keeps the low 32 bits */
    copy[i] = (int64_t)(uint32_t)read_varint(&c, c_end, &ok);
  return ok ? REPLY_READ : REPLY_HEAD;
}
