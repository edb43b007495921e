"""One IBVS step of Corke's Machine Vision Toolbox for Python (RVC3): project
four points, build the point interaction matrix, pseudo-invert, update the
pose — the reference `make bench` sets primservo's geometric mode against.
Prints one JSON object; exits 1 when the toolbox is not installed
(pip install machinevision-toolbox-python)."""
import json
import statistics
import sys
import time

try:
    from machinevisiontoolbox import IBVS, CentralCamera
    from spatialmath import SE3
except ImportError:
    sys.exit(1)

camera = CentralCamera.Default(pose=SE3.Trans(1, 1, -2))
P = __import__("numpy").array([[-1, 1, 1, -1], [-1, -1, 1, 1], [0, 0, 0, 0]]) * 0.25
pd = 200 * __import__("numpy").array([[-1, -1, 1, 1], [-1, 1, 1, -1]]) + __import__("numpy").c_[camera.pp]
ibvs = IBVS(camera, P=P, p_d=pd, graphics=False)
ibvs.init()
times = []
for k in range(300):
    start = time.process_time()
    ibvs.step(k)
    times.append(time.process_time() - start)
step = statistics.median(times)
print(json.dumps({"step_us": 1e6 * step, "steps_per_s": 1 / step, "features": 8}))
