"""Named line-scanning laser models.

Each model holds the beam geometry and the error figures of one scanner. Numbers come from the
thesis (Table 2.1 and section 2.3) and the makers' data sheets; where a data sheet gives a range
of settings, the setting the thesis used (or the one in the public logs) is the default.

===========  ======  =========  ========  =========  ========  ===========  ==========
model        FOV     step       rate      max range  1-sigma   systematic   resolution
===========  ======  =========  ========  =========  ========  ===========  ==========
LD-OEM 1000  360 deg 0.5 deg    10 Hz     100 m      25 mm     38 mm        3.9 mm
LMS-200      180 deg 1 deg      75 Hz     80 m       5 mm      15 mm        10 mm
LMS-100      270 deg 0.5 deg    50 Hz     18 m       12 mm     30 mm        1 mm
URG-04LX     240 deg 0.352 deg  10 Hz     4 m        10 mm     10 mm        1 mm
===========  ======  =========  ========  =========  ========  ===========  ==========

The LD-OEM 1000's scan rate is settable from 5 to 15 Hz; the thesis runs it at 10 Hz with 0.5 deg
steps over 360 deg. The thesis gives its range as "over 100 meters". The URG-04LX step is
360/1024 deg; its 682 beams span 681 steps (239.4 deg, the "240 deg" of its data sheet).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import check_real_fields
from ..frames import TWO_PI
from .names import SENSOR_NAMES

__all__ = ["SENSORS", "SensorModel", "get_sensor"]

FULL_TURN = TWO_PI


@dataclasses.dataclass(frozen=True)
class SensorModel:
    """Geometry and error figures of a line-scanning laser.

    Attributes
    ----------
    name : str
        Short name used on the command line (``ld-oem-1000``).
    field_of_view : float
        Angular span in radians; ``2 pi`` for a full revolution.
    angular_resolution : float
        Angle between consecutive beams in radians.
    start_angle : float
        Angle of the first beam in the sensor frame, radians, counter-clockwise from the sensor's
        x axis (forward).
    max_range : float
        Largest measurable range in metres; anything farther is "no return".
    min_range : float
        Smallest measurable range in metres.
    scan_rate : float
        Revolutions (scans) per second, Hz. The beams of one scan are spread over one period.
    range_sigma : float
        Statistical 1-sigma range error in metres (data sheet).
    systematic_error : float
        Systematic range error in metres (data sheet).
    range_resolution : float
        Range quantization step in metres (0 for none).
    description : str
        Human-readable model name.
    """

    name: str
    field_of_view: float
    angular_resolution: float
    start_angle: float
    max_range: float
    min_range: float
    scan_rate: float
    range_sigma: float
    systematic_error: float
    range_resolution: float
    description: str = ""

    def __post_init__(self):
        check_real_fields(self, ("field_of_view",), low=0.0, high=FULL_TURN + 1e-12, low_open=True)
        check_real_fields(
            self, ("angular_resolution",), low=0.0, high=self.field_of_view, low_open=True
        )
        check_real_fields(self, ("max_range", "scan_rate"), low=0.0, low_open=True)
        check_real_fields(self, ("min_range",), low=0.0, high=self.max_range, high_open=True)
        check_real_fields(self, ("range_sigma", "range_resolution"), low=0.0)
        check_real_fields(self, ("start_angle", "systematic_error"))

    @property
    def is_full_turn(self) -> bool:
        """True when the beams cover a whole revolution (the first and last beam are neighbours)."""
        return self.field_of_view >= FULL_TURN - 1e-9

    @property
    def n_beams(self) -> int:
        """Number of beams per scan."""
        steps = round(self.field_of_view / self.angular_resolution)
        return steps if self.is_full_turn else steps + 1

    @property
    def scan_period(self) -> float:
        """Duration of one revolution in seconds."""
        return 1.0 / self.scan_rate

    def beam_angles(self) -> np.ndarray:
        """Beam angles in the sensor frame.

        Returns
        -------
        numpy.ndarray, shape (n_beams,)
            Radians, increasing counter-clockwise from ``start_angle``. A partial field of view
            includes both ends; a full turn does not repeat the first beam.
        """
        return self.start_angle + self.angular_resolution * np.arange(self.n_beams)

    def beam_time_offsets(self) -> np.ndarray:
        """Time of each beam after the first one, seconds.

        The mirror turns at a constant rate, one revolution per ``scan_period``, so a beam's time
        is proportional to its angle from the first beam.

        Returns
        -------
        numpy.ndarray, shape (n_beams,)
        """
        return (self.beam_angles() - self.start_angle) / FULL_TURN * self.scan_period

    def replace(self, **changes) -> SensorModel:
        """A copy with some fields changed (for instance ``scan_rate=5``)."""
        return dataclasses.replace(self, **changes)


def _deg(value: float) -> float:
    return math.radians(value)


SENSORS: dict[str, SensorModel] = dict(
    zip(
        SENSOR_NAMES,
        (
            SensorModel(
                name=SENSOR_NAMES[0],  # ld-oem-1000
                description="SICK LD-OEM 1000 (the thesis's scanner)",
                field_of_view=FULL_TURN,
                angular_resolution=_deg(0.5),
                start_angle=0.0,
                max_range=100.0,
                min_range=0.5,
                scan_rate=10.0,
                range_sigma=0.025,
                systematic_error=0.038,
                range_resolution=0.0039,
            ),
            SensorModel(
                name=SENSOR_NAMES[1],  # lms-200
                description="SICK LMS-200 (the Intel and ACES logs)",
                field_of_view=_deg(180.0),
                angular_resolution=_deg(1.0),
                start_angle=_deg(-90.0),
                max_range=80.0,
                min_range=0.0,
                scan_rate=75.0,
                range_sigma=0.005,
                systematic_error=0.015,
                range_resolution=0.01,
            ),
            SensorModel(
                name=SENSOR_NAMES[2],  # lms-100
                description="SICK LMS-100",
                field_of_view=_deg(270.0),
                angular_resolution=_deg(0.5),
                start_angle=_deg(-135.0),
                max_range=18.0,
                min_range=0.5,
                scan_rate=50.0,
                range_sigma=0.012,
                systematic_error=0.030,
                range_resolution=0.001,
            ),
            SensorModel(
                name=SENSOR_NAMES[3],  # urg-04lx
                description="Hokuyo URG-04LX",
                field_of_view=_deg(681 * 360.0 / 1024.0),
                angular_resolution=_deg(360.0 / 1024.0),
                start_angle=_deg(-681 * 180.0 / 1024.0),
                max_range=4.0,
                min_range=0.02,
                scan_rate=10.0,
                range_sigma=0.010,
                systematic_error=0.010,
                range_resolution=0.001,
            ),
        ),
        strict=True,
    )
)


def get_sensor(name: str) -> SensorModel:
    """Look up a sensor model by name (case-insensitive; ``_`` and ``-`` are interchangeable).

    Raises
    ------
    KeyError
        Naming the known models when ``name`` is not one of them.
    """
    key = name.strip().lower().replace("_", "-")
    try:
        return SENSORS[key]
    except KeyError:
        known = ", ".join(sorted(SENSORS))
        raise KeyError(f"unknown sensor {name!r}; known sensors: {known}") from None
