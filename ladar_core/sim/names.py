"""The names of the built-in scenes, trajectories and sensor models, with no numpy: the ``ladar``
command's parser takes them from here, and :data:`~ladar_core.sim.scene.BUILTIN_SCENES`,
:data:`~ladar_core.sim.trajectory.BUILTIN_TRAJECTORIES` and
:data:`~ladar_core.sim.sensors.SENSORS` are keyed by them, in this order."""

BUILTIN_SCENE_NAMES = ("room100", "ant", "hallway")
BUILTIN_TRAJECTORY_NAMES = ("ant-loop", "ant-hover", "hallway-walk", "room100-point")
SENSOR_NAMES = ("ld-oem-1000", "lms-200", "lms-100", "urg-04lx")
