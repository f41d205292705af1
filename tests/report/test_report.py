"""The report of a synthetic bag: figures exist, metrics are metrics.summarize's."""
import json
import math

from geometry_msgs.msg import WrenchStamped
import matplotlib.image
from nav_msgs.msg import Odometry, Path as PathMsg
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from robcutt_bringup.analysis.metrics import summarize
from robcutt_bringup.recording.bag_writer import BagWriter
from robcutt_bringup.report import cli
from robcutt_bringup.report.extract import find_topic, helix_from_msg, load_run, Series
from robcutt_common import topics
from robcutt_guidance.helix import generate_helix, LEFT_HANDED
from robcutt_msgs.msg import FinCommand, GuidanceSetpoint, HelicalPath
from robcutt_ros import qos

NS = '/robcutt'
T0_NS = 1_000 * 10**9        # sim-time stamp of the first sample
DT_NS = 50_000_000           # 0.05 s control period
N = 400
THRESHOLD, DWELL = 0.05, 5.0


def stamp(msg, ns: int):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 10**9)
    return msg


def synthetic_run():
    """Synthesize the run of a vehicle that starts off the helix (experiment 2) and converges."""
    res = generate_helix((0.806, 1.138, 0.140), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, 2,
                         LEFT_HANDED)
    helix = res.helix
    k = np.arange(N)
    t = k * DT_NS * 1e-9
    s = np.linspace(0.0, helix.total_angle * 0.6, N)
    offset = np.outer(0.4 * np.exp(-t / 3.0), [1.0, -0.5, 0.3])
    xyz = helix.point(s) + offset
    uvw = np.stack([0.1 + 0.01 * np.sin(t), 0.005 * np.cos(t), 0.002 * t], axis=1)
    efforts = np.stack([2.0 + np.sin(t), 0.3 * np.cos(2 * t), -0.5 + 0.1 * t], axis=1)
    fins = np.stack([1.0 + 0.2 * np.sin(t), 1.0 - 0.2 * np.sin(t), np.full(N, math.pi / 6),
                     np.full(N, math.pi / 4), 0.1 * np.cos(t)], axis=1)
    reached = k >= N - 5
    return res, t, xyz, uvw, efforts, fins, reached


def helical_path_msg(res) -> HelicalPath:
    h = res.helix
    msg = stamp(HelicalPath(), T0_NS)
    msg.header.frame_id = topics.EARTH_FRAME
    msg.axis.x, msg.axis.y = h.axis
    msg.radius = h.radius
    msg.start.x, msg.start.y, msg.start.z = h.start
    msg.alpha, msg.turns, msg.height, msg.total_angle = h.alpha, h.turns, h.height, h.total_angle
    msg.handedness = HelicalPath.LEFT_HANDED
    msg.end.x, msg.end.y, msg.end.z = res.end_point
    msg.target_on_circle = res.target_on_circle
    return msg


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    res, t, xyz, uvw, efforts, fins, reached = synthetic_run()
    path = tmp_path_factory.mktemp('report') / 'synthetic'
    topics = {'helical_path': 'robcutt_msgs/msg/HelicalPath',
              'helical_path/samples': 'nav_msgs/msg/Path',     # must not be taken for the path
              'ground_truth': 'nav_msgs/msg/Odometry',
              'guidance/setpoint': 'robcutt_msgs/msg/GuidanceSetpoint',
              'fin_command': 'robcutt_msgs/msg/FinCommand',
              'wrench': 'geometry_msgs/msg/WrenchStamped'}
    with BagWriter(path) as writer:
        for name, type_name in topics.items():
            writer.add_topic(f'{NS}/{name}', type_name,
                             [qos.LATCHED if name.startswith('helical') else qos.CONTROL])

        def put(name, msg, ns):
            writer.write(f'{NS}/{name}', serialize_message(msg), ns + 1_000_000)   # 1 ms later

        put('helical_path', helical_path_msg(res), T0_NS)
        put('helical_path/samples', PathMsg(), T0_NS)
        for i in range(N):
            ns = T0_NS + i * DT_NS
            odom = stamp(Odometry(), ns)
            p, v = odom.pose.pose.position, odom.twist.twist.linear
            p.x, p.y, p.z = xyz[i]
            v.x, v.y, v.z = uvw[i]
            put('ground_truth', odom, ns)
            sp = stamp(GuidanceSetpoint(), ns)
            sp.surge_speed, sp.target_reached = 0.1, bool(reached[i])
            put('guidance/setpoint', sp, ns)
            fc = stamp(FinCommand(), ns)
            fc.freq_left, fc.freq_right, fc.amplitude, fc.phase, fc.deflection = fins[i]
            put('fin_command', fc, ns)
            w = stamp(WrenchStamped(), ns)
            w.wrench.force.x, w.wrench.torque.z, w.wrench.force.z = efforts[i]
            put('wrench', w, ns)
    return path


def assert_same(actual, expected, path='metrics'):
    if isinstance(expected, dict):
        assert set(actual) == set(expected), path
        for key in expected:
            assert_same(actual[key], expected[key], f'{path}.{key}')
    elif isinstance(expected, float):
        assert actual == pytest.approx(expected, rel=1e-9, abs=1e-12), path
    else:
        assert actual == expected, path


def test_report_figures_and_metrics(bag, tmp_path):
    out = tmp_path / 'out'
    assert cli.main([str(bag), '--out', str(out), '--landing-threshold', str(THRESHOLD),
                     '--landing-dwell', str(DWELL)]) == 0
    for name in ('path_3d.png', 'path_error.png', 'body_velocity.png', 'fin_parameters.png'):
        png = out / name
        assert png.stat().st_size > 20_000, name
        image = matplotlib.image.imread(png)
        assert image.shape[0] > 300 and image.shape[1] > 500, name
        # not blank: many pixels differ from the background
        assert (np.abs(image[..., :3] - image[0, 0, :3]).sum(axis=-1) > 0.1).mean() > 0.01, name

    report = json.loads((out / 'metrics.json').read_text())
    res, t, xyz, uvw, efforts, fins, reached = synthetic_run()
    expected = summarize(res.helix, t, xyz, efforts, fins, bool(reached.any()), THRESHOLD, DWELL,
                         cli.default_fin_limits())
    assert_same(report['metrics'], expected)
    activity = report['metrics']['fin_activity']
    assert activity['limits']['deflection_rad'][1] > 0.0
    assert 0.0 <= activity['after_landing']['deflection_rad']['at_limit_fraction'] <= 1.0
    text = (out / 'metrics.md').read_text()
    assert '| deflection_rad: time at a limit, after landing |' in text
    assert '| freq_left_hz: total variation per second, run |' in text
    assert report['metrics']['landed'] and report['metrics']['reached']
    assert report['samples'] == N
    assert report['sources'] == {'helical_path': f'{NS}/helical_path',
                                 'ground_truth': f'{NS}/ground_truth',
                                 'setpoint': f'{NS}/guidance/setpoint',
                                 'fin_command': f'{NS}/fin_command', 'wrench': f'{NS}/wrench'}
    md = (out / 'metrics.md').read_text()
    assert '| landed | yes |' in md
    assert f"{expected['landing_time_s']:.4g} s" in md


def test_series_use_header_stamps(bag):
    run = load_run(str(bag))
    res, t, xyz, uvw, _, fins, _ = synthetic_run()
    np.testing.assert_allclose(run.position.t, t, atol=1e-12)      # stamps, not receive times
    np.testing.assert_allclose(run.position.values, xyz)
    np.testing.assert_allclose(run.velocity.values, uvw)
    np.testing.assert_allclose(run.fins_at_samples(), fins)
    assert run.helix.total_angle == pytest.approx(res.helix.total_angle)
    np.testing.assert_allclose(run.helix.q0, res.helix.q0, atol=1e-12)
    assert run.helix.handedness == LEFT_HANDED


def test_missing_helical_path_is_an_error(tmp_path, capsys):
    path = tmp_path / 'no_path'
    with BagWriter(path) as writer:
        writer.add_topic('/ground_truth', 'nav_msgs/msg/Odometry')
        writer.write('/ground_truth', serialize_message(Odometry()), 1)
    assert cli.main([str(path), '--out', str(tmp_path / 'o')]) == 2
    assert 'HelicalPath' in capsys.readouterr().err


def test_find_topic_matches_suffix_and_type():
    available = {'/robcutt/helical_path/samples': 'nav_msgs/msg/Path',
                 '/robcutt/helical_path': 'robcutt_msgs/msg/HelicalPath',
                 '/a/b/pose': 'geometry_msgs/msg/PoseStamped',
                 '/pose': 'geometry_msgs/msg/PoseStamped',
                 '/x/ground_truth': 'std_msgs/msg/String'}
    assert find_topic(available, 'helical_path', 'robcutt_msgs/msg/HelicalPath') == \
        '/robcutt/helical_path'
    assert find_topic(available, 'pose', 'geometry_msgs/msg/PoseStamped') == '/pose'
    assert find_topic(available, 'ground_truth', 'nav_msgs/msg/Odometry') is None


def test_hold_is_zero_order():
    s = Series(np.array([1.0, 2.0]), np.array([[10.0], [20.0]]))
    np.testing.assert_array_equal(s.hold(np.array([0.5, 1.0, 1.5, 2.0, 9.0]))[:, 0],
                                  [np.nan, 10.0, 10.0, 20.0, 20.0])


def test_helix_from_message_right_handed():
    from robcutt_guidance.helix import RIGHT_HANDED
    res = generate_helix((0.5, 0.6, 0.3), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, 1, RIGHT_HANDED)
    msg = helical_path_msg(res)
    msg.handedness = HelicalPath.RIGHT_HANDED
    h = helix_from_msg(msg)
    np.testing.assert_allclose(h.end_point, res.end_point, atol=1e-9)
    assert h.handedness == RIGHT_HANDED
