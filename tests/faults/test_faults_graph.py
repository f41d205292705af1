"""The vehicle node's fault injection and work volume, as real processes (issue 5)."""
import os
import signal
import subprocess
import time

from geometry_msgs.msg import PoseStamped
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from robcutt_bringup.launch.processes import executable_path
from robcutt_common import topics
from robcutt_common.conversions import stamp_to_ns
from robcutt_common.fin import FinSetpoint
from robcutt_msgs.msg import FinCommand
from robcutt_ros import qos
from robcutt_sim.defaults import vehicle_defaults, vehicle_section
from robcutt_sim.vehicle import SimulatedVehicle
from robcutt_sim.watchdog import select_command
import yaml

pytestmark = pytest.mark.graph
STEP_NS = 50_000_000     # [ns] one control period
CRUISE = FinSetpoint(0.7, 0.7, 0.5236, 0.6981, 0.0)


def test_bringup_ends_a_run_that_leaves_the_work_volume_naming_the_reason(tmp_path):
    """A 0.3 m/s current into the wall y = 0.

    The vehicle exits 4 with the reason, the launcher stops the others and exits 1, naming the
    node, the code and the reason.
    """
    out = subprocess.run([executable_path('robcutt_bringup', 'bringup'), '--scenario',
                          'paper_n1', '--quiet', '--run-dir', str(tmp_path / 'run'),
                          '--set', 'vehicle.faults.current_step=[0.0, -0.3]'],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 1, out.stderr[-2000:]
    assert 'node vehicle exited with code 4' in out.stderr
    assert 'left the work volume: y = -0.1' in out.stderr
    log = (tmp_path / 'run' / 'vehicle.log').read_text()
    assert '[ERROR]' in log and '< min 0.000 m - margin 0.100 m' in log


def _run_the_vehicle_answering_each_pose(context, ns, params_file, log_path):
    """Run the vehicle node with ``params_file`` to its end, answering every pose with CRUISE.

    Returns (the finished process, the poses it published).
    """
    node = rclpy.create_node('freeze_probe', namespace=ns, context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    poses = []
    pub = node.create_publisher(FinCommand, topics.FIN_COMMAND, qos.CONTROL)

    def on_pose(msg):
        poses.append(msg)
        cmd = FinCommand()          # answer each pose, as the allocation node would
        cmd.header.stamp = msg.header.stamp
        (cmd.freq_left, cmd.freq_right, cmd.amplitude, cmd.phase,
         cmd.deflection) = CRUISE.as_tuple()
        pub.publish(cmd)
    node.create_subscription(PoseStamped, topics.POSE, on_pose, qos.CONTROL)
    with open(log_path, 'w') as log:
        proc = subprocess.Popen([executable_path('robcutt_sim', 'vehicle'), '--ros-args',
                                 '-r', f'__ns:=/{ns}', '--params-file', str(params_file)],
                                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 60.0
        while proc.poll() is None and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.02)
        for _ in range(20):
            executor.spin_once(timeout_sec=0.01)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        executor.shutdown()
        node.destroy_node()
    return proc, poses


def _in_process_first_x(faults, steps):
    """Stamp [ns] -> x of the first sample with it, from the in-process vehicle (seed 3).

    The same faults and watchdog as the node: a fresh pose is answered, a held one is not (its
    stamp is old).
    """
    vehicle = SimulatedVehicle(vehicle_defaults(faults=vehicle_section('faults', **faults)), 3)
    expected, cmd_stamp = {}, None
    for _ in range(steps):
        m = vehicle.measure()
        if m is not None:
            expected.setdefault(round(m.stamp * 1e9), m.x)
            if m.stamp == vehicle.time:
                cmd_stamp = m.stamp
        applied, _ = select_command(CRUISE if cmd_stamp is not None else None, cmd_stamp,
                                    vehicle.time, vehicle.params.command_timeout,
                                    vehicle.safe_setpoint)
        vehicle.step(applied)
    return expected


def test_a_frozen_tracker_re_publishes_its_last_pose_and_lockstep_does_not_stall(tmp_path,
                                                                                 context):
    """Lockstep, frozen from 0.5 s to 1.0 s (hold).

    The poses of the freeze carry the old stamp 0.45 s, nobody answers them and the vehicle steps
    on without waiting its 5 s lockstep timeout per step; the poses equal the in-process vehicle's.
    """
    ns = f'freeze_{os.getpid()}'
    faults = {'freeze_start': 0.5, 'freeze_duration': 0.5}
    params = {'faults': faults, 'node': {'clock_mode': 'lockstep', 'seed': 3,
                                         'max_steps': 40, 'lockstep_timeout': 5.0,
                                         'fin_command_publishers': 'freeze_probe'}}
    path = tmp_path / 'vehicle.params.yaml'
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': params}}))
    proc, poses = _run_the_vehicle_answering_each_pose(context, ns, path,
                                                       tmp_path / 'vehicle.log')
    assert proc.returncode == 0, (tmp_path / 'vehicle.log').read_text()[-2000:]
    assert 'no fin command' not in (tmp_path / 'vehicle.log').read_text()   # no stall
    stamps = [stamp_to_ns(p.header.stamp.sec, p.header.stamp.nanosec) for p in poses]
    held = [s for s in stamps if s == 9 * STEP_NS]
    assert len(held) >= 10                                  # 0.45 s, then 10 frozen steps
    assert not any(10 * STEP_NS <= s < 20 * STEP_NS for s in stamps)
    assert any(s >= 20 * STEP_NS for s in stamps)           # fresh again from 1.0 s
    # The same samples as the in-process vehicle with the same seed, faults and watchdog:
    # a fresh pose is answered, a held one is not (its stamp is old).
    expected = _in_process_first_x(faults, 40)
    got = {}
    for s, p in zip(stamps, poses):
        got.setdefault(s, p.pose.position.x)
    assert got == expected
