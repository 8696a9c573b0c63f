# Generates the small example height maps (2.5 mm cells, 25 cm square, floor at z = 0).
import json, math, struct, zlib
cell, n, x0 = 0.0025, 101, -0.125

def inside(rings, x, y):
    c = False
    for ring in rings:
        m = len(ring)
        for i in range(m):
            (ax, ay), (bx, by) = ring[i], ring[i - 1]
            if (ay > y) != (by > y) and x < (bx - ax) * (y - ay) / (by - ay) + ax:
                c = not c
    return c

def rect(cx, cy, w, h, a):
    u, v = (math.cos(a), math.sin(a)), (-math.sin(a), math.cos(a))
    return [(cx + 0.5*w*s*u[0] + 0.5*h*t*v[0], cy + 0.5*w*s*u[1] + 0.5*h*t*v[1])
            for s, t in ((-1, -1), (1, -1), (1, 1), (-1, 1))]

def circle(cx, cy, r, k=96):
    return [(cx + r*math.cos(2*math.pi*i/k), cy + r*math.sin(2*math.pi*i/k)) for i in range(k)]

def make(parts, holes_nan=()):
    z = [0.0] * (n * n)
    for rings, h in parts:
        for r in range(n):
            for c in range(n):
                if inside(rings, x0 + c*cell, x0 + r*cell):
                    z[r*n + c] = h
    for rings in holes_nan:
        for r in range(n):
            for c in range(n):
                if inside(rings, x0 + c*cell, x0 + r*cell):
                    z[r*n + c] = None
    return z

def write(name, z):
    zs = ",".join("null" if v is None else ("0" if v == 0 else repr(round(v, 4))) for v in z)
    with open(f"/work/main/examples/heightmaps/{name}.json", "w") as f:
        f.write('{"cell": %r, "origin": [%r, %r], "cols": %d, "rows": %d,\n "z": [%s]}\n'
                % (cell, x0, x0, n, n, zs))

box = rect(0.005, -0.01, 0.16, 0.09, 0.35)
write("box", make([([box], 0.04)]))
write("ring", make([([circle(0, 0, 0.09), circle(0, 0, 0.04)], 0.03)]))
write("overlap", make([([rect(-0.04, 0.0, 0.16, 0.08, 0.2)], 0.03),
                       ([rect(0.04, 0.02, 0.14, 0.06, -0.7)], 0.06)]))
write("empty", make([]))
# Drop-outs: a specular patch on the box with no return.
write("box_dropouts", make([([box], 0.04)], [[rect(0.03, 0.0, 0.02, 0.02, 0.0)]]))

# The box as a 16-bit PNG depth image: sensor at z = 1 m, 0.1 mm per unit,
# top image row = largest y.
z = make([([box], 0.04)])
rows = []
for r in reversed(range(n)):
    row = b"\x00" + b"".join(struct.pack(">H", int(round((1.0 - z[r*n + c]) / 0.0001))) for c in range(n))
    rows.append(row)
raw = b"".join(rows)
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", n, n, 16, 0, 0, 0, 0)) \
    + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
open("/work/main/examples/heightmaps/box_depth.png", "wb").write(png)
