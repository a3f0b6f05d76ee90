"""Reading and writing files: CARMEN laser logs, ROS bags of LaserScan, TUM trajectories,
trajectory CSV, scene JSON, reference relations, quadrotor command files.

Every reader raises :class:`FileFormatError` naming the file and line on malformed input;
the CARMEN reader can instead skip bad lines and count them (``strict=False``).
"""

from .carmen import LaserLog, SkippedLine, read_carmen, write_carmen
from .commands import CommandFile, read_command_file, write_command_file
from .errors import FileFormatError
from .relations import Relations, read_relations
from .rosbag import read_rosbag_scans, write_rosbag_scans
from .scene_json import read_scene, write_scene
from .sensor_json import read_sensor, write_sensor
from .trajectory_csv import read_trajectory_csv, write_trajectory_csv
from .tum import TumTrajectory, read_tum, write_tum

__all__ = [
    "CommandFile",
    "FileFormatError",
    "LaserLog",
    "Relations",
    "SkippedLine",
    "TumTrajectory",
    "read_carmen",
    "read_command_file",
    "read_relations",
    "read_rosbag_scans",
    "read_scene",
    "read_sensor",
    "read_trajectory_csv",
    "read_tum",
    "write_carmen",
    "write_command_file",
    "write_rosbag_scans",
    "write_scene",
    "write_sensor",
    "write_trajectory_csv",
    "write_tum",
]
