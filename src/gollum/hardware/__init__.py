"""From simulation to the robot: learning and running MORF over ROS 1
(docs/hardware.md); the ROS transport lives with MORF
(:mod:`gollum.envs.morf.ros_transport`).

``gollum/MORF-ros-v0`` (:class:`gollum.envs.morf.ros.RosMorfEnv`) meets the
env contract over ROS topics; ``gollum ros-sim`` serves the simulated MORF on
the same topics; ``gollum ros-learn`` / ``gollum ros-run`` learn or run over
them. ROS itself comes from Debian's packages (``make ros``).
"""
