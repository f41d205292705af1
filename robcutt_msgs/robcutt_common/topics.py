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

# Inputs that must have exactly one publisher (the tracker; each controller; the
# combiner of the efforts): a node subscribed to one of them reports a second publishing
# node as an ERROR on /diagnostics and in its log (fin_command has its own guard in the
# fin driver: commands from the allocation only).
SINGLE_PUBLISHER = (POSE, ODOMETRY, SURGE_EFFORT, HEADING_EFFORT, DEPTH_EFFORT, WRENCH)

# Frame ids. Both frames are z-down, so REP-103/REP-105 ask for the _ned / _frd suffixes:
# the earth frame is x north-ish (any fixed horizontal axis), y 90 deg clockwise of x seen
# from above, z = depth (down); the body frame is x forward, y starboard, z down.
EARTH_FRAME = 'world_ned'
BODY_FRAME = 'base_link_frd'
