"""A tracksim script of one person picking tools by look-and-point (captures/*.py).

The person stands in the middle of the room, eyes at EYE; a tool is picked by holding the
wand on the line from the eyes to the tool model and pulling the trigger. A Script keeps
the wand's path, the trigger and the buttons as they are added, and writes them as an
imc-tracksim script (docs/tracksim_script.md) with the generator's docstring as comment.
"""

import math

EYE = (0.0, 1.7, 0.3)
SHELF_X = 1.35
TIER_Y = (1.07, 1.45, 0.47)
REACH = 0.45  # the hand on the eye line, this far from the eyes


def tool(side, slot, tier):
    x = -SHELF_X if side == "L" else SHELF_X
    return (x, TIER_Y[tier], -1.05 + 0.45 * slot)


def on_line(target, reach=REACH):
    d = [t - e for t, e in zip(target, EYE)]
    n = math.sqrt(sum(c * c for c in d))
    return tuple(e + reach * c / n for e, c in zip(EYE, d))


class Script:
    def __init__(self):
        self.lines = []
        self.triggers = []
        self.buttons = []
        self.t = 0.0
        self.hand = (0.15, 1.3, 0.1)

    def move(self, to, dur=1.8, ypr=(0.0, -20.0, 0.0)):
        self.t += dur
        self.hand = to
        self.lines.append((self.t, to, ypr, True))

    def hold(self, dur, ypr=(0.0, -20.0, 0.0)):
        self.t += dur
        self.lines.append((self.t, self.hand, ypr, False))

    def click(self, target, ypr=(0.0, -20.0, 0.0)):
        """Points at `target` along the eye line and pulls the trigger once."""
        self.move(on_line(target), 1.8, ypr)
        start = self.t
        self.hold(1.6, ypr)
        self.triggers.extend([(start + 0.9, 0), (start + 1.0, 1), (start + 1.3, 1),
                              (start + 1.4, 0)])

    def stroke(self, points, value=1.0, ypr=(0.0, -30.0, 0.0), step=1.0):
        """Goes to points[0], presses, moves through the rest, releases."""
        self.move(points[0], 1.8, ypr)
        self.hold(0.6, ypr)
        press = self.t - 0.1
        for p in points[1:]:
            self.move(p, step, ypr)
        self.hold(0.6, ypr)
        self.triggers.extend([(press - 0.1, 0), (press, value), (self.t - 0.4, value),
                              (self.t - 0.3, 0)])

    def button(self, name, times=1):
        for _ in range(times):
            self.hold(0.5)
            self.buttons.append((self.t - 0.4, "press", name))
            self.buttons.append((self.t - 0.2, "release", name))

    def write(self, doc, generator, seed):
        print("imc-tracksim-script 1")
        for line in doc.strip().splitlines()[2:]:
            print(("# " + line).rstrip())
        print(f"# Written by captures/{generator}. {self.t:.0f} s.")
        print(f"seed {seed}")
        print("noise tremor 2 tracking 1.5")
        print("drop glasses 0.01")
        print("drop joystick 0.005")
        print("drop reply 0.004")
        print()
        print("glasses   0.00 pos  0.000  1.700  0.300 ypr    0.0 -15.0 0 smooth")
        print(f"glasses {self.t:6.2f} pos  0.000  1.700  0.300 ypr    0.0 -15.0 0 smooth")
        print()
        print("joystick   0.00 pos  0.150  1.300  0.100 ypr    0.0 -20.0 0 smooth")
        for when, p, ypr, smooth in self.lines:
            print(f"joystick {when:6.2f} pos {p[0]:6.3f} {p[1]:6.3f} {p[2]:6.3f} "
                  f"ypr {ypr[0]:6.1f} {ypr[1]:6.1f} {ypr[2]:.0f}" + (" smooth" if smooth else ""))
        print()
        for when, v in self.triggers:
            print(f"trigger {when:6.2f} {v:g}")
        if self.buttons:
            print()
            for when, verb, name in self.buttons:
                print(f"{verb:<9} {when:6.2f} {name}")
