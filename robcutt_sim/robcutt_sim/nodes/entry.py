"""The console scripts of robcutt_sim: each takes SIGINT/SIGTERM before its imports.

See :mod:`robcutt_common.stop_signals`: an executable's first line installs the
handler, then imports its module and runs its ``main``.
"""
from robcutt_common.stop_signals import entry_point, NODE

vehicle = entry_point('robcutt_sim.nodes.vehicle_node', 'vehicle', NODE)
