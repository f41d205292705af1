"""The console scripts of robcutt_bringup: each takes SIGINT/SIGTERM before its imports.

See :mod:`robcutt_common.stop_signals`: an executable's first line installs the
handler, then imports its module and runs its ``main``.
"""
from robcutt_common.stop_signals import CLI, entry_point, NODE

simulate = entry_point('robcutt_bringup.simulate', 'simulate', CLI)
bringup = entry_point('robcutt_bringup.launch.launcher', 'bringup', CLI)
container = entry_point('robcutt_bringup.launch.compose', 'container', NODE)
recorder = entry_point('robcutt_bringup.recording.recorder_node', 'recorder', NODE)
report = entry_point('robcutt_bringup.report.cli', 'report', CLI)
bench_latency = entry_point('robcutt_bringup.bench.latency', 'bench_latency', CLI)
bench_resources = entry_point('robcutt_bringup.bench.resources', 'bench_resources', CLI)
bench_lockstep_speed = entry_point('robcutt_bringup.bench.lockstep_speed',
                                   'bench_lockstep_speed', CLI)
bench_soak = entry_point('robcutt_bringup.bench.soak', 'bench_soak', CLI)
bench_bag_compression = entry_point('robcutt_bringup.bench.bag_compression',
                                    'bench_bag_compression', CLI)
bench_inprocess_speed = entry_point('robcutt_bringup.bench.inprocess_speed',
                                    'bench_inprocess_speed', CLI)
bench_adrc_vs_pid = entry_point('robcutt_bringup.bench.adrc_vs_pid', 'bench_adrc_vs_pid', CLI)
bench_guidance_modes = entry_point('robcutt_bringup.bench.guidance_modes',
                                   'bench_guidance_modes', CLI)
bench_fin_activity = entry_point('robcutt_bringup.bench.fin_activity', 'bench_fin_activity', CLI)
sweep = entry_point('robcutt_bringup.bench.sweep', 'sweep', CLI)
stability = entry_point('robcutt_bringup.analysis.stability', 'stability', CLI)
calibrate = entry_point('robcutt_bringup.analysis.calibrate', 'calibrate', CLI)
sensitivity = entry_point('robcutt_bringup.analysis.sensitivity', 'sensitivity', CLI)
bench_adrc_pid_range = entry_point('robcutt_bringup.bench.adrc_pid_range',
                                   'bench_adrc_pid_range', CLI)
bench_tune_pid = entry_point('robcutt_bringup.bench.tune_pid', 'bench_tune_pid', CLI)
bench_paper_experiments = entry_point('robcutt_bringup.bench.paper_experiments',
                                      'bench_paper_experiments', CLI)
bench_approach = entry_point('robcutt_bringup.bench.approach', 'bench_approach', CLI)
