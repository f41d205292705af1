"""The HelicalPath message carries the path generator's helix exactly (same floats)."""
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robcutt_guidance.helix import generate_helix, LEFT_HANDED, RIGHT_HANDED, start_direction
from robcutt_guidance.helix_msg import handedness_from_msg, helix_from_msg, helix_to_msg
from robcutt_msgs.action import FollowHelix
from robcutt_msgs.msg import HelicalPath
from std_msgs.msg import Header

coord = st.floats(0.2, 4.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(sx=coord, sy=coord, gx=coord, gy=coord, hand=st.sampled_from([LEFT_HANDED, RIGHT_HANDED]))
def test_a_received_helix_equals_the_generated_one_bit_for_bit(sx, sy, gx, gy, hand):
    axis = (2.3, 2.0)
    if np.hypot(sx - axis[0], sy - axis[1]) < 0.01 or np.hypot(gx - axis[0],
                                                               gy - axis[1]) < 0.01:
        return
    result = generate_helix((sx, sy, 0.3), (gx, gy, 0.6), axis, 1.1, 1, hand)
    received = helix_from_msg(helix_to_msg(result, Header()))
    assert received == result.helix            # dataclass equality: every float identical
    assert received.end_point == result.helix.end_point
    assert received.start_angle == result.helix.start_angle


def test_start_direction_is_a_unit_vector_and_rejects_the_axis():
    q = start_direction((2.3, 2.0), (1.2, 2.0, 0.1))
    assert q == (-1.0, 0.0)
    with pytest.raises(ValueError, match='lies on the helix axis'):
        start_direction((2.3, 2.0), (2.3, 2.0, 0.1))


def test_one_handedness_convention_in_both_interfaces():
    """The two interfaces, HelicalPath and FollowHelix, give a handedness the same values.

    0 is no handedness in a path (a message left at its default), and the goal's 0 asks for
    the path generator's parameter.
    """
    assert (HelicalPath.LEFT_HANDED, HelicalPath.RIGHT_HANDED) == \
        (FollowHelix.Goal.LEFT_HANDED, FollowHelix.Goal.RIGHT_HANDED) == (1, 2)
    assert FollowHelix.Goal.HANDEDNESS_PARAMETER == 0
    for hand, value in ((LEFT_HANDED, 1), (RIGHT_HANDED, 2)):
        result = generate_helix((0.5, 0.6, 0.3), (2.3, 0.9, 0.6), (2.3, 2.0), 1.1, 1, hand)
        msg = helix_to_msg(result, Header())
        assert msg.handedness == value and handedness_from_msg(value) == hand
    msg.handedness = 0
    with pytest.raises(ValueError, match=r'HelicalPath.handedness = 0: must be LEFT_HANDED '
                                         r'\(1\) or RIGHT_HANDED \(2\)'):
        helix_from_msg(msg)
