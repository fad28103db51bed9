"""Decodes GIFs written by svc_record with Pillow and compares them with what was meant.

Usage: check_gif.py MANIFEST. Each manifest line is tab-separated:
  gif-path  expected-raw-path  frames  width  height  delays
where the raw file holds every frame fully composed, uint8[frames][height][width][3] RGB, and
delays is a comma-separated list of per-frame delays in 1/100 s (or "-" to skip). Pillow is
an independent decoder: if our LZW codes, code widths or table resets were off by one, the
pixels it decodes would differ. A strict decoder of our own (lzw_decode) checks what Pillow
tolerates: the end code and the block structure. Exits 1 listing every mismatch.
"""
import sys

from PIL import Image


def lzw_decode(data, min_code_size, pixels):
    """Decodes one image's LZW stream strictly by the decoder's rules of GIF89a: a clear code
    first, the code width growing when the table reaches 2^width entries, an end code right
    after the last pixel, read at the width then current, and no data after it. Pillow is
    lenient about the end (it stops once the pixels are there), so this catches what it does
    not. Returns an error string or None."""
    clear, end = 1 << min_code_size, (1 << min_code_size) + 1
    bit = 0

    def read(width):
        nonlocal bit
        if bit + width > len(data) * 8:
            raise ValueError(f"stream ends inside a code at bit {bit}")
        value = int.from_bytes(data[bit // 8:(bit + width + 7) // 8], "little")
        value = (value >> (bit % 8)) & ((1 << width) - 1)
        bit += width
        return value

    try:
        if read(min_code_size + 1) != clear:
            return "the stream does not start with a clear code"
        table, width, prev, count = None, min_code_size + 1, None, 0
        table = [[i] for i in range(clear)] + [None, None]
        while True:
            code = read(width)
            if code == clear:
                table, width, prev = [[i] for i in range(clear)] + [None, None], min_code_size + 1, None
                continue
            if code == end:
                break
            if count >= pixels:
                return f"code {code} after the last pixel where the end code belongs"
            if prev is None:
                if code >= clear:
                    return f"first code after a clear is {code}"
                entry = table[code]
            else:
                if code < len(table) and code != end and table[code] is not None:
                    entry = table[code]
                    added = table[prev] + [entry[0]]
                elif code == len(table):
                    entry = added = table[prev] + [table[prev][0]]
                else:
                    return f"code {code} not in the table ({len(table)} entries)"
                if len(table) < 4096:
                    table.append(added)
            count += len(entry)
            prev = code
            if len(table) == (1 << width) and width < 12:
                width += 1
        if count != pixels:
            return f"{count} pixels decoded, expected {pixels}"
        if (bit + 7) // 8 != len(data):
            return f"{len(data) - (bit + 7) // 8} bytes after the end code"
        if bit % 8 and data[-1] >> (bit % 8):
            return "non-zero padding after the end code"
    except ValueError as e:
        return str(e)
    return None


def check_structure(gif, frames):
    """Walks the file block by block: header, screen, palette, NETSCAPE loop, then per frame
    a graphic control extension and an image (strictly LZW-decoded), the trailer, nothing
    after it."""
    with open(gif, "rb") as f:
        b = f.read()
    errors = []
    if b[:6] != b"GIF89a":
        return [f"{gif}: not GIF89a"]
    flags = b[10]
    at = 13 + (3 << ((flags & 7) + 1) if flags & 0x80 else 0)
    images = 0

    def sub_blocks(at):
        data = bytearray()
        while b[at]:
            data += b[at + 1:at + 1 + b[at]]
            at += 1 + b[at]
        return bytes(data), at + 1

    while at < len(b) and b[at] != 0x3B:
        if b[at] == 0x21:
            _, at = sub_blocks(at + 2)
        elif b[at] == 0x2C:
            w, h = int.from_bytes(b[at + 5:at + 7], "little"), int.from_bytes(b[at + 7:at + 9], "little")
            if b[at + 9] & 0x80:
                errors.append(f"{gif}: image {images} has a local colour table")
            min_code_size = b[at + 10]
            data, at = sub_blocks(at + 11)
            error = lzw_decode(data, min_code_size, w * h)
            if error:
                errors.append(f"{gif}: image {images} ({w}x{h}): {error}")
            images += 1
        else:
            return errors + [f"{gif}: unknown block 0x{b[at]:02x} at byte {at}"]
    if at != len(b) - 1:
        errors.append(f"{gif}: no trailer at the end (at {at} of {len(b)} bytes)")
    if images != frames:
        errors.append(f"{gif}: {images} images, expected {frames}")
    return errors


def check(gif, raw, frames, width, height, delays):
    errors = check_structure(gif, frames)
    im = Image.open(gif)
    if im.format != "GIF":
        return [f"{gif}: format {im.format}, not GIF"]
    if im.size != (width, height):
        errors.append(f"{gif}: size {im.size}, expected {(width, height)}")
    if im.n_frames != frames:
        errors.append(f"{gif}: {im.n_frames} frames, expected {frames}")
    if im.info.get("loop") != 0:
        errors.append(f"{gif}: loop {im.info.get('loop')!r}, expected 0 (forever)")
    if errors:
        return errors
    with open(raw, "rb") as f:
        data = f.read()
    size = width * height * 3
    if len(data) != frames * size:
        return [f"{raw}: {len(data)} bytes, expected {frames * size}"]
    for k in range(frames):
        im.seek(k)
        got = im.convert("RGB").tobytes()
        want = data[k * size:(k + 1) * size]
        if got != want:
            first = next(i for i in range(size) if got[i] != want[i]) // 3
            y, x = divmod(first, width)
            errors.append(f"{gif}: frame {k} differs first at x={x} y={y}: got "
                          f"{tuple(got[first * 3:first * 3 + 3])}, expected "
                          f"{tuple(want[first * 3:first * 3 + 3])}")
        if delays is not None and im.info.get("duration") != delays[k] * 10:
            errors.append(f"{gif}: frame {k} lasts {im.info.get('duration')} ms, "
                          f"expected {delays[k] * 10}")
    return errors


def main():
    errors = []
    cases = 0
    with open(sys.argv[1]) as manifest:
        for line in manifest:
            if not line.strip():
                continue
            gif, raw, frames, width, height, delays = line.rstrip("\n").split("\t")
            delay_list = None if delays == "-" else [int(d) for d in delays.split(",")]
            errors += check(gif, raw, int(frames), int(width), int(height), delay_list)
            cases += 1
    for e in errors:
        print(e)
    print(f"check_gif.py: {cases} files, {len(errors)} errors")
    sys.exit(1 if errors or cases == 0 else 0)


if __name__ == "__main__":
    main()
