"""Shared plumbing of the robcutt packages: parameter specs (ROS-free), QoS, topics."""
