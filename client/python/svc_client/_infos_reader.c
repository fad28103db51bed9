/* A batch's Infos message read in one call: svc_client.wire's compiled reader.
 *
 * Why C: numpy's cost is per call (thousands of instructions), and the vectorised varint
 * decode of 7 metrics x N copies takes a dozen calls and several passes over the bytes; one
 * loop here reads them all in a few instructions a byte. Loaded with ctypes (no Python
 * headers, nothing from PyPI); without it svc_client.wire decodes with numpy, same result.
 *
 * Only what the server writes is read: each metric one packed field, at most once. Anything
 * else returns 1 and the caller's numpy path decides (it refuses such bytes, and protobuf's
 * parser reads them). Entries past `count` are dropped and missing ones stay 0, as protobuf
 * reads a metric of another length.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* A varint at *pos (before end): its value (uint64), or -1 in *ok when it does not end. */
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

/* kinds[f]: 1 a uint32 metric (packed varints), 2 a double metric (packed fixed64), 0 any
 * other field of Infos, for field numbers f < kinds_size; rows[f] its row in ints or
 * doubles (count entries a row, zeroed by the caller). Returns 0 when read, 1 otherwise. */
int svc_read_infos(const uint8_t* buf, size_t length, size_t count, const uint8_t* kinds,
                   const uint8_t* rows, size_t kinds_size, uint32_t* ints, double* doubles) {
  const uint8_t* pos = buf;
  const uint8_t* end = buf + length;
  uint64_t seen = 0; /* field numbers < 64 read so far: a metric sent twice is refused */
  int ok = 1;
  while (pos < end) {
    uint64_t tag = read_varint(&pos, end, &ok);
    if (!ok) return 1;
    uint64_t number = tag >> 3;
    unsigned wire_type = (unsigned)(tag & 7);
    int kind = number < kinds_size ? kinds[number] : 0;
    if (wire_type == 0) { /* a varint field: no metric is one */
      if (kind) return 1;
      read_varint(&pos, end, &ok);
      if (!ok) return 1;
      continue;
    }
    if (wire_type == 1 || wire_type == 5) {
      size_t size = wire_type == 1 ? 8 : 4;
      if (kind || (size_t)(end - pos) < size) return 1;
      pos += size;
      continue;
    }
    if (wire_type != 2) return 1;
    uint64_t size = read_varint(&pos, end, &ok);
    if (!ok || size > (uint64_t)(end - pos)) return 1;
    const uint8_t* field = pos;
    pos += size;
    if (!kind) continue; /* a metric newer than this client */
    if (number >= 64 || (seen >> number & 1)) return 1;
    seen |= (uint64_t)1 << number;
    if (kind == 2) {
      if (size % 8) return 1;
      size_t n = size / 8 < count ? size / 8 : count;
      memcpy(doubles + rows[number] * count, field, n * 8); /* x86-64: little-endian */
      continue;
    }
    uint32_t* out = ints + rows[number] * count;
    const uint8_t* field_end = field + size;
    size_t i = 0;
    while (field < field_end) {
      uint8_t byte = *field;
      uint32_t value;
      if (byte < 0x80) { /* most metrics of most copies: one byte */
        value = byte;
        ++field;
      } else {
        value = (uint32_t)read_varint(&field, field_end, &ok); /* protobuf keeps the low 32 */
        if (!ok) return 1;
      }
      if (i < count) out[i] = value;
      ++i;
    }
  }
  return 0;
}
