#!/usr/bin/env python3
"""Writes captures/pipe_edit.track: pipes drawn and then edited with every pipe tool.

The person stands in the middle of the room (eyes at (0, 1.7, 0.3)) and picks every tool
by look-and-point, as in scene_session: the wand held on the line from the eyes to the
tool model, the trigger pulled. A pipe tool arms one edit: the next trigger press, with
the hand at a pipe, edits the pipe nearest the hand (docs/controls.md "Pipe editing").

  1. the snake modeller (right shelf): a new pipes object
  2. three pipes drawn across, at 1.0, 1.2 and 1.4 m (drawing radius 2.5 cm)
  3. cut (right shelf, bottom): the middle pipe cut in two at x = 0
  4. shorten (right shelf, bottom): the low pipe shortened from its right end to x = 0.15
  5. cursor up twice: drawing radius 3.9 cm; segment radius (left shelf, bottom): the
     rings of the low pipe within the cursor (15 cm) of x = -0.1 get it
  6. cursor down four times: 1.6 cm; pipe radius (left shelf, bottom): the whole top pipe
  7. delete (right shelf, bottom): the top pipe deleted; undo brings it back, redo
     deletes it again
  8. the left part of the cut pipe extended from its new end, upwards
The session ends with four pipe ids: the low pipe (shortened, a thick middle), the cut
pipe's two parts (the left one extended) and the deleted top pipe's empty entry.
"""

import math

EYE = (0.0, 1.7, 0.3)
SHELF_X = 1.35
TIER_Y = (1.07, 1.45, 0.47)
REACH = 0.45  # the hand on the eye line, this far from the eyes
Z = -0.1      # the pipes' plane


def tool(side, slot, tier):
    x = -SHELF_X if side == "L" else SHELF_X
    return (x, TIER_Y[tier], -1.05 + 0.45 * slot)


def on_line(target, reach=REACH):
    d = [t - e for t, e in zip(target, EYE)]
    n = math.sqrt(sum(c * c for c in d))
    return tuple(e + reach * c / n for e, c in zip(EYE, d))


lines = []
triggers = []
buttons = []
t = [0.0]
hand = [(0.15, 1.3, 0.1)]


def move(to, dur=1.8, ypr=(0.0, -20.0, 0.0)):
    t[0] += dur
    hand[0] = to
    lines.append((t[0], to, ypr, True))


def hold(dur, ypr=(0.0, -20.0, 0.0)):
    t[0] += dur
    lines.append((t[0], hand[0], ypr, False))


def click(target, ypr=(0.0, -20.0, 0.0)):
    """Points at `target` along the eye line and pulls the trigger once."""
    move(on_line(target), 1.8, ypr)
    start = t[0]
    hold(1.6, ypr)
    triggers.extend([(start + 0.9, 0), (start + 1.0, 1), (start + 1.3, 1), (start + 1.4, 0)])


def stroke(points, ypr=(0.0, -30.0, 0.0), step=1.0):
    """Goes to points[0], presses, moves through the rest, releases."""
    move(points[0], 1.8, ypr)
    hold(0.6, ypr)
    press = t[0] - 0.1
    for p in points[1:]:
        move(p, step, ypr)
    hold(0.6, ypr)
    triggers.extend([(press - 0.1, 0), (press, 1), (t[0] - 0.4, 1), (t[0] - 0.3, 0)])


def button(name, times=1):
    for _ in range(times):
        hold(0.5)
        buttons.append((t[0] - 0.4, "press", name))
        buttons.append((t[0] - 0.2, "release", name))


def across(y, x0=-0.4, x1=0.4, n=4):
    return [(x0 + (x1 - x0) * i / n, y, Z) for i in range(n + 1)]


RIGHT, LEFT, LOW = (-70.0, -20.0, 0.0), (70.0, -20.0, 0.0), (-60.0, -40.0, 0.0)
# 1. the snake modeller
click(tool("R", 0, 0), RIGHT)
# 2. three pipes (low, middle, top)
for y in (1.0, 1.2, 1.4):
    stroke(across(y))
# 3. cut the middle pipe at x = 0
click(tool("R", 4, 2), LOW)
stroke([(0.0, 1.2, Z)])
# 4. shorten the low pipe from its right end to x = 0.15
click(tool("R", 5, 2), LOW)
stroke([(0.15, 1.0, Z)])
# 5. a thicker drawing radius; the low pipe's rings near x = -0.1 get it
button("cursor_up", 2)
click(tool("L", 5, 2), (60.0, -40.0, 0.0))
stroke([(-0.1, 1.0, Z)])
# 6. a thinner drawing radius; the whole top pipe gets it
button("cursor_down", 4)
click(tool("L", 0, 2), (60.0, -40.0, 0.0))
stroke([(0.1, 1.4, Z)])
# 7. delete the top pipe; undo, redo
click(tool("R", 3, 2), LOW)
stroke([(-0.2, 1.4, Z)])
click(tool("L", 1, 2), (60.0, -40.0, 0.0))
click(tool("L", 2, 2), (60.0, -40.0, 0.0))
# 8. the cut pipe's left part extended upwards from its new end
stroke([(-0.05, 1.2, Z), (-0.02, 1.3, Z), (0.05, 1.33, Z)], (0.0, -30.0, 0.0), 0.8)
move((0.15, 1.3, 0.1), 1.8)
hold(3.0)

print("imc-tracksim-script 1")
for line in __doc__.strip().splitlines()[2:]:
    print(("# " + line).rstrip())
print(f"# Written by captures/pipe_edit.py. {t[0]:.0f} s.")
print("seed 20261219")
print("noise tremor 2 tracking 1.5")
print("drop glasses 0.01")
print("drop joystick 0.005")
print("drop reply 0.004")
print()
print("glasses   0.00 pos  0.000  1.700  0.300 ypr    0.0 -15.0 0 smooth")
print(f"glasses {t[0]:6.2f} pos  0.000  1.700  0.300 ypr    0.0 -15.0 0 smooth")
print()
print("joystick   0.00 pos  0.150  1.300  0.100 ypr    0.0 -20.0 0 smooth")
for when, p, ypr, smooth in lines:
    print(f"joystick {when:6.2f} pos {p[0]:6.3f} {p[1]:6.3f} {p[2]:6.3f} "
          f"ypr {ypr[0]:6.1f} {ypr[1]:6.1f} {ypr[2]:.0f}" + (" smooth" if smooth else ""))
print()
for when, v in triggers:
    print(f"trigger {when:6.2f} {v:g}")
print()
for when, verb, name in buttons:
    print(f"{verb:<9} {when:6.2f} {name}")
