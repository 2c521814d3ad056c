#!/usr/bin/env python3
"""Writes captures/blob_animal.track, the motion script of the blob_animal session
(captures/README.md), from the edits listed below. Each edit is where the person stands
(the glasses), the point of the mesh it works on and what the hand does there; the
helpers turn that into glasses and joystick waypoints, button presses and trigger keys
in the imc-tracksim script format (docs/tracksim_script.md). The master picks the
vertex on the line from the eyes through the wand (master/master_core.cpp), so the hand
comes to rest on that line a few centimetres short of the point, holds still, then
drags. After an edit here:

    captures/blob_animal.py > captures/blob_animal.track   # then captures/generate
"""
import math

HEADER = """imc-tracksim-script 1
# Blob sculpting: a person picks the sphere from the right shelf and, with the
# trigger in drag mode and the cursor size buttons, stretches it into a long body,
# drags a neck and head up on the right, crouches for the two near legs and walks
# behind it for the two far ones, fills out the head with the pull-out button, pulls
# a snout, two ears and a tail, then takes "snow" (black on a blob) from the left
# shelf for two small eyes and red for the nose tip, walks around it and steps back
# to the rear of the room to look. Quality edge length 2.5 cm (blob_animal.toml).
# Wand tremor and tracking noise of a few millimetres, rare dropped replies and a
# short occlusion of the glasses. Written by captures/blob_animal.py: for each edit
# the hand comes to rest on the line from the eyes to the point it picks (the master
# picks along that line), holds, then drags.
seed 20260201
noise tremor 2 tracking 1.5
drop glasses 0.01
drop joystick 0.005
drop reply 0.004
"""

G=[]; J=[]; B=[]; T=[]  # glasses, joystick, button and trigger lines
NOTES=[]
def note(t,text): NOTES.append((t,text))
def f(x): return f"{x:7.3f}"
def ypr_to(e, t):
    d=[t[i]-e[i] for i in range(3)]
    yaw=math.degrees(math.atan2(-d[0], -d[2]))+0.0; h=math.hypot(d[0],d[2])
    pitch=math.degrees(math.atan2(d[1], h))
    return round(yaw,1), round(pitch,1)
last_yaw=[0.0]
def unwrap(y):
    while y-last_yaw[0]>180: y-=360
    while y-last_yaw[0]<-180: y+=360
    last_yaw[0]=y; return y
def glasses(t, e, look, mode="smooth"):
    y,p=ypr_to(e,look); y=unwrap(y)+0.0
    G.append(f"glasses {t:6.2f} pos {f(e[0])} {f(e[1])} {f(e[2])} ypr {y:7.1f} {p:6.1f} 0 {mode}".rstrip())
    return y,p
def joy(t, h, yp, mode="smooth"):
    # the wand points where the head looks, a little lower
    J.append(f"joystick {t:6.2f} pos {f(h[0])} {f(h[1])} {f(h[2])} ypr {yp[0]:7.1f} {yp[1]-8:6.1f} 0 {mode}".rstrip())
def press(t, b, dur=0.15):
    B.append(f"press   {t:6.2f} {b}"); B.append(f"release {t+dur:6.2f} {b}")
def trig(t, v): T.append(f"trigger {t:6.2f} {v}")
def add(a,b,s=1.0): return [a[i]+s*b[i] for i in range(3)]
def sub(a,b): return [a[i]-b[i] for i in range(3)]
def norm(a):
    l=math.sqrt(sum(x*x for x in a)); return [x/l for x in a]
def aim(eye, target, gap=0.09):
    return add(target, norm(sub(eye,target)), gap)

def drag(t, eye, target, disp, dur=1.8, walk=1.6, value=1, gap=0.09):
    """walk to eye, put the hand on the eye line just short of target, pull the trigger,
    move the hand by disp over dur, let go, take the hand back a little."""
    yp=glasses(t+walk, eye, target)
    h=aim(eye,target,gap)
    joy(t+walk+0.2, h, yp)
    joy(t+walk+0.6, add(h,[0.002,-0.002,0.001]), yp, "")
    t0=t+walk+0.6
    trig(t0,0); trig(t0+0.15,value)
    h2=add(h,disp)
    joy(t0+0.2, add(h,[0.002,-0.002,0.001]), yp, "")
    joy(t0+0.2+dur, h2, yp)
    joy(t0+0.5+dur, add(h2,[-0.002,0.002,0.0]), yp, "")
    trig(t0+0.4+dur,value); trig(t0+0.55+dur,0)
    glasses(t0+0.7+dur, eye, target, "")
    back=add(h2, norm(sub(eye,h2)), 0.12)
    joy(t0+1.1+dur, back, yp)
    return t0+1.1+dur

def sculpt(t, eye, target, hold, walk=1.6, gap=0.07, button="pull_out"):
    """walk to eye, hand on the eye line just short of target, hold the pull-out (or
    push-in) button for hold seconds."""
    yp=glasses(t+walk, eye, target)
    h=aim(eye,target,gap)
    joy(t+walk+0.2, h, yp)
    t0=t+walk+0.5
    joy(t0, add(h,[0.002,-0.002,0.001]), yp, "")
    press(t0, button, hold)
    # the hand follows the growing bump a little
    joy(t0+hold, add(h, norm(sub(eye,target)), 0.05 if button=="pull_out" else -0.05), yp)
    glasses(t0+hold+0.2, eye, target, "")
    back=add(h, norm(sub(eye,h)), 0.1)
    joy(t0+hold+0.6, back, yp)
    return t0+hold+0.6

def tool(t, eye, pos, walk=1.6):
    """walk to eye and click the shelf tool at pos (master/tool_layout.cpp) with the trigger."""
    yp=glasses(t+walk, eye, pos)
    near=add(pos, norm(sub(eye,pos)), 0.25)
    joy(t+walk-0.3, near, yp)
    inward = 1.0 if pos[0] < 0 else -1.0  # 2 cm in front of the tool, towards the room
    joy(t+walk+0.2, [pos[0]+0.02*inward, pos[1], pos[2]], yp)
    joy(t+walk+0.9, [pos[0]+0.025*inward, pos[1]+0.004, pos[2]+0.004], yp, "")
    t0=t+walk+0.5
    trig(t0,0); trig(t0+0.15,1); trig(t0+0.3,1); trig(t0+0.45,0)
    glasses(t+walk+1.0, eye, pos, "")
    joy(t+walk+1.4, near, yp)
    return t+walk+1.4

def buttons(t, b, n, gap=0.4):
    """n clicks of a cursor size button: the radius times or divided by 1.25 each."""
    for i in range(n): press(t+i*gap, b)
    return t+n*gap

# ---- the session ----
t=0.0
C=[0.0,1.1,-0.3]
SHELF_SPHERE=[1.35,1.07,0.30]; SNOW=[-1.35,1.45,0.30]; RED=[-1.35,1.45,0.75]; DRAG=[-1.35,1.07,1.20]
note(t, 'standing in front; picks the blob sphere from the right shelf (x = +1.35 m)')
# start: standing in front, adopting the wand
glasses(0.0,[0.0,1.70,0.55],C,""); joy(0.0,[0.2,1.3,0.3],(0,-20),"")
press(0.5,"cursor_up",0.2)                       # 0.15 -> 0.1875
t=tool(1.5,[0.85,1.70,0.30],SHELF_SPHERE)         # the blob modeller sphere
glasses(t+0.8,[0.1,1.65,0.55],C)
t=buttons(t+0.4,"cursor_up",5)                   # -> 0.572 m: a big cursor for the body
note(t, 'cursor up to 0.57 m; drags both ends of the sphere out into a long body')
# the body: stretch both sides
t=drag(t,[0.85,1.30,0.05],[0.30,1.10,-0.30],[0.15,0.0,0.02])
glasses(t+1.1,[0.0,1.45,0.50],C)
t=drag(t,[-0.85,1.30,0.05],[-0.30,1.10,-0.30],[-0.13,0.0,0.02],walk=2.2)
t=buttons(t,"cursor_down",1)                    # -> 0.458
note(t, 'cursor 0.46 m; a flatter back: push-in button from above')
t=sculpt(t,[0.05,1.95,0.15],[0.0,1.40,-0.30],2.0,walk=2.0,button="push_in")
t=buttons(t,"cursor_down",3)                    # -> 0.234
note(t, 'cursor 0.23 m; drags a neck and head up and out on the right')
# the head: neck and head up and out on the right
t=drag(t,[0.75,1.65,0.05],[0.30,1.32,-0.30],[0.17,0.25,0.0],walk=2.0)
t=buttons(t,"cursor_down",1)                    # -> 0.1875
note(t, 'cursor 0.19 m; crouching, drags the two near legs down')
# near legs, crouching
t=drag(t,[0.45,1.05,0.40],[0.25,0.92,-0.17],[0.03,-0.27,0.02],walk=2.0)
t=drag(t,[-0.45,1.05,0.40],[-0.25,0.92,-0.17],[-0.03,-0.27,0.02])
note(t, 'walks round behind it for the two far legs')
# far legs from behind
glasses(t+1.5,[-1.0,1.25,-0.30],C)
t=drag(t,[-0.45,1.05,-1.00],[-0.13,0.90,-0.44],[-0.02,-0.29,-0.02],walk=3.0)
t=drag(t,[0.45,1.05,-1.00],[0.13,0.90,-0.44],[0.02,-0.29,-0.02])
t=buttons(t,"cursor_down",1)                    # -> 0.15
note(t, 'cursor 0.15 m; fills out the head with the pull-out button')
# fill the head out with the sculpt button
t=sculpt(t,[0.95,1.75,-0.30],[0.47,1.55,-0.30],2.0,walk=2.4)
note(t, 'drags the snout out')
# the snout
t=drag(t,[1.0,1.55,-0.05],[0.55,1.50,-0.30],[0.16,-0.04,0.0])
t=buttons(t,"cursor_down",2)                    # -> 0.096
note(t, 'cursor 0.10 m; pulls two ears out of the top of the head (pull-out button)')
# ears: pull out on top of the head
t=sculpt(t,[0.75,1.95,-0.75],[0.42,1.58,-0.41],2.5,walk=2.0)
t=sculpt(t,[0.75,1.95,0.15],[0.42,1.58,-0.19],2.5,walk=2.0)
t=buttons(t,"cursor_down",1)                    # -> 0.077
note(t, 'cursor 0.08 m; drags a tail up from the left end')
# the tail
t=drag(t,[-0.95,1.40,0.05],[-0.44,1.16,-0.30],[-0.12,0.14,0.0],walk=2.0)
note(t, 'takes snow (black on a blob) from the left shelf; cursor 0.05 m; paints an eye on each side of the head')
# eyes: snow (black on a blob) from the left shelf, small cursor
t=tool(t,[-0.85,1.70,0.30],SNOW,walk=2.0)
t=buttons(t,"cursor_down",2)                    # -> 0.049
HEAD=[0.52,1.50,-0.30]
t=drag(t,add(HEAD,norm([0.45,0.15,1.0]),0.7),HEAD,[0,0,0],dur=1.2,value=0.9,walk=2.4,gap=0.24)
glasses(t+1.2,[1.05,1.60,-0.30],C)
t=drag(t,add(HEAD,norm([0.45,0.15,-1.0]),0.7),HEAD,[0,0,0],dur=1.2,value=0.9,walk=2.4,gap=0.24)
note(t, 'takes red from the left shelf; cursor 0.08 m; paints the nose tip')
# a red nose tip
glasses(t+1.0,[1.0,1.60,-0.30],C)
glasses(t+2.0,[0.6,1.70,0.70],C)
t=tool(t,[-0.85,1.70,0.75],RED,walk=3.6)
t=buttons(t,"cursor_up",2)                      # -> 0.077
t=drag(t,[1.00,1.52,-0.10],[0.74,1.46,-0.30],[0,0,0],dur=0.8,value=0.9,walk=2.4)
note(t, 'walks round to look: its face from the right, the front-right corner (114 s), then the back of the room')
# walk around it and look: its face from the right, the front-right corner, then step back and crouch in front of it
glasses(t+2.5,[1.00,1.00,-0.30],[0.3,1.2,-0.30]); joy(t+2.5,[0.80,0.95,-0.05],(90,-20))
glasses(t+4.0,[1.00,1.00,-0.30],[0.3,1.2,-0.30],""); joy(t+4.0,[0.80,0.95,-0.05],(90,-20),"")
SIDE=t+3.8
glasses(t+6.0,[0.95,1.10,1.25],[0.1,1.2,-0.30]); joy(t+6.0,[0.75,0.95,1.0],(40,-20))
glasses(t+7.5,[0.95,1.10,1.25],[0.1,1.2,-0.30],""); joy(t+7.5,[0.75,0.95,1.0],(40,-20),"")
CORNER=t+7.3
glasses(t+10.5,[0.0,1.35,1.45],[0,1.15,-0.30]); joy(t+10.5,[0.2,0.95,1.15],(0,-20))
END=t+12.0
EXTRA=["# The glasses are occluded for a moment while walking round the front.", f"hide glasses {13.0:.1f} {13.4:.1f}", f"# The last waypoint is at {END-1.5:.1f} s; captures/generate records {math.ceil(END):d} s."]

# ---- the script ----

out=[HEADER.rstrip(), "", "# What happens when (seconds):"]+[f"#  {t:5.1f}  {x}" for t,x in NOTES]+[""]
out+=G; out.append(""); out+=J; out.append("")
ev=sorted(B+T, key=lambda s: float(s.split()[1]))
out+=ev; out.append("")
out+=EXTRA
print("\n".join(out))
