model: radtan
width: 640
height: 480
fx: 500
fy: 500
cx: 320
cy: 240
distortion: [-0.1, 0.01, 0, 0]
