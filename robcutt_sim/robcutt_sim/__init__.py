"""Pure-Python simulator of RobCutt-II (no ROS imports).

Modules:

* :mod:`robcutt_sim.dynamics` - 4-DOF kinetic model, eq. (1) with the ERRATA's C(nu);
* :mod:`robcutt_sim.fins` - quasi-steady ribbon-fin thrust and the fin driver (limits, lag);
* :mod:`robcutt_sim.disturbances` - Gauss-Markov forces, slow current, reflected waves;
* :mod:`robcutt_sim.tracking` - the global visual tracking system (noise, latency, dropouts,
  velocities by differencing, as in Sec. VI);
* :mod:`robcutt_sim.vehicle` - the assembled vehicle stepped once per control period.

The ROS nodes that wrap these modules only convert messages and parameters.
"""
