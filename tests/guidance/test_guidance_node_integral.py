"""The guidance node in mode 'integral': its setpoints equal IntegralLosGuidance's."""
import math
from pathlib import Path
import sys

# graph_tools lives beside the graph tests, so it is imported after this path entry.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'graph'))

from geometry_msgs.msg import PoseStamped  # noqa: E402
from graph_tools import (first_per_stamp, guidance_io, Probe, start_node, stop,  # noqa: E402
                         unique_namespace)
import pytest  # noqa: E402
from robcutt_common.conversions import (  # noqa: E402
    ns_to_seconds, ns_to_stamp, quaternion_to_yaw, yaw_to_quaternion)
from robcutt_guidance.defaults import guidance_defaults  # noqa: E402
from robcutt_guidance.helix import generate_helix  # noqa: E402
from robcutt_guidance.integral_los import make_guidance  # noqa: E402

pytestmark = pytest.mark.graph

AXIS = (2.3, 2.0)
HELIX = generate_helix((0.498, 0.592, 0.348), (2.3, 0.9, 0.6), AXIS, 1.1, 1, 'left')
T0 = 10 * 1_000_000_000          # first stamp [ns]
PERIOD = 50_000_000              # [ns]


@pytest.fixture
def probe():
    p = Probe('test_probe_integral')
    yield p
    p.close()


def poses(n=80):
    """Positions 0.06 m outside the helix, moving along it, heading along the tangent."""
    h = HELIX.helix
    out = []
    for k in range(n):
        s = 0.3 + 0.004 * k
        p = h.point(s)
        phi = math.atan2(p[1] - AXIS[1], p[0] - AXIS[0])
        tx, ty, _ = h.tangent(s)
        out.append((p[0] + 0.06 * math.cos(phi), p[1] + 0.06 * math.sin(phi),
                    float(p[2]) + 0.01, math.atan2(ty, tx) + 0.02))
    return out


def test_guidance_node_integral_mode_equals_the_pure_module(probe, tmp_path):
    ns = unique_namespace('guidance_integral')
    proc = start_node('robcutt_guidance', 'guidance', ns, {'mode': 'integral'}, tmp_path)
    seq = poses()
    try:
        got, pose_pub = guidance_io(probe, ns, HELIX)

        def pose_msg(k):
            x, y, z, psi = seq[k]
            msg = PoseStamped()
            msg.header.stamp.sec, msg.header.stamp.nanosec = ns_to_stamp(T0 + k * PERIOD)
            msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = x, y, z
            o = msg.pose.orientation
            o.x, o.y, o.z, o.w = yaw_to_quaternion(psi)
            return msg

        first = pose_msg(0)
        assert probe.spin_until(lambda: (pose_pub.publish(first), bool(got))[1], 20, [proc])
        for k in range(1, len(seq)):
            msg = pose_msg(k)
            pose_pub.publish(msg)
            assert probe.spin_until(lambda: got[-1].header.stamp == msg.header.stamp, 5,
                                    [proc])
    finally:
        assert stop(proc) == 0
    by_stamp = first_per_stamp(got)
    assert sorted(by_stamp) == [T0 + k * PERIOD for k in range(len(seq))]
    g = make_guidance(HELIX.helix, guidance_defaults(mode='integral'))
    for k, (x, y, z, psi) in enumerate(seq):
        stamp = T0 + k * PERIOD
        expected = g.update(x, y, z, ns_to_seconds(stamp),
                            quaternion_to_yaw(*yaw_to_quaternion(psi)))
        c = expected.compensation
        m = by_stamp[stamp]
        assert m.heading == expected.psi_d and m.depth == expected.z_d
        assert (m.drift_lateral, m.current.x, m.current.y) == (c.drift_lateral, *c.current)
        assert m.crab_angle == c.crab and m.depth_correction == c.depth_correction
        assert m.heading_compensation_saturated == c.heading_saturated
        assert m.depth_compensation_saturated == c.depth_saturated
        assert (m.surge_measured, m.sway_coefficient) == (c.surge_measured,
                                                          c.sway_coefficient)
        assert m.compensation_engaged == c.engaged
    # The estimates moved: outward error, deeper than the path.
    last = by_stamp[T0 + (len(seq) - 1) * PERIOD]
    assert last.drift_lateral != 0.0 and last.crab_angle != 0.0
    assert last.compensation_engaged and last.surge_measured > 0.0
    assert last.depth_correction < 0.0
