"""The one module that uses rclpy's private API, written for rclpy 7.1 (ROS 2 Jazzy).

rclpy 7.1 has no public way to do two things robcutt needs:

* take a message with its publisher's GID (``robcutt_ros.message_source``): rclpy's C
  subscription, its rcl pointer for ``rcl_take_serialized_message`` and its slot in the
  executor's wait set (:class:`RawSubscription`);
* hold a FollowHelix goal EXECUTING with no coroutine waiting on the executor (the path
  generator, which runs the execute callback once the mission ends): the goal handle's state
  update without the callback ``ServerGoalHandle.execute`` schedules (:func:`mark_executing`).

:data:`PRIVATE_NAMES` lists every private name used here; ``tests/common/test_rclpy_private.py``
checks each against the installed rclpy, whose version it names (:data:`WRITTEN_FOR`).
"""
from __future__ import annotations

from rclpy.impl.implementation_singleton import rclpy_implementation as _impl

WRITTEN_FOR = (7, 1)     # rclpy major, minor (the ros-jazzy-rclpy 7.1.6 wheel)

# (object, attribute): every private name this module uses
PRIVATE_NAMES = (
    ('rclpy.impl.implementation_singleton', 'rclpy_implementation'),
    ('rclpy_implementation', 'Subscription'),
    ('rclpy_implementation.Subscription', 'pointer'),
    ('rclpy_implementation.Subscription', 'get_topic_name'),
    ('rclpy_implementation.Subscription', 'get_publisher_count'),
    ('rclpy_implementation.Subscription', 'destroy_when_not_in_use'),
    ('rclpy_implementation.WaitSet', 'add_subscription'),
    ('rclpy_implementation.WaitSet', 'is_ready'),
    ('rclpy_implementation', 'GoalEvent'),
    ('rclpy.action.server.ServerGoalHandle', '_update_state'),
)


class RawSubscription:
    """rclpy's C subscription of ``msg_type`` on ``topic``, taken through rcl directly."""

    def __init__(self, node, msg_type, topic: str, qos_profile):
        with node.handle:
            self._handle = _impl.Subscription(node.handle, msg_type, topic,
                                              qos_profile.get_c_qos_profile())
        self.topic_name = self._handle.get_topic_name()

    def __enter__(self):
        return self._handle.__enter__()

    def __exit__(self, t, v, tb):
        return self._handle.__exit__(t, v, tb)

    @property
    def pointer(self) -> int:
        """Return the ``rcl_subscription_t *`` (use it inside ``with subscription:``)."""
        return self._handle.pointer

    def publisher_count(self) -> int:
        """Return the number of publishers matched with the subscription."""
        with self._handle:
            return self._handle.get_publisher_count()

    def add_to(self, wait_set) -> int:
        """Add the subscription to an executor's wait set; return its index there."""
        return wait_set.add_subscription(self._handle)

    @staticmethod
    def is_ready(wait_set, index: int) -> bool:
        """Return True if the wait set says the subscription at ``index`` has a message."""
        return wait_set.is_ready('subscription', index)

    def destroy(self) -> None:
        self._handle.destroy_when_not_in_use()


def mark_executing(goal_handle) -> None:
    """Put an accepted goal in EXECUTING (published on its status topic), no callback run."""
    goal_handle._update_state(_impl.GoalEvent.EXECUTE)
