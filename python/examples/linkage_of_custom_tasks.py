"""What a task constrains (paper eq. 8): the virtual linkage of tasks written as dicts.

    .venv/bin/python python/examples/linkage_of_custom_tasks.py
"""
import numpy as np

import primservo

CAMERA = {"px": 800, "py": 800, "u0": 320, "v0": 240, "width": 640, "height": 480}
SCENES = {
    "a point": [{"type": "point", "position": [0, 0, 0]}],
    "a line": [{"type": "line", "point": [0, 0, 0], "direction": [1, 0, 0]}],
    "two crossing lines": [{"type": "line", "point": [0, 0, 0], "direction": [1, 0, 0]},
                           {"type": "line", "point": [0, 0, 0], "direction": [0, 1, 0]}],
    "a cylinder": [{"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0], "radius": 0.04, "length": 2.0}],
    "a sphere": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.02}],
    "a cylinder and a sphere on its axis": [
        {"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0], "radius": 0.04, "length": 2.0},
        {"type": "sphere", "center": [0, 0.1, 0], "radius": 0.02}],
}

for title, scene in SCENES.items():
    task = primservo.Task.from_dict({"name": title, "camera": CAMERA, "scene": scene,
                                     "pose": {"desired": [0, 0, 1, 0, 0, 0]}})
    linkage = primservo.linkage_of_task(task)
    print(f"{title}: {linkage.name} (rank {linkage.rank} of {len(linkage.feature_names)} features)")
    for motion in linkage.free_motions:
        print(f"    free: {motion}")
    assert np.allclose(linkage.L @ linkage.kernel, 0, atol=1e-9)  # Ker L, eq. (8)
