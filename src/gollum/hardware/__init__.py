"""From simulation to the robot: MORF over ROS 1 (docs/hardware.md).

``gollum/MORF-ros-v0`` (:class:`gollum.envs.morf.ros.RosMorfEnv`) meets the
env contract over ROS topics; ``gollum ros-sim`` serves the simulated MORF on
the same topics; ``gollum ros-learn`` / ``gollum ros-run`` learn or run over
them. ROS itself comes from Debian's packages (``make ros``).
"""
