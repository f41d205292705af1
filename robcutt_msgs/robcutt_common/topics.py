"""Default topic names of the robcutt graph (relative: the namespace is set at bringup).

Every node takes these names relative to its namespace, so they can be remapped with
``--ros-args -r pose:=/tracker/pose``. A real vehicle that replaces the simulated one
publishes POSE and ODOMETRY, and consumes FIN_COMMAND.
"""
# tracking system (vehicle node or real tracker)
POSE = 'pose'                          # geometry_msgs/PoseStamped, earth frame
ODOMETRY = 'odometry'                  # nav_msgs/Odometry, pose + differentiated body twist
GROUND_TRUTH = 'ground_truth'          # nav_msgs/Odometry, simulation only
APPLIED_WRENCH = 'applied_wrench'      # geometry_msgs/WrenchStamped, fin forces, sim only
STEP_RECORD = 'step_record'            # robcutt_msgs/StepRecord, one per step, sim only
# path generator
GOAL = 'goal'                          # geometry_msgs/PointStamped, a new target
HELICAL_PATH = 'helical_path'          # robcutt_msgs/HelicalPath, transient local
PATH = 'helical_path/samples'          # nav_msgs/Path, for RViz / Foxglove, transient local
PATH_STATUS = 'path_generator/status'  # std_msgs/String, why the last goal was accepted/rejected
FOLLOW_HELIX = 'follow_helix'          # action robcutt_msgs/action/FollowHelix
MISSION_ACTIVE = 'mission/active'      # std_msgs/Bool, latched: false = fins in the safe command
# guidance
SETPOINT = 'guidance/setpoint'         # robcutt_msgs/GuidanceSetpoint, one per pose
# markers (visualization_msgs/MarkerArray, for RViz / Foxglove)
MARKERS_PATH = 'markers/path'          # helix, projection circles, target, gamma_g; latched
MARKERS_STATE = 'markers/state'        # vehicle, desired heading, look-ahead; per setpoint
# controllers: effort (geometry_msgs/WrenchStamped, one component set) and state
SURGE_EFFORT = 'surge/effort'          # wrench.force.x = tau_u [N]
HEADING_EFFORT = 'heading/effort'      # wrench.torque.z = tau_r [N m]
DEPTH_EFFORT = 'depth/effort'          # wrench.force.z = tau_w [N]
SURGE_STATE = 'surge/state'            # robcutt_msgs/ControllerState
HEADING_STATE = 'heading/state'
DEPTH_STATE = 'depth/state'
# allocation
WRENCH = 'wrench'                      # geometry_msgs/WrenchStamped, combined tau demand
FIN_COMMAND = 'fin_command'            # robcutt_msgs/FinCommand

# Every topic name above (for the namespace check: each must stay a valid ROS name).
ALL = (POSE, ODOMETRY, GROUND_TRUTH, APPLIED_WRENCH, GOAL, HELICAL_PATH, PATH, PATH_STATUS,
       FOLLOW_HELIX, MISSION_ACTIVE, SETPOINT, MARKERS_PATH, MARKERS_STATE, SURGE_EFFORT,
       HEADING_EFFORT, DEPTH_EFFORT, SURGE_STATE, HEADING_STATE, DEPTH_STATE, WRENCH,
       FIN_COMMAND)

# The one node that publishes each topic of the control chain (in the run's namespace).
# A subscriber of one of them takes its messages from that node only, by the publisher
# GID of each message (robcutt_ros.message_source.PublisherGuard): a message of any other
# publisher is dropped and the publisher named, as the launcher's monitor does for the
# topics it watches. ``node.input_publishers`` names other nodes (a real tracker).
PUBLISHERS = {
    POSE: 'vehicle', ODOMETRY: 'vehicle', GROUND_TRUTH: 'vehicle', APPLIED_WRENCH: 'vehicle',
    SETPOINT: 'guidance', SURGE_EFFORT: 'surge_controller',
    HEADING_EFFORT: 'heading_controller', DEPTH_EFFORT: 'depth_controller',
    WRENCH: 'fin_allocation', FIN_COMMAND: 'fin_allocation',
}

# Inputs that must have exactly one publisher (the tracker; each controller; the
# combiner of the efforts): a node subscribed to one of them reports a second publishing
# node as an ERROR on /diagnostics and in its log (fin_command has its own guard in the
# fin driver: commands from the allocation only).
SINGLE_PUBLISHER = (POSE, ODOMETRY, SURGE_EFFORT, HEADING_EFFORT, DEPTH_EFFORT, WRENCH)

# The inputs a node takes only from their publisher of PUBLISHERS (the control chain's);
# fin_command too, in the fin driver, whose own ``node.fin_command_publishers`` names them.
GUARDED = (POSE, ODOMETRY, SETPOINT, SURGE_EFFORT, HEADING_EFFORT, DEPTH_EFFORT, WRENCH)
ANY = '*'      # in node.input_publishers: any publisher (no check)


def input_publishers(spec: str) -> dict:
    """Parse ``node.input_publishers``: ``TOPIC=NODE[+NODE...]`` entries, comma-separated.

    Returns topic -> tuple of node names (relative to the node's namespace, or /ns/name;
    ``('*',)``: any publisher), over :data:`PUBLISHERS` for the topics not named. A TOPIC
    ``*`` sets every guarded input. Raises ValueError naming a bad entry.
    """
    out = {topic: (PUBLISHERS[topic],) for topic in GUARDED}
    for entry in (e.strip() for e in str(spec).split(',')):
        if not entry:
            continue
        topic, sep, nodes = entry.partition('=')
        topic = topic.strip()
        names = tuple(n.strip() for n in nodes.split('+') if n.strip())
        if not sep or not names or (topic not in GUARDED and topic != ANY):
            raise ValueError(f'node.input_publishers: {entry[:80]!r}: expected TOPIC=NODE'
                             f'[+NODE...] with TOPIC one of {list(GUARDED) + [ANY]}')
        for topic_name in (GUARDED if topic == ANY else (topic,)):
            out[topic_name] = names
    return out


# Frame ids. Both frames are z-down, so REP-103/REP-105 ask for the _ned / _frd suffixes:
# the earth frame is x north-ish (any fixed horizontal axis), y 90 deg clockwise of x seen
# from above, z = depth (down); the body frame is x forward, y starboard, z down.
EARTH_FRAME = 'world_ned'
BODY_FRAME = 'base_link_frd'
