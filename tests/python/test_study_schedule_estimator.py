"""Why the schedule study's segments failed (README, "Studies: what the shipped ones say"): with
the depth in L 25 % short, the paper's free motion is not free in the world and the image drifts
from the segment's first iteration on; the ∂ê1/∂t estimate (eq. 13) cancels the drift, but with
the α-β gains the spec first shipped (0.5, 0.1) only after the error has peaked above the
segments' 2e-3. The gains study_cylinder_schedule.yaml now sets hold it well below. The mean
speed over the segment stays 2.7 % high whatever the estimate's gains (the start's transient),
and comes within the 2 % with the spec's adaptive λ (4 near convergence: the trajectory cost's
position term pulls the speed back four times sooner).
Geometric mode (no rendering: the control law alone), a few hundredths of a second a run."""
import copy

import primservo
import pytest
import yaml

from helpers import SPECS

SPEC = yaml.safe_load((SPECS / "study_cylinder_schedule.yaml").read_text())
TASK = yaml.safe_load((SPECS.parents[2] / "data" / "tasks" / "cylinder.yaml").read_text())


def segment_peak(target_motion, depth_factor, gain=None):
    task = copy.deepcopy(TASK)
    if gain is not None:
        task["control"]["lambda"] = gain
    task["pose"]["initial"] = task["pose"]["desired"]       # the vision phase already done
    task["desired_depth"] = depth_factor * 1.0               # the cylinder's axis is 1 m ahead
    task["secondary"] = [{"axis": "vx", "velocity": 0.05, "from": 10, "to": 160}]
    task["control"]["iterations"] = 160
    task["control"]["target_motion"] = target_motion
    task["render"] = {"seed": 3, "feature_noise": 1e-4}
    result = primservo.simulate(task, geometric=True)
    vision, segment = result.summary["phases"]
    assert vision["met"] and segment["phase"] == "segment 0"
    return segment


def test_shipped_gains_hold_the_segment_start_below_the_threshold():
    shipped = SPEC["set"]["control.target_motion"]
    first = {"alpha": 0.5, "beta": 0.1, "gamma": 0.0}
    slow, fast = segment_peak(first, 0.75), segment_peak(shipped, 0.75)
    assert slow["max_error_ratio"] > 1.0 > 0.8 > fast["max_error_ratio"]      # |e_i| against 2e-3
    assert fast["steady_err_norm"] < 3e-4 and slow["steady_err_norm"] < 3e-4  # both cancel the drift (noise 1e-4)
    # What is left, whatever the gains: the segment's mean speed 2.7 % high (its start), over the 2 %
    assert fast["speed_ratio"] > 1.02 and abs(fast["speed_ratio"] - slow["speed_ratio"]) < 0.002
    exact = segment_peak(shipped, 1.0)                                        # no depth error: no drift
    assert exact["max_error_ratio"] < 0.5 * fast["max_error_ratio"]
    assert exact["speed_ratio"] == pytest.approx(1.0, abs=0.01)


def test_the_spec_adaptive_gain_brings_the_segment_speed_within_two_percent():
    target_motion, gain = SPEC["set"]["control.target_motion"], SPEC["set"]["control.lambda"]
    assert gain["zero"] > gain["infinity"] == TASK["control"]["lambda"]      # the paper's λ far from convergence
    constant, adaptive = segment_peak(target_motion, 0.75), segment_peak(target_motion, 0.75, gain)
    assert constant["speed_ratio"] > 1.02                                     # the lead of the segment's start
    assert abs(adaptive["speed_ratio"] - 1.0) < 0.01                          # a quarter of it, or less
    assert adaptive["max_error_ratio"] < 0.8 and adaptive["steady_err_norm"] < 3e-4
    for depth_factor in (1.33, 1.0):                                          # too far, and exact
        assert abs(segment_peak(target_motion, depth_factor, gain)["speed_ratio"] - 1.0) < 0.01
