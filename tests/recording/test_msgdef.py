"""Message definitions in rosbag2's concatenated ros2msg format, type hashes, classes."""
import json
import os

from ament_index_python.packages import get_package_share_directory
import pytest
from robcutt_bringup.recording import msgdef

DELIM = '=' * 80


@pytest.mark.parametrize('line, expected', [
    ('float64 x', []),
    ('uint8 LEFT_HANDED=0    # a constant', []),
    ('string<=8 name', []),
    ('string[<=4] names', []),
    ('int32[] values', []),
    ('float64[36] covariance', []),
    ('Header header', ['std_msgs/Header']),
    ('Point p  # same package', ['geometry_msgs/Point']),
    ('geometry_msgs/Point[] points', ['geometry_msgs/Point']),
    ('geometry_msgs/msg/Point[<=3] points', ['geometry_msgs/Point']),
    ('builtin_interfaces/Time stamp', ['builtin_interfaces/Time']),
    ('# only a comment: Foo bar', []),
    ('   ', []),
], ids=lambda v: v if isinstance(v, str) else None)
def test_field_dependencies(line, expected):
    assert msgdef.field_dependencies(line, 'geometry_msgs') == expected


def test_dependencies_are_sorted_and_unique():
    text = 'Vector3 b\nPoint a\nPoint c\nstd_msgs/Header h\n'
    assert msgdef.field_dependencies(text, 'geometry_msgs') == [
        'geometry_msgs/Point', 'geometry_msgs/Vector3', 'std_msgs/Header']


def test_unparsable_line_raises():
    with pytest.raises(ValueError, match='cannot parse'):
        msgdef.field_dependencies('[] broken', 'pkg')


def test_odometry_definition_nests_every_type_once():
    text = msgdef.full_definition('nav_msgs/msg/Odometry')
    share = get_package_share_directory('nav_msgs')
    with open(os.path.join(share, 'msg', 'Odometry.msg'), encoding='utf-8') as stream:
        assert text.startswith(stream.read())          # top level first, verbatim
    blocks = text.split(f'\n{DELIM}\nMSG: ')[1:]
    names = [b.split('\n', 1)[0] for b in blocks]
    # depth first, each message's dependencies in sorted order, each type once
    assert names == ['geometry_msgs/PoseWithCovariance', 'geometry_msgs/Pose',
                     'geometry_msgs/Point', 'geometry_msgs/Quaternion',
                     'geometry_msgs/TwistWithCovariance', 'geometry_msgs/Twist',
                     'geometry_msgs/Vector3', 'std_msgs/Header', 'builtin_interfaces/Time']
    assert blocks[-1].split('\n', 1)[1] == msgdef.msg_text('builtin_interfaces/msg/Time')


def test_robcutt_definition_includes_its_nested_types():
    text = msgdef.full_definition('robcutt_msgs/msg/GuidanceSetpoint')
    assert f'\n{DELIM}\nMSG: geometry_msgs/Point\n' in text
    assert f'\n{DELIM}\nMSG: std_msgs/Header\n' in text
    assert 'float64 surge_speed' in text


def test_type_hash_comes_from_the_json():
    share = get_package_share_directory('robcutt_msgs')
    with open(os.path.join(share, 'msg', 'FinCommand.json'), encoding='utf-8') as stream:
        hashes = json.load(stream)['type_hashes']
    expected = next(h['hash_string'] for h in hashes
                    if h['type_name'] == 'robcutt_msgs/msg/FinCommand')
    assert msgdef.type_hash('robcutt_msgs/msg/FinCommand') == expected
    assert expected.startswith('RIHS01_') and len(expected) == 7 + 64


def test_get_message_and_errors():
    from nav_msgs.msg import Odometry
    assert msgdef.get_message('nav_msgs/msg/Odometry') is Odometry
    with pytest.raises(LookupError):
        msgdef.get_message('nav_msgs/msg/NoSuchType')
    with pytest.raises(LookupError, match='not found'):
        msgdef.full_definition('no_such_pkg/msg/T')
    with pytest.raises(ValueError, match='not a message type'):
        msgdef.split_type_name('Odometry')
