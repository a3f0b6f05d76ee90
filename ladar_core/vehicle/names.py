"""The names of the quadrotor's built-in flight profiles, with no numpy: the ``ladar`` command's
parser takes them from here, :mod:`~ladar_core.vehicle.builtin_profiles` too."""

PROFILE_NAMES = ("profile1", "profile2", "profile3", "profile4")
