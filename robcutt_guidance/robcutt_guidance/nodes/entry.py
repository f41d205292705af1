"""The console scripts of robcutt_guidance: each takes SIGINT/SIGTERM before its imports.

See :mod:`robcutt_common.stop_signals`: an executable's first line installs the
handler, then imports its module and runs its ``main``.
"""
from robcutt_common.stop_signals import entry_point, NODE

path_generator = entry_point('robcutt_guidance.nodes.path_generator_node', 'path_generator', NODE)
guidance = entry_point('robcutt_guidance.nodes.guidance_node', 'guidance', NODE)
markers = entry_point('robcutt_guidance.nodes.markers_node', 'markers', NODE)
