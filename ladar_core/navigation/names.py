"""The odometry's revisit modes and their default, with no numpy: the ``ladar`` command's parser
takes them from here, :class:`~ladar_core.navigation.odometry.OdometryConfig` from here too."""

REVISIT_MODES = ("full-turn", "always", "never")
DEFAULT_REVISIT = "full-turn"
