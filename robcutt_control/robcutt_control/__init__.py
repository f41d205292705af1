"""ADRC subcontrollers and fuzzy fin allocation of RobCutt-II (Sec. III-B, Sec. V).

Pure numpy modules: no rclpy import anywhere below this package except in ``nodes``.
"""
