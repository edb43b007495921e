"""Reading a ViSP camera XML file (``camera: {xml: FILE, name: Camera, width: W, height: H}``)
into the intrinsics the harness uses (px, py, u0, v0, width, height).

Same choice as primservo's task reader: the camera called ``name`` (default ``Camera``) whose
``image_width``/``image_height`` match the task's (a camera without a size matches any); its
``perspectiveProjWithDistortion`` model when it has one, else ``perspectiveProjWithoutDistortion``.
Errors are one line naming the file and the key (``TaskError`` from the caller's module).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

MODELS = ("perspectiveProjWithDistortion", "perspectiveProjWithoutDistortion")


def _number(node, tag, file, key):
    el = node.find(tag)
    if el is None or el.text is None:
        raise ValueError(f"{key}: {file}: no <{tag}> in the camera model")
    try:
        return float(el.text)
    except ValueError as exc:
        raise ValueError(f"{key}: {file}: <{tag}> {el.text.strip()!r} is not a number") from exc


def _size_matches(cam, width, height):
    w, h = cam.findtext("image_width"), cam.findtext("image_height")
    if w is None or h is None:
        return True
    try:
        return (int(float(w)), int(float(h))) == (int(width), int(height)) or int(float(w)) == 0
    except ValueError:
        return False


def read_camera_xml(file, name="Camera", width=640, height=480, key="camera.xml"):
    """dict(px, py, u0, v0, width, height) of camera ``name`` in ``file``; ValueError (one line
    naming the key and file) when the file, the camera or its parameters are missing."""
    file = Path(file)
    try:
        root = ET.parse(file).getroot()
    except FileNotFoundError as exc:
        raise ValueError(f"{key}: no such file: {file}") from exc
    except ET.ParseError as exc:
        raise ValueError(f"{key}: {file}: not valid XML ({exc})") from exc
    for cam in root.iter("camera"):
        if (cam.findtext("name") or "").strip() != name or not _size_matches(cam, width, height):
            continue
        models = {(m.findtext("type") or "").strip(): m for m in cam.findall("model")}
        for model in MODELS:
            if model in models:
                m = models[model]
                return dict(px=_number(m, "px", file, key), py=_number(m, "py", file, key),
                            u0=_number(m, "u0", file, key), v0=_number(m, "v0", file, key),
                            width=int(width), height=int(height))
        raise ValueError(f"{key}: {file}: camera '{name}' has no perspective model")
    raise ValueError(f"camera.name: camera '{name}' of size {width}x{height} not found in {file}")
