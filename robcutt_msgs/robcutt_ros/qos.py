"""The QoS profiles of the robcutt graph, in one place.

* CONTROL: the 20 Hz control chain (pose -> setpoint -> efforts -> fin command); reliable
  and keep-last, deep enough that a stalled reader loses nothing.
* LATCHED: references late subscribers must still get (the helical path), like nav2's
  ``TRANSIENT_LOCAL, RELIABLE, depth=1``.
* CLOCK: ``/clock`` in lockstep mode; as deep as CONTROL, for the recorder.
* OBSERVER: a subscriber whose results depend on every message (the launcher's monitor):
  reliable and keep-all.

Details: doc/nodes-and-topics.md#qos-qos
"""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

CONTROL = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)

LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)

CLOCK = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=CONTROL.depth,
                   reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.VOLATILE)

OBSERVER = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
