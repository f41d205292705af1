"""The marker geometry (robcutt_guidance.markers), without ROS."""
import dataclasses
import math

import numpy as np
import pytest
from robcutt_guidance import markers
from robcutt_guidance.defaults import (guidance_defaults, marker_defaults,
                                       path_generator_defaults)
from robcutt_guidance.helix import LEFT_HANDED, RIGHT_HANDED
from robcutt_guidance.los import LosParams


def helix(handedness=LEFT_HANDED):
    params = path_generator_defaults(use_first_pose=False, handedness=handedness)
    return params.generate().helix


def by_name(shapes):
    return {s.name: s for s in shapes}


@pytest.mark.parametrize('handedness', [LEFT_HANDED, RIGHT_HANDED])
def test_helix_marker_lies_on_eq5(handedness):
    h = helix(handedness)
    params = marker_defaults()
    shapes = by_name(markers.path_shapes(h, params))
    pts = np.array(shapes['helix'].points)
    assert shapes['helix'].kind == markers.LINE_STRIP
    assert len(pts) == math.ceil(float(h.arc_length(h.total_angle)) / 0.05) + 1
    np.testing.assert_allclose(pts[0], h.start, atol=1e-12)
    np.testing.assert_allclose(pts[-1], h.end_point, atol=1e-12)
    # every point at R_h from the axis, depth linear in the swept angle (eq. 5)
    r = np.hypot(pts[:, 0] - h.axis[0], pts[:, 1] - h.axis[1])
    np.testing.assert_allclose(r, h.radius, atol=1e-12)
    s = np.linspace(0.0, h.total_angle, len(pts))
    np.testing.assert_allclose(pts[:, 2], h.start[2] + h.slope * s, atol=1e-12)
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert chords.max() <= 0.05


def test_static_shapes_circles_target_and_goal_sphere():
    h = helix()
    params = marker_defaults(goal_tolerance=0.12)
    shapes = by_name(markers.path_shapes(h, params))
    for name, z in (('projection_circle_start', h.start[2]),
                    ('projection_circle_end', h.end_point[2])):
        pts = np.array(shapes[name].points)
        assert len(pts) == markers.CIRCLE_SEGMENTS + 1
        np.testing.assert_allclose(pts[0], pts[-1], atol=1e-12)      # closed
        np.testing.assert_allclose(np.hypot(pts[:, 0] - h.axis[0], pts[:, 1] - h.axis[1]),
                                   h.radius, atol=1e-12)
        np.testing.assert_allclose(pts[:, 2], z, atol=0)
    assert shapes['target'].points == (h.end_point,)
    assert shapes['goal_tolerance'].kind == markers.SPHERE
    assert shapes['goal_tolerance'].size == pytest.approx(0.24)        # diameter 2 gamma_g
    assert shapes['goal_tolerance'].points == (h.end_point,)


def test_state_shapes():
    params = marker_defaults(lookahead=0.3, arrow_length=0.5)
    position, psi, psi_d, la = (1.0, 2.0, 0.4), math.radians(30), math.radians(120), \
        (1.1, 2.28, 0.41)
    shapes = by_name(markers.state_shapes(position, psi, psi_d, la, params))
    tail, head = shapes['vehicle'].points
    assert tail == position
    assert head == pytest.approx((1.0 + 0.5 * math.cos(psi), 2.0 + 0.5 * math.sin(psi), 0.4))
    tail, head = shapes['desired_heading'].points
    assert math.atan2(head[1] - tail[1], head[0] - tail[0]) == pytest.approx(psi_d)
    circle = np.array(shapes['lookahead_circle'].points)
    np.testing.assert_allclose(np.hypot(circle[:, 0] - 1.0, circle[:, 1] - 2.0), 0.3,
                               atol=1e-12)
    np.testing.assert_allclose(circle[:, 2], 0.4, atol=0)
    assert shapes['lookahead_point'].points == (la,)


@pytest.mark.parametrize('bad', [(math.nan, 0, 0), (0, math.inf, 0)])
def test_non_finite_input_draws_nothing(bad):
    with pytest.raises(ValueError, match='non-finite'):
        markers.state_shapes(bad, 0.0, 0.0, (0, 0, 0), marker_defaults())


def test_marker_params_are_the_guidance_and_path_generator_parameters():
    p, los, gen = marker_defaults(), guidance_defaults(), path_generator_defaults()
    assert (p.lookahead, p.goal_tolerance, p.sample_spacing) == (
        los.lookahead, los.goal_tolerance, gen.sample_spacing)
    fields = {f.name: f.metadata for f in dataclasses.fields(markers.MarkerParams)}
    theirs = {f.name: f.metadata for f in dataclasses.fields(LosParams)}
    assert fields['lookahead'] == theirs['lookahead']
    with pytest.raises(ValueError, match='lookahead = 0.0 m: must be > 0.0'):
        marker_defaults(lookahead=0.0)
    with pytest.raises(ValueError, match='MarkerParams.lookahead: must be given'):
        markers.MarkerParams()      # no default of its own: the guidance's
