"""Pure (ROS-free) guidance of RobCutt-II: helical path generation and LOS guidance.

Modules (Wang et al., "Three-Dimensional Helical Path Following of an Underwater
Biomimetic Vehicle-Manipulator System"):

* :mod:`robcutt_guidance.angles` -- ssgn and the angle of eqs. (4)/(10);
* :mod:`robcutt_guidance.helix` -- Algorithm 1, eqs. (2)-(5), and its parameters;
* :mod:`robcutt_guidance.path_error` -- the 3-step path-following error of Sec. VI;
* :mod:`robcutt_guidance.los` -- Algorithm 2, eqs. (6)-(10).

None of them imports rclpy; the ROS nodes only convert messages and call them.
"""
