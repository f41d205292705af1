"""config/*.yaml: ROS 2 parameter-file layout, every dataclass field, paper values."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from robcutt_common.spec import algorithm_parameters, from_mapping, is_required, ros_parameters
from robcutt_guidance.defaults import los_defaults, path_generator_defaults
from robcutt_guidance.helix import LEFT_HANDED, PathGeneratorParams
from robcutt_guidance.integral_los import GuidanceParams
from robcutt_guidance.los import LosParams
import yaml

CONFIG = Path(__file__).resolve().parents[2] / 'robcutt_guidance' / 'config'


def load(name):
    return algorithm_parameters(ros_parameters(yaml.safe_load((CONFIG / name).read_text())))


@pytest.mark.parametrize('name, cls', [('guidance.yaml', GuidanceParams),
                                       ('path_generator.yaml', PathGeneratorParams)],
                         ids=['guidance', 'path_generator'])
def test_yaml_has_every_field_and_the_code_repeats_none(name, cls):
    params = load(name)
    assert set(params) == {f.name for f in dataclasses.fields(cls)}
    assert all(is_required(f) for f in dataclasses.fields(cls))     # the file's values only
    with pytest.raises(ValueError, match='must be given'):
        cls()


def test_guidance_yaml_is_experiment_1():
    p = from_mapping(GuidanceParams, load('guidance.yaml'))
    assert (p.lookahead, p.goal_tolerance, p.surge_speed) == (0.3, 0.1, 0.08)
    # mode 'paper' (no drift compensation) with the tangent approach the file selects
    assert p.mode == 'paper' and p.approach == 'tangent' and p.reach_samples == 5
    assert p.los_params() == los_defaults() == LosParams(**{f: getattr(p, f) for f in (
        'lookahead', 'goal_tolerance', 'surge_speed', 'reach_samples', 'approach')})


def test_path_generator_yaml_is_experiment_1():
    p = from_mapping(PathGeneratorParams, load('path_generator.yaml'))
    assert p.axis == (2.3, 2.0) and p.radius == 1.1 and p.turns == 1
    assert p.handedness == LEFT_HANDED and p.use_first_pose
    assert p.target == (2.3, 0.9, 0.6) and p.start == (0.498, 0.592, 0.348)
    res = dataclasses.replace(p, use_first_pose=False).generate()
    np.testing.assert_allclose(res.helix.start[2], 0.348)
    np.testing.assert_allclose(res.end_point, (2.3, 0.9, 0.6), atol=1e-9)
    assert res.helix.total_angle == pytest.approx(res.helix.alpha + 2 * math.pi)
    first = p.generate(first_pose=(0.806, 1.138, 0.140))
    np.testing.assert_allclose(first.helix.start[2], 0.140)
    with pytest.raises(ValueError, match='first pose'):
        p.generate()


@pytest.mark.parametrize('mapping, match', [
    ({'turns': 1.5}, 'turns'), ({'turns': -1}, 'turns'), ({'radius': 0.0}, 'radius'),
    ({'handedness': 'up'}, 'handedness'), ({'axis': [1.0]}, 'axis'),
    ({'radius_m': 1.0}, 'unknown'), ({'use_first_pose': 1}, 'use_first_pose'),
    ({'sample_spacing': 0.0}, 'sample_spacing')],
    ids=['turns-float', 'turns-negative', 'radius', 'handedness', 'axis', 'typo', 'bool',
         'spacing'])
def test_path_generator_params_rejects(mapping, match):
    with pytest.raises(ValueError, match=match):
        from_mapping(PathGeneratorParams, {**load('path_generator.yaml'), **mapping})


def test_turns_must_be_int_when_built_directly():
    with pytest.raises(ValueError, match='turns'):
        dataclasses.replace(path_generator_defaults(), turns=2.0)
