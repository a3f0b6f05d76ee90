"""The vehicle: the non-linear quadrotor and its flight profiles 1-4.

The thesis (section 3.2, "Quadrotor Simulator") places the scanner on a flying vehicle with a
"non linear quadrotor simulator developed at the ANT Center" driven by "four command inputs for
the duration of the flight ... roll, pitch, and yaw angles, along with a thrust reference for
vertical movement"; a quadrotor with a heavy payload "will use angles less than 5 degrees with
possible aggressive maneuvers accomplished using angles up to approximately 10 degrees". That
simulator is not published, so this package stands in for it. What is where:

* :mod:`~ladar_core.vehicle.params` — :class:`QuadrotorParams`: mass, inertia, a
  plus-configuration rotor layout, rotor thrust and drag-torque coefficients, first-order motors
  with speed limits, linear and rotational drag (a 4.5 kg vehicle carrying a 2 kg scanner).
* :mod:`~ladar_core.vehicle.control` — the gains of the flight controllers:
  :class:`AttitudeController` (tracks the commanded roll, pitch and yaw, passes the thrust
  through) and :class:`PositionController` (the outer loop that designs command files).
* :mod:`~ladar_core.vehicle.commands` — :class:`CommandSeries`, the roll, pitch, yaw and thrust
  commands held from each time stamp to the next, and their files (:func:`read_commands`,
  :func:`write_commands`; the format is :mod:`ladar_core.io.commands`).
* :mod:`~ladar_core.vehicle.dynamics` — the closed-loop rigid-body model
  (:func:`state_derivative`, the state :data:`STATE_FIELDS`, the rotor layout, the mixer
  :func:`allocation_matrix`, :func:`hover_state`) and its fixed-step RK4 replay of commands,
  :func:`simulate_flight` and :func:`simulate_flights`, giving a :class:`Flight`.
* :mod:`~ladar_core.vehicle.clearance` — :func:`wall_clearance`, :func:`check_clearance` and
  :func:`flight_summary`: a flight against the walls, floor and ceiling of a scene.
* :mod:`~ladar_core.vehicle.design` — how the command files were made:
  :func:`reference_from_waypoints` (a :class:`FlightReference`), :func:`design_commands` (an
  outer position loop flies it and records its commands), :func:`design_profiles` and
  :func:`write_profiles` for Profiles 1-4.
* :mod:`~ladar_core.vehicle.builtin_profiles` — :data:`PROFILE_NAMES` and
  :func:`builtin_profile`: the thesis's Profiles 1-4 replayed from their command files, package
  data in ``ladar_core/vehicle/profiles/`` (:func:`profile_file`, :func:`profile_commands`), kept
  in memory and, with ``LADAR_CACHE_DIR`` set, on disk.
* ``python -m ladar_core.vehicle --write-profiles DIR`` (:mod:`~ladar_core.vehicle.__main__`)
  designs Profiles 1-4 and writes their command files.

The names below are those a user needs; each module's ``__all__`` lists the rest.

They are imported on first use (PEP 562): :data:`PROFILE_NAMES` needs no numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

if TYPE_CHECKING:
    from .builtin_profiles import (
        CACHE_ENV,
        PROFILE_NAMES,
        builtin_profile,
        profile_commands,
        profile_file,
    )
    from .clearance import check_clearance, flight_summary, wall_clearance
    from .commands import COMMAND_COLUMNS, CommandSeries, read_commands, write_commands
    from .control import AttitudeController, PositionController
    from .design import (
        PROFILE_DESIGN,
        PROFILE_SHIFT,
        PROFILE_WAYPOINTS,
        FlightReference,
        design_commands,
        design_profiles,
        reference_from_waypoints,
        write_profiles,
    )
    from .dynamics import (
        STATE_FIELDS,
        Flight,
        allocation_matrix,
        hover_state,
        simulate_flight,
        simulate_flights,
        state_derivative,
    )
    from .params import QuadrotorParams

_PUBLIC = {
    "CACHE_ENV": "ladar_core.vehicle.builtin_profiles",
    "PROFILE_NAMES": "ladar_core.vehicle.names",
    "builtin_profile": "ladar_core.vehicle.builtin_profiles",
    "profile_commands": "ladar_core.vehicle.builtin_profiles",
    "profile_file": "ladar_core.vehicle.builtin_profiles",
    "check_clearance": "ladar_core.vehicle.clearance",
    "flight_summary": "ladar_core.vehicle.clearance",
    "wall_clearance": "ladar_core.vehicle.clearance",
    "COMMAND_COLUMNS": "ladar_core.vehicle.commands",
    "CommandSeries": "ladar_core.vehicle.commands",
    "read_commands": "ladar_core.vehicle.commands",
    "write_commands": "ladar_core.vehicle.commands",
    "AttitudeController": "ladar_core.vehicle.control",
    "PositionController": "ladar_core.vehicle.control",
    "PROFILE_DESIGN": "ladar_core.vehicle.design",
    "PROFILE_SHIFT": "ladar_core.vehicle.design",
    "PROFILE_WAYPOINTS": "ladar_core.vehicle.design",
    "FlightReference": "ladar_core.vehicle.design",
    "design_commands": "ladar_core.vehicle.design",
    "design_profiles": "ladar_core.vehicle.design",
    "reference_from_waypoints": "ladar_core.vehicle.design",
    "write_profiles": "ladar_core.vehicle.design",
    "STATE_FIELDS": "ladar_core.vehicle.dynamics",
    "Flight": "ladar_core.vehicle.dynamics",
    "allocation_matrix": "ladar_core.vehicle.dynamics",
    "hover_state": "ladar_core.vehicle.dynamics",
    "simulate_flight": "ladar_core.vehicle.dynamics",
    "simulate_flights": "ladar_core.vehicle.dynamics",
    "state_derivative": "ladar_core.vehicle.dynamics",
    "QuadrotorParams": "ladar_core.vehicle.params",
}
"""Each public name and the module it lives in (imported on first use)."""

__all__ = [
    "CACHE_ENV",
    "COMMAND_COLUMNS",
    "PROFILE_DESIGN",
    "PROFILE_NAMES",
    "PROFILE_SHIFT",
    "PROFILE_WAYPOINTS",
    "STATE_FIELDS",
    "AttitudeController",
    "CommandSeries",
    "Flight",
    "FlightReference",
    "PositionController",
    "QuadrotorParams",
    "allocation_matrix",
    "builtin_profile",
    "check_clearance",
    "design_commands",
    "design_profiles",
    "flight_summary",
    "hover_state",
    "profile_commands",
    "profile_file",
    "read_commands",
    "reference_from_waypoints",
    "simulate_flight",
    "simulate_flights",
    "state_derivative",
    "wall_clearance",
    "write_commands",
    "write_profiles",
]


__getattr__, __dir__ = lazy_exports(globals(), _PUBLIC)
