"""robcutt_common.diagnostics: the level rules and the saturation window."""
import math

import pytest
from robcutt_common.diagnostics import (ERROR, Health, OK, SATURATION_WINDOW, SaturationWindow,
                                        status, WARN)


def _h(**kw):
    base = {'node': 'heading_controller', 'task': 'heading ADRC controller', 'state': 'active',
            'input_age': 0.01, 'stale_timeout': 0.25}
    base.update(kw)
    return Health(**base)


def test_a_fresh_active_node_is_ok_with_the_standard_name_and_its_values():
    level, name, message, values = status(_h(saturation=0.2, dropped=3, restarts=1,
                                             values={'ESO z3': 0.123456789}))
    assert (level, name, message) == (OK, 'heading_controller: heading ADRC controller', 'ok')
    v = dict(values)
    assert v['input age [s]'] == '0.010' and v['stale timeout [s]'] == '0.25'
    assert v['messages dropped'] == '3' and v['restarts'] == '1'
    assert v[f'saturation fraction ({SATURATION_WINDOW:g} s)'] == '0.200'
    assert v['ESO z3'] == '0.123457' and v['safe mode'] == 'False'


@pytest.mark.parametrize('kw, level, starts', [
    ({'input_age': 0.3}, ERROR, 'stale input (0.30 s old)'),
    ({'input_age': 0.3, 'acts_on_input': False}, WARN, 'stale input'),
    ({'input_age': 0.25}, OK, 'ok'),                          # at the timeout: not stale
    ({'state': 'inactive'}, WARN, 'inactive: computes nothing'),
    ({'state': 'inactive', 'input_age': 9.0}, WARN, 'inactive'),
    ({'input_age': None}, WARN, 'active, no input yet'),
    ({'safe': True, 'safe_reason': 'x'}, ERROR, 'safe mode: x'),
    ({'safe': True, 'hold': True}, WARN, 'mission on hold'),
    ({'saturation': 0.6}, WARN, 'saturated 60% of the last 10 s'),
    ({'saturation': 0.5}, OK, 'ok'),
    ({'stale_timeout': None, 'input_age': None}, OK, 'ok'),
])
def test_the_level_rules(kw, level, starts):
    got, _, message, _ = status(_h(**kw))
    assert got == level and message.startswith(starts), message


def test_the_saturation_fraction_covers_the_last_window_only():
    w = SaturationWindow(window=10.0)
    assert math.isnan(w.fraction())
    for k in range(200):                  # 10 s saturated at 20 Hz
        w.add(k * 0.05, True)
    assert w.fraction() == 1.0
    for k in range(200, 300):             # then 5 s not saturated
        w.add(k * 0.05, False)
    assert w.fraction() == pytest.approx(100 / 200)
    for k in range(300, 400):
        w.add(k * 0.05, False)
    assert w.fraction() == 0.0


def test_a_second_publisher_on_a_single_publisher_input_is_an_error_naming_both():
    two = {'/robcutt/pose': ['/robcutt/intruder', '/robcutt/vehicle']}
    level, _, message, values = status(_h(extra_publishers=two, saturation=0.9))
    assert level == ERROR
    assert message == 'second publisher on /robcutt/pose: /robcutt/intruder, /robcutt/vehicle'
    assert dict(values)['publishers on /robcutt/pose'] == '/robcutt/intruder, /robcutt/vehicle'
    # stale input still comes first: the node acts on it
    assert status(_h(extra_publishers=two, input_age=1.0))[2].startswith('stale input')
