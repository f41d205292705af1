"""The console scripts of robcutt_control: each takes SIGINT/SIGTERM before its imports.

See :mod:`robcutt_common.stop_signals`: an executable's first line installs the
handler, then imports its module and runs its ``main``.
"""
from robcutt_common.stop_signals import entry_point, NODE

surge_controller = entry_point('robcutt_control.nodes.surge_controller_node',
                               'surge_controller', NODE)
heading_controller = entry_point('robcutt_control.nodes.heading_controller_node',
                                 'heading_controller', NODE)
depth_controller = entry_point('robcutt_control.nodes.depth_controller_node',
                               'depth_controller', NODE)
fin_allocation = entry_point('robcutt_control.nodes.fin_allocation_node', 'fin_allocation', NODE)
