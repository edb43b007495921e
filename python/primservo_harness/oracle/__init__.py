"""Independent geometry from the paper: SE(3), features and interaction matrices,
task function and secondary cost, kernel and virtual linkage."""
from . import features, linkage, scene, se3, task  # noqa: F401
