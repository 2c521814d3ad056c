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

from look_and_point import Script, tool

Z = -0.1  # the pipes' plane
s = Script()
move, hold, click, stroke, button = s.move, s.hold, s.click, s.stroke, s.button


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
stroke([(-0.05, 1.2, Z), (-0.02, 1.3, Z), (0.05, 1.33, Z)], ypr=(0.0, -30.0, 0.0), step=0.8)
move((0.15, 1.3, 0.1), 1.8)
hold(3.0)

s.write(__doc__, "pipe_edit.py", 20261219)
