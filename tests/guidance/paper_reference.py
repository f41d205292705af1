"""The reference of Algorithm 2's outputs on a fixed input sequence (plain LOS).

``los_reference.json`` was written by ``python tests/guidance/paper_reference.py WRITE``
from the plain-LOS code as it was before the integral mode was added; the test
``test_guidance_integral.py::test_paper_mode_matches_stored_reference`` replays the same
inputs and compares to 1e-12.  The inputs cover both handednesses, N = 0, 1, 2, 5, a
radial offset oscillating +/- 0.25 m, jumps 0.9 m outward (fallback), one sample on the
axis, and positions before the start and past the end.
"""
import json
import math
import os
import sys

from robcutt_guidance.defaults import los_defaults
from robcutt_guidance.helix import generate_helix, LEFT_HANDED, RIGHT_HANDED
from robcutt_guidance.los import LosGuidance

PATH = os.path.join(os.path.dirname(__file__), 'data', 'los_reference.json')
CASES = [(hand, turns) for hand in (LEFT_HANDED, RIGHT_HANDED) for turns in (0, 1, 2, 5)]
STEPS, EVERY = 400, 8
AXIS = (2.3, 2.0)


def helix(hand, turns):
    return generate_helix((0.498, 0.592, 0.348), (2.3, 0.9, 0.6), AXIS, 1.1, turns,
                          hand).helix


def inputs(h):
    """Yield the fixed sequence of STEPS positions (x, y, z) [m] around helix ``h``."""
    for k in range(STEPS):
        s = h.total_angle * 1.1 * k / (STEPS - 1) - 0.2
        p = h.point(min(max(s, 0.0), h.total_angle))
        off = 0.25 * math.sin(0.07 * k) + (0.9 if k % 97 == 5 else 0.0)
        phi = math.atan2(p[1] - AXIS[1], p[0] - AXIS[0])
        x, y = p[0] + off * math.cos(phi), p[1] + off * math.sin(phi)
        if k == 200:
            x, y = AXIS
        yield float(x), float(y), float(p[2] + 0.05 * math.cos(0.05 * k))


def outputs(guidance, h):
    """Every EVERY-th step's (psi_d, z_d, alpha_total, alpha_for, path_error, fallback)."""
    rows = []
    for k, (x, y, z) in enumerate(inputs(h)):
        o = guidance.update(x, y, z)
        if k % EVERY == 0:
            rows.append([o.psi_d, o.z_d, o.alpha_total, o.alpha_for, o.path_error,
                         float(o.fallback)])
    return rows


def main():
    ref = {f'{hand}_{turns}': outputs(LosGuidance(helix(hand, turns),
                                                  los_defaults(lookahead=0.3, approach='paper')),
                                      helix(hand, turns)) for hand, turns in CASES}
    with open(PATH, 'w') as f:
        json.dump(ref, f)


if __name__ == '__main__' and sys.argv[1:] == ['WRITE']:
    main()
