"""MCAP recording in rosbag2's Jazzy bag layout, without rosbag2.

* :mod:`.msgdef`: message definitions (rosbag2's concatenated ``ros2msg`` text), type
  hashes and message classes, from the installed interface packages (ament_index).
* :mod:`.bag_writer`: :class:`BagWriter`, a bag folder ``<bag>/<bag>_0.mcap`` plus
  ``metadata.yaml`` (version 9), and :func:`recover`, for a bag whose writer was killed.
* :mod:`.recorder_node`: the ``recorder`` node, raw (still serialized) subscriptions.
* :mod:`.reader`: decode a bag back to rclpy message objects.
"""
