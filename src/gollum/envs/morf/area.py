"""MORF's confined test area: where it starts, and what carries it back
(the walls of the area, turning away from the slope, a fall)."""

import numpy as np

LENGTH = 1.5
"""Length of the confined test area along the slope (m)."""
REAR = 0.4
"""Room behind the start: the area runs from s = −0.4 m to 1.5 m."""
HALF_WIDTH = 0.45
"""Half its width across the slope (m)."""
START_S = {"forward": 0.0, "backward": LENGTH - REAR, "left": 0.55, "right": 0.55}
"""Where the robot starts and is carried back to, per command: 1.5 m of room
in the walking direction (forward, backward), the middle of the area for
turning on the spot."""
MAX_HEADING = np.pi / 2
"""A robot facing more than 90° away from the slope direction is carried back
and set facing up the slope again: otherwise a heading-relative reward pays
for turning round and walking downhill."""
FALL_COS = 0.3
"""A robot whose up axis leans more than ≈ 72° from the ground normal fell over."""
