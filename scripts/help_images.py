#!/usr/bin/env python3
"""Draws the info screen's help images (thesis §2.3.2, issue 15 item 6): one 128x128 PNG
per selectable tool under assets/help/, an icon of the tool and its gesture in words.

Integer-only drawing and the standard library's zlib, so the files are a pure function of
this script; they are checked in and embedded into imc_room at build time
(room/help_images.h), because their bytes go into the replicated state (INFO TEXTURE) and
the Scene hash and must be the same on every build. Re-run only to change the images:
    python3 scripts/help_images.py            # writes assets/help/*.png
    python3 scripts/help_images.py --check    # fails if a checked-in file differs
"""
import os
import struct
import sys
import zlib

SIZE = 128
BACKGROUND = (16, 18, 26)
INK = (235, 235, 235)
DIM = (150, 160, 175)

# 5x7 glyphs, one string of five '#'/'.' per row.
FONT = {
    "A": [".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"],
    "B": ["####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."],
    "C": [".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."],
    "D": ["####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."],
    "E": ["#####", "#....", "#....", "####.", "#....", "#....", "#####"],
    "F": ["#####", "#....", "#....", "####.", "#....", "#....", "#...."],
    "G": [".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"],
    "H": ["#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"],
    "I": [".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."],
    "J": ["..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."],
    "K": ["#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"],
    "L": ["#....", "#....", "#....", "#....", "#....", "#....", "#####"],
    "M": ["#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"],
    "N": ["#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"],
    "O": [".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."],
    "P": ["####.", "#...#", "#...#", "####.", "#....", "#....", "#...."],
    "Q": [".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"],
    "R": ["####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"],
    "S": [".####", "#....", "#....", ".###.", "....#", "....#", "####."],
    "T": ["#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."],
    "U": ["#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."],
    "V": ["#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."],
    "W": ["#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."],
    "X": ["#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"],
    "Y": ["#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."],
    "Z": ["#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"],
    " ": [".....", ".....", ".....", ".....", ".....", ".....", "....."],
    ":": [".....", "..#..", "..#..", ".....", "..#..", "..#..", "....."],
    ",": [".....", ".....", ".....", ".....", "..#..", "..#..", ".#..."],
    "<": ["...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."],
    ">": [".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."],
}


class Canvas:
    def __init__(self):
        self.px = [list(BACKGROUND) for _ in range(SIZE * SIZE)]

    def dot(self, x, y, c):
        if 0 <= x < SIZE and 0 <= y < SIZE:
            self.px[y * SIZE + x] = list(c)

    def rect(self, x0, y0, x1, y1, c):  # inclusive
        for y in range(y0, y1 + 1):
            for x in range(x0, x1 + 1):
                self.dot(x, y, c)

    def disc(self, cx, cy, r, c, top_only=False):
        for y in range(cy - r, cy + r + 1):
            if top_only and y > cy:
                continue
            for x in range(cx - r, cx + r + 1):
                if (x - cx) ** 2 + (y - cy) ** 2 <= r * r:
                    self.dot(x, y, c)

    def ring(self, cx, cy, r, w, c):
        for y in range(cy - r, cy + r + 1):
            for x in range(cx - r, cx + r + 1):
                d = (x - cx) ** 2 + (y - cy) ** 2
                if (r - w) ** 2 <= d <= r * r:
                    self.dot(x, y, c)

    def ellipse(self, cx, cy, rx, ry, c):
        for y in range(cy - ry, cy + ry + 1):
            for x in range(cx - rx, cx + rx + 1):
                if (x - cx) ** 2 * ry * ry + (y - cy) ** 2 * rx * rx <= rx * rx * ry * ry:
                    self.dot(x, y, c)

    def triangle(self, a, b, p, c):  # filled, integer edge functions
        xs, ys = [a[0], b[0], p[0]], [a[1], b[1], p[1]]

        def edge(u, v, x, y):
            return (v[0] - u[0]) * (y - u[1]) - (v[1] - u[1]) * (x - u[0])

        for y in range(min(ys), max(ys) + 1):
            for x in range(min(xs), max(xs) + 1):
                e = [edge(a, b, x, y), edge(b, p, x, y), edge(p, a, x, y)]
                if all(v >= 0 for v in e) or all(v <= 0 for v in e):
                    self.dot(x, y, c)

    def line(self, x0, y0, x1, y1, w, c):  # Bresenham with a square pen
        dx, dy = abs(x1 - x0), -abs(y1 - y0)
        sx, sy = (1 if x0 < x1 else -1), (1 if y0 < y1 else -1)
        err = dx + dy
        while True:
            self.rect(x0 - w // 2, y0 - w // 2, x0 + (w - 1) // 2, y0 + (w - 1) // 2, c)
            if x0 == x1 and y0 == y1:
                return
            e2 = 2 * err
            if e2 >= dy:
                err += dy
                x0 += sx
            if e2 <= dx:
                err += dx
                y0 += sy

    def arrow(self, x0, y0, x1, y1, c):  # axis-aligned, head at (x1, y1)
        self.line(x0, y0, x1, y1, 5, c)
        if x0 == x1:
            s = 1 if y1 > y0 else -1
            self.triangle((x1 - 10, y1), (x1 + 10, y1), (x1, y1 + 12 * s), c)
        else:
            s = 1 if x1 > x0 else -1
            self.triangle((x1, y1 - 10), (x1, y1 + 10), (x1 + 12 * s, y1), c)

    def text(self, words, y, scale, c):
        width = (len(words) * 6 - 1) * scale
        x = (SIZE - width) // 2
        for ch in words:
            for row, bits in enumerate(FONT[ch]):
                for col, bit in enumerate(bits):
                    if bit == "#":
                        self.rect(x + col * scale, y + row * scale, x + col * scale + scale - 1,
                                  y + row * scale + scale - 1, c)
            x += 6 * scale

    def png(self):
        raw = bytearray()
        for y in range(SIZE):
            raw.append(0)
            for x in range(SIZE):
                raw.extend(self.px[y * SIZE + x])

        def chunk(kind, data):
            body = kind + data
            return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

        ihdr = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0)
        return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
                chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


ORANGE, BLUE, GREEN, RED, YELLOW = (235, 150, 60), (90, 150, 235), (90, 190, 110), (220, 70,
                                                                                   60), (230, 210,
                                                                                         80)


def sculpt(c):
    c.rect(14, 70, 113, 76, DIM)
    c.disc(64, 70, 26, ORANGE, top_only=True)
    c.arrow(64, 40, 64, 18, INK)


def paint(c):
    c.line(30, 72, 78, 24, 7, (170, 120, 70))
    c.triangle((78, 14), (92, 28), (70, 40), DIM)
    c.disc(92, 64, 13, RED)
    c.disc(70, 74, 7, BLUE)


def drag(c):
    c.disc(64, 46, 9, ORANGE)
    c.arrow(64, 46, 64, 12, INK)
    c.arrow(64, 46, 64, 80, INK)
    c.arrow(64, 46, 30, 46, INK)
    c.arrow(64, 46, 98, 46, INK)


def pipes(c):
    for i in range(9):
        x = 20 + i * 11
        y = 46 + (18 if i % 4 == 1 else -18 if i % 4 == 3 else 0)
        c.disc(x, y, 8, GREEN)


def landscape(c):
    c.triangle((8, 78), (56, 20), (100, 78), (120, 110, 90))
    c.triangle((56, 78), (90, 36), (124, 78), (100, 140, 90))
    c.triangle((46, 32), (56, 20), (66, 32), INK)
    c.arrow(22, 36, 22, 12, INK)


def cube(c):
    c.rect(40, 30, 84, 74, BLUE)
    c.triangle((40, 30), (54, 16), (98, 16), (140, 180, 240))
    c.triangle((40, 30), (98, 16), (84, 30), (140, 180, 240))
    c.triangle((84, 30), (98, 16), (98, 60), (60, 100, 180))
    c.triangle((84, 30), (98, 60), (84, 74), (60, 100, 180))


def sphere(c):
    c.disc(64, 46, 32, BLUE)
    c.disc(54, 36, 10, (140, 180, 240))


def cylinder(c):
    c.rect(38, 24, 90, 68, BLUE)
    c.ellipse(64, 68, 26, 9, BLUE)
    c.ellipse(64, 24, 26, 9, (140, 180, 240))


def cone(c):
    c.ellipse(64, 72, 30, 9, BLUE)
    c.triangle((34, 72), (64, 12), (94, 72), BLUE)
    c.triangle((64, 12), (50, 60), (40, 72), (140, 180, 240))


def pyramid(c):
    c.triangle((24, 74), (64, 12), (78, 82), (140, 180, 240))
    c.triangle((78, 82), (64, 12), (106, 66), (60, 100, 180))


def undo(c):
    c.ring(64, 52, 28, 6, INK)
    c.rect(64, 52, 100, 84, BACKGROUND)
    c.triangle((22, 52), (50, 52), (36, 70), INK)


def redo(c):
    c.ring(64, 52, 28, 6, INK)
    c.rect(28, 52, 64, 84, BACKGROUND)
    c.triangle((78, 52), (106, 52), (92, 70), INK)


def grab(c):
    c.rect(60, 34, 98, 72, BLUE)
    c.line(14, 16, 60, 40, 4, YELLOW)
    c.ring(74, 50, 9, 3, INK)


def duplicate(c):
    c.rect(22, 28, 60, 66, BLUE)
    c.rect(68, 28, 106, 66, (140, 180, 240))
    c.arrow(46, 80, 84, 80, INK)


def delete(c):
    c.rect(38, 22, 90, 74, BLUE)
    c.line(30, 14, 98, 82, 8, RED)
    c.line(98, 14, 30, 82, 8, RED)


def load(c):
    c.rect(30, 52, 98, 80, DIM)
    c.rect(38, 52, 90, 72, BACKGROUND)
    c.arrow(64, 10, 64, 52, GREEN)


PALETTE = [(194, 178, 128), (96, 140, 60), (128, 120, 110), (240, 240, 240), (210, 40, 40)]


def colour(c):
    for i, p in enumerate(PALETTE):
        c.rect(14 + i * 21, 30, 31 + i * 21, 62, p)


def colour_previous(c):
    colour(c)
    c.arrow(90, 78, 38, 78, INK)


def colour_next(c):
    colour(c)
    c.arrow(38, 78, 90, 78, INK)


# file name, icon, title (scale 2, at most 10 letters), gesture (scale 1, at most 21)
IMAGES = [
    ("sculpt", sculpt, "SCULPT", "TRIGGER: PULL OUT"),
    ("paint", paint, "PAINT", "TRIGGER: PAINT"),
    ("drag", drag, "DRAG", "HOLD TRIGGER, MOVE"),
    ("pipes", pipes, "PIPES", "HOLD TRIGGER: DRAW"),
    ("landscape", landscape, "LANDSCAPE", "PULL OUT: RAISE"),
    ("cube", cube, "CUBE", "NEW BLOB: SCULPT IT"),
    ("sphere", sphere, "SPHERE", "NEW BLOB: SCULPT IT"),
    ("cylinder", cylinder, "CYLINDER", "NEW BLOB: SCULPT IT"),
    ("cone", cone, "CONE", "NEW BLOB: SCULPT IT"),
    ("pyramid", pyramid, "PYRAMID", "NEW BLOB: SCULPT IT"),
    ("undo", undo, "UNDO", "TRIGGER: UNDO"),
    ("redo", redo, "REDO", "TRIGGER: REDO"),
    ("grab", grab, "GRAB", "POINT, HOLD TRIGGER"),
    ("duplicate", duplicate, "DUPLICATE", "COPY TO THE RIGHT"),
    ("delete", delete, "DELETE", "REMOVES THE OBJECT"),
    ("load", load, "LOAD", "A SAVED MESH"),
    ("colour", colour, "COLOUR", "TRIGGER: PAINT"),
    ("colour_previous", colour_previous, "< COLOUR", "TRIGGER: PAINT"),
    ("colour_next", colour_next, "COLOUR >", "TRIGGER: PAINT"),
]


def draw(icon, title, gesture):
    c = Canvas()
    icon(c)
    c.text(title, 92, 2, INK)
    c.text(gesture, 114, 1, DIM)
    return c.png()


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "help")
    check = "--check" in sys.argv[1:]
    stale = []
    for name, icon, title, gesture in IMAGES:
        assert len(title) <= 10 and len(gesture) <= 21, name
        data = draw(icon, title, gesture)
        path = os.path.join(root, name + ".png")
        if check:
            with open(path, "rb") as f:
                if f.read() != data:
                    stale.append(path)
        else:
            with open(path, "wb") as f:
                f.write(data)
    if stale:
        print("help images differ from scripts/help_images.py:", *stale, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
