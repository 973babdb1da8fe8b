#!/usr/bin/env bash
# lightlab gallery's labelled pictures: beside each <scene>.png a <scene>-labelled.png, as wide,
# taller (a title band, a label band under each row of panels), holding every row of the plain
# picture unchanged and in order; the plain picture is GL's own pixels; the contact sheet links
# the labelled copy. And the spot scene's 30° discs stay inside their planes.
source "$(dirname "$0")/cli_lib.sh"

expect 0 "$LIGHTLAB" gallery --out g --only spot watt-kd-ks
for s in spot watt-kd-ks; do
  [ -s "g/$s-labelled.png" ] || fail "no g/$s-labelled.png"
  grep -q "href='$s-labelled.png'" g/index.html || fail "index.html does not link $s-labelled.png"
done

python3 - <<'PY' || fail "the labelled pictures or spot's discs are not as they should be"
import struct, zlib

def read_png(path):
    """RGBA8 PNG (lightlab's: colour type 6, 8 bits, no interlace) to a list of row bytes."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 6, 0), (path, depth, colour, interlace)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * 4, [], bytearray(w * 4)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 4] if i >= 4 else 0
            b = prev[i]
            c = prev[i - 4] if i >= 4 else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, rows

for s in ["spot", "watt-kd-ks"]:
    w, plain = read_png(f"g/{s}.png")
    lw, labelled = read_png(f"g/{s}-labelled.png")
    assert lw == w, (s, lw, w)
    assert len(labelled) > len(plain), (s, len(labelled), len(plain))
    # Every plain row, unchanged, in order (the bands come between whole rows).
    at = 0
    for y, row in enumerate(plain):
        while at < len(labelled) and labelled[at] != row:
            at += 1
        assert at < len(labelled), f"{s}: plain row {y} is not in the labelled copy (in order)"
        at += 1
    # Text was drawn: the title band (above the first plain row) is not one flat colour.
    first = labelled.index(plain[0])
    assert first > 0 and len(set(labelled[:first])) > 1, (s, first)

# spot: the fine planes (top row) are 2 × 2 at x = -3.6, -1.2, 1.2, 3.6, y = 1.2, drawn in
# 768 × 384 with ortho ±5.2 × ±2.6 (73.8 pixels a unit). The two pixel rings just inside each
# plane's edge must be unlit (black: Ia = 0, the spot's disc reaches 0.82 of the 1 to the edge):
# the 30° discs stay inside their planes (with the spots 1.2 high they reached 1.02).
w, plain = read_png("g/spot.png")
px = lambda x: (x + 5.2) / 10.4 * 768
py = lambda y: (2.6 - y) / 5.2 * 384
lit = []
for cx in [-3.6, -1.2, 1.2, 3.6]:
    x0, x1 = int(px(cx - 1)) + 1, int(px(cx + 1)) - 2
    y0, y1 = int(py(1.2 + 1)) + 1, int(py(1.2 - 1)) - 2
    for y in range(y0, y1 + 1):
        for x in range(x0, x1 + 1):
            if x - x0 < 2 or x1 - x < 2 or y - y0 < 2 or y1 - y < 2:
                r, g, b = plain[y][4 * x:4 * x + 3]
                if max(r, g, b) > 0:
                    lit.append((cx, x, y, r))
assert not lit, f"spot: lit pixels at the fine planes' edges: {lit[:5]} ({len(lit)} in all)"
PY
exit $((failures > 0))
