"""Real sequences as other cameras would record them: every frame degraded the same way (sensor
noise, a duller or darker response, JPEG compression, defocus, auto-exposure flicker), the
geometry untouched, so that the references made on the original frames still hold. What a
person's own camera adds to the recordings the trackers were tuned on.

``compare-trackers --degrade KIND:VALUE`` reads the real sequences through this:

========  =====================================================================
noise     Gaussian noise of this σ (grey levels), drawn anew for every frame
contrast  grey levels scaled by this factor about mid-grey (0.4: a duller camera)
gamma     a response curve 255 (g / 255) ^ γ (0.45: shadows lifted, 2.2: darkened)
jpeg      JPEG compression at this quality (1-100)
blur      defocus: a Gaussian blur of this σ (pixels)
hblur     motion blur along the rows: a box of this many pixels (a camera panning)
vblur     motion blur down the columns: a box of this many pixels (a camera tilting)
flicker   every frame's gain drawn in [1 − F, 1 + F] (an auto-exposure that hunts)
========  =====================================================================

The noise and the flicker are seeded (the frame number and a fixed seed): a table made twice
is the same.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from .resized import numbered_files
from .runner import HarnessError

STAMP = "degraded.yaml"  # what a folder was made from: remade when that changes
SEED = 2026
# kind: (the least and the largest value accepted, what the value is)
KINDS = {"noise": (0.0, 100.0, "σ in grey levels"), "contrast": (0.01, 10.0, "a factor about mid-grey"),
         "gamma": (0.05, 20.0, "the exponent"), "jpeg": (1.0, 100.0, "the quality"),
         "blur": (0.0, 50.0, "σ in pixels"), "hblur": (1.0, 99.0, "the box's length in pixels"),
         "vblur": (1.0, 99.0, "the box's length in pixels"), "flicker": (0.0, 0.99, "the gain's spread")}


@dataclass(frozen=True)
class Degradation:
    kind: str
    value: float

    @property
    def label(self):
        """As a table and a folder name carry it: 'noise 8', 'contrast 0.4'."""
        return f"{self.kind} {self.value:g}"

    @property
    def suffix(self):
        """'noise8', 'contrast0.4' (compare_<suffix>.md, runs_<suffix>/)."""
        return f"{self.kind}{self.value:g}"


def parse_degradation(text):
    """'noise:8' -> Degradation('noise', 8.0); HarnessError naming what is wrong."""
    kind, sep, value = str(text).partition(":")
    if not sep or kind not in KINDS:
        raise HarnessError(f"--degrade {text!r}: expected KIND:VALUE, KIND one of {', '.join(KINDS)}")
    try:
        number = float(value)
    except ValueError:
        raise HarnessError(f"--degrade {text!r}: {value!r} is not a number") from None
    low, high, meaning = KINDS[kind]
    if not (low <= number <= high):
        raise HarnessError(f"--degrade {text!r}: {kind}'s value ({meaning}) must lie in [{low:g}, {high:g}]")
    if kind in ("jpeg", "hblur", "vblur") and number != int(number):
        raise HarnessError(f"--degrade {text!r}: {kind}'s value ({meaning}) is a whole number")
    return Degradation(kind, number)


def degrade_image(image, degradation, frame):
    """One grey frame (uint8) as the degraded camera records it; `frame` seeds the noise and flicker."""
    import cv2

    kind, value = degradation.kind, degradation.value
    rng = np.random.default_rng([SEED, int(frame)])
    grey = image.astype(np.float64)
    if kind == "noise":
        grey = grey + rng.normal(0.0, value, grey.shape)
    elif kind == "contrast":
        grey = 127.5 + value * (grey - 127.5)
    elif kind == "gamma":
        grey = 255.0 * (grey / 255.0) ** value
    elif kind == "blur":
        if value > 0:
            grey = cv2.GaussianBlur(grey, (0, 0), value)
    elif kind in ("hblur", "vblur"):
        length = int(value)
        grey = cv2.blur(grey, (length, 1) if kind == "hblur" else (1, length))
    elif kind == "flicker":
        grey = grey * rng.uniform(1.0 - value, 1.0 + value)
    elif kind == "jpeg":
        ok, data = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, int(value)])
        if not ok:
            raise HarnessError("OpenCV could not encode a JPEG frame")
        grey = cv2.imdecode(data, cv2.IMREAD_GRAYSCALE).astype(np.float64)
    return np.clip(np.rint(grey), 0, 255).astype(np.uint8)


def degrade_sequence(images, degradation, folder):
    """Writes folder/<the same file names>, grey, degraded; returns their pattern. Nothing is redone
    when folder already holds this degradation of these files."""
    import cv2

    folder = Path(folder)
    files = numbered_files(str(images))
    if not files:
        raise HarnessError(f"{images}: no frames")
    made_from = {"images": str(images), "kind": degradation.kind, "value": float(degradation.value),
                 "seed": SEED, "frames": len(files)}
    pattern = str(folder / Path(str(images)).name)
    stamp = folder / STAMP
    if stamp.is_file() and yaml.safe_load(stamp.read_text()) == made_from:
        return pattern
    folder.mkdir(parents=True, exist_ok=True)
    for number, path in sorted(files.items()):
        image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        if image is None:
            raise HarnessError(f"{path}: not an image OpenCV reads")
        cv2.imwrite(pattern % number, degrade_image(image, degradation, number))
    stamp.write_text(yaml.safe_dump(made_from))
    return pattern
