#!/usr/bin/env python3
"""Writes captures/scene_session.track: a small scene built in scene mode.

The person stands in the middle of the room (eyes at (0, 1.7, 0.3)) and picks every tool
by look-and-point, as in point_select: the wand held on the line from the eyes to the
tool model, the trigger pulled. Each step below is (what, where the hand goes, the
trigger). Objects are picked the same way (the grab tool's ray) and moved with the wand.

  1. the sphere (right shelf): the start landscape stays, the sphere is a new object
  2. paint mode, red; a paint stroke on the sphere's front
  3. the grab tool; the sphere grabbed and carried 0.45 m to the left, turned 30 degrees
  4. the cube: a new object where the sphere was; grass (paint mode); a stroke on it
  5. the snake modeller: a new pipes object; one pipe drawn in front of the cube
  6. duplicate (the pipes, 0.35 m to the right), then delete (the duplicate)
  7. the grab tool; the sphere picked again (now active) and lifted 10 cm
  8. drag mode; the sphere's top dragged up (re-edited in its own, turned frame)
  9. save; the saved mesh loaded from the first load slot: a new, imported object;
     grabbed and carried to the right
The session ends with the landscape, two painted blobs, the pipes and the loaded mesh.
"""

import math

from look_and_point import Script, on_line, tool

s = Script()
move, hold, click, stroke = s.move, s.hold, s.click, s.stroke


def grab(target, offset, reach, end_ypr, ypr=(0.0, -20.0, 0.0)):
    # (the target is where the object's surface is met, on the eye line)
    """Points at an object along the eye line, holds the trigger, carries it by `offset`."""
    start = on_line(target, reach)
    move(start, 1.8, ypr)
    hold(0.8, ypr)
    press = s.t - 0.2
    end = tuple(s + o for s, o in zip(start, offset))
    move(end, 2.0, end_ypr)
    hold(0.6, end_ypr)
    s.triggers.extend([(press - 0.1, 0), (press, 1), (s.t - 0.4, 1), (s.t - 0.3, 0)])


# 1. the sphere
click(tool("R", 3, 0), (-70.0, -20.0, 0.0))
# 2. paint mode, red, a stroke on the sphere's front (centre (0, 1.1, -0.3), r 0.3)
click(tool("L", 2, 0), (70.0, -20.0, 0.0))
click(tool("L", 4, 1), (70.0, -10.0, 0.0))
stroke([(0.0, 1.342, 0.121), (0.08, 1.33, 0.121), (0.12, 1.30, 0.121)], 0.8)
# 3. grab: the sphere carried 0.45 m to the left and turned 30 degrees about y (the wand
#    level, so the turn is about the vertical through the hand)
click(tool("R", 0, 2), (-60.0, -40.0, 0.0))
SPHERE = (0.0, 1.1, -0.3)
w0 = on_line(SPHERE, 0.4)
grab(SPHERE, (-0.45, 0.0, 0.0), 0.4, (30.0, 0.0, 0.0), (0.0, 0.0, 0.0))
a = math.radians(30.0)
rel = [c - w for c, w in zip(SPHERE, w0)]
turned = (rel[0] * math.cos(a) + rel[2] * math.sin(a), rel[1],
          -rel[0] * math.sin(a) + rel[2] * math.cos(a))
SPHERE = (w0[0] - 0.45 + turned[0], w0[1] + turned[1], w0[2] + turned[2])
# 4. the cube where the sphere was; grass; a stroke on its front
click(tool("R", 2, 0), (-70.0, -20.0, 0.0))
click(tool("L", 1, 1), (70.0, -10.0, 0.0))
stroke([(0.0, 1.35, 0.12), (-0.06, 1.33, 0.12), (-0.1, 1.31, 0.12)], 0.8)
# 5. the snake modeller; a pipe drawn in front of the cube, low
click(tool("R", 0, 0), (-70.0, -20.0, 0.0))
stroke([(-0.2, 0.75, 0.1), (-0.05, 0.78, 0.1), (0.1, 0.8, 0.1), (0.25, 0.8, 0.05)], 1.0,
       (0.0, -20.0, 0.0), 0.8)
# 6. duplicate the pipes, then delete the duplicate
click(tool("R", 1, 2), (-60.0, -40.0, 0.0))
click(tool("R", 2, 2), (-60.0, -40.0, 0.0))
# 7. grab the sphere again (where step 3 left it) and lift it by 10 cm
click(tool("R", 0, 2), (-60.0, -40.0, 0.0))
grab(SPHERE, (0.0, 0.1, 0.0), 0.4, (0.0, -20.0, 0.0))
# 8. drag mode; the sphere's top (10 cm higher now) dragged up 8 cm
click(tool("L", 5, 0), (70.0, -20.0, 0.0))
top = on_line((SPHERE[0], SPHERE[1] + 0.39, SPHERE[2]), 0.45)
stroke([top, (top[0], top[1] + 0.08, top[2])], 1.0, (0.0, -30.0, 0.0), 1.6)
# 9. save, load it back from the first slot (a new object at the room's centre),
#    and carry it to the right
click(tool("L", 3, 0), (70.0, -20.0, 0.0))
click(tool("R", 0, 1), (-70.0, -10.0, 0.0))
click(tool("R", 0, 2), (-60.0, -40.0, 0.0))
grab((0.55, 1.2, -0.9), (0.1, 0.1, 0.15), 0.45, (-20.0, -20.0, 0.0))
move((0.15, 1.3, 0.1), 1.8)
hold(3.0)

s.write(__doc__, "scene_session.py", 20261218)
