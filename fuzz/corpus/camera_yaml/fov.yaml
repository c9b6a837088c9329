model: fov
width: 1280
height: 960
fx: 608.8
fy: 607.6
cx: 632.5
cy: 549.1
w: 0.998
