"""``bringup --goal x,y,z``: drive a run through the ``FollowHelix`` action.

The launcher sends the goal once the path generator is up and before the vehicle
starts, so the whole run is the goal's; it waits for the acceptance (a rejected goal
ends the launch with exit 2 and the reason) and for the new helix, and after the run it
collects the action's result for the summary (key ``action``).
"""
from __future__ import annotations

import argparse
import math
import time

from rclpy.action import ActionClient

from robcutt_common import topics
from robcutt_msgs.action import FollowHelix

_STATUS = {4: 'succeeded', 5: 'canceled', 6: 'aborted'}   # action_msgs/GoalStatus
_REASON = {FollowHelix.Result.REASON_REACHED: 'reached',
           FollowHelix.Result.REASON_CANCELED: 'canceled',
           FollowHelix.Result.REASON_PREEMPTED: 'preempted',
           FollowHelix.Result.REASON_SHUTDOWN: 'shutdown'}


def parse_point(text: str) -> tuple:
    """``'x,y,z'`` [m] -> (x, y, z); an argparse type (a bad value: usage, exit 2)."""
    try:
        values = tuple(float(v) for v in text.split(','))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f'expected X,Y,Z, three finite numbers [m], got '
                                         f'{text!r}')
    return values


class GoalError(Exception):
    """The goal could not be sent or was rejected (the message says why)."""


class GoalClient:
    def __init__(self, node, spin=None):
        """Keep the node and ``spin(executor, timeout)``.

        ``spin`` is one spin (the launcher's checks for a stop request); default
        ``executor.spin_once``.
        """
        self.node = node
        self.spin = spin or (lambda executor, timeout: executor.spin_once(timeout_sec=timeout))
        self.client = ActionClient(node, FollowHelix, topics.FOLLOW_HELIX)
        self.handle = None
        self.result_future = None
        self.feedback_count = 0

    def send(self, executor, target: tuple, timeout: float = 30.0) -> None:
        """Send the goal and spin until it is accepted; GoalError otherwise."""
        deadline = time.monotonic() + timeout
        while not self.client.server_is_ready():
            if time.monotonic() > deadline:
                raise GoalError(f'no {topics.FOLLOW_HELIX} action server within {timeout} s')
            self.spin(executor, 0.05)
        goal = FollowHelix.Goal()
        goal.target.header.frame_id = topics.EARTH_FRAME
        goal.target.point.x, goal.target.point.y, goal.target.point.z = target
        # the path generator's `handedness` (LEFT_HANDED / RIGHT_HANDED would set it)
        goal.handedness = FollowHelix.Goal.HANDEDNESS_PARAMETER
        future = self.client.send_goal_async(goal, feedback_callback=self._on_feedback)
        while not future.done():
            if time.monotonic() > deadline:
                raise GoalError(f'the goal {target} got no answer within {timeout} s')
            self.spin(executor, 0.05)
        self.handle = future.result()
        if not self.handle.accepted:
            raise GoalError(f'the path generator rejected the goal {target} (its log and '
                            f'{topics.PATH_STATUS} say why)')
        self.result_future = self.handle.get_result_async()

    def _on_feedback(self, msg) -> None:
        self.feedback_count += 1

    def wait_result(self, executor, timeout: float) -> dict | None:
        """Return the result as a JSON-ready mapping, or None if none came within ``timeout``."""
        if self.result_future is None:
            return None
        deadline = time.monotonic() + timeout
        while not self.result_future.done() and time.monotonic() < deadline:
            self.spin(executor, 0.02)
        if not self.result_future.done():
            return None
        response = self.result_future.result()
        r = response.result

        def num(v):
            return None if math.isnan(v) else float(v)
        return {'status': _STATUS.get(response.status, str(response.status)),
                'reached': r.reached, 'reason': _REASON.get(r.reason, str(r.reason)),
                'message': r.message, 'landed': r.landed,
                'landing_time_s': num(r.landing_time),
                'max_error_after_landing_m': num(r.max_error_after_landing),
                'rms_error_after_landing_m': num(r.rms_error_after_landing),
                'duration_s': float(r.duration), 'feedback_messages': self.feedback_count}


def start_goal(executor, monitor, client: GoalClient, target: tuple,
               timeout: float = 30.0) -> None:
    """Send the goal, then wait until the monitor holds the goal's helix.

    GoalError if the goal is rejected or nothing answers.
    """
    old = monitor.helix_msg
    client.send(executor, target, timeout)
    deadline = time.monotonic() + timeout
    while monitor.helix_msg is old:
        if time.monotonic() > deadline:
            raise GoalError(f'the goal {target} was accepted but no new helix came within '
                            f'{timeout} s')
        client.spin(executor, 0.05)
