"""Draw 50 of study_sphere.yaml (noise σ = 3.9, the sphere's right limb in the shadow of its
shading, hardly brighter than the background): at iteration 14 the moving edges of that limb
followed the shading inside it, the fitted ellipse lost 31 % of its n20, and once that shape
was in the motion filter its prediction carried the change on, so that the right ellipse of
iteration 15 was refused by the innovation gate — a false alarm, the study's one failure
(README, "Studies"). A whole ellipse far from its predicted moments is now searched again from
the prediction, and this draw converges."""
import primservo

from helpers import SPECS
from primservo_harness.study_spec import load_spec


def test_a_faint_limb_that_follows_the_shading_is_searched_again_not_taken():
    spec = load_spec(SPECS / "study_sphere.yaml")
    draw = spec.draws(51)[50]
    assert draw.index == 50
    task = draw.task
    assert abs(task["render"]["noise_sigma"] - 3.92) < 0.01           # the draw the README names
    result = primservo.simulate(task)
    assert not result.summary["tracking_lost"], result.summary.get("reason")
    assert result.summary["converged"]
