"""Sensor files: a line-scanning laser described in JSON (schema ``ladar-sensor``), for
``ladar simulate --sensor FILE.json`` and :func:`ladar_core.sim.simulate.simulate_run`.

A document in the style of the scene files (:mod:`ladar_core.io.scene_json`), each number's unit
in its name::

    {
      "schema": "ladar-sensor",
      "version": 1,
      "name": "my-scanner",
      "description": "a 270 deg scanner at 40 Hz",
      "field_of_view_deg": 270.0,
      "angular_resolution_deg": 0.25,
      "start_angle_deg": -135.0,
      "min_range_m": 0.05,
      "max_range_m": 30.0,
      "range_sigma_m": 0.03,
      "scan_rate_hz": 40.0,
      "systematic_error_m": 0.0,
      "range_resolution_m": 0.001
    }

Required: ``schema``, ``version``, ``field_of_view_deg`` (up to 360; 360 is a full turn whose
first beam is not repeated), ``angular_resolution_deg`` (the field of view must be a whole
number of steps), ``max_range_m``, ``range_sigma_m`` (the 1-sigma range noise simulated by
default), and the rate, as ``scan_rate_hz`` or as ``scan_period_s`` (one of them: the time one
sweep takes). Optional: ``name`` (default: the file's name without ``.json``), ``description``,
``start_angle_deg`` (default 0 for a full turn, else minus half the field of view: centred on the
sensor's forward x axis), ``min_range_m``, ``systematic_error_m`` and ``range_resolution_m`` (the
range quantization step; 0: none), each 0 by default. Angles are degrees counter-clockwise from
the sensor's x axis, converted with :func:`math.radians`; any other field is refused (a
misspelt field would otherwise be silently left at its default).
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any

from ..sim.sensors import FULL_TURN, SensorModel
from .errors import FileFormatError, open_text, read_json_object

__all__ = [
    "SENSOR_SCHEMA",
    "SENSOR_VERSION",
    "read_sensor",
    "sensor_from_dict",
    "sensor_to_dict",
    "write_sensor",
]

SENSOR_SCHEMA = "ladar-sensor"
SENSOR_VERSION = 1

_REQUIRED = ("field_of_view_deg", "angular_resolution_deg", "max_range_m", "range_sigma_m")
_OPTIONAL = ("start_angle_deg", "min_range_m", "systematic_error_m", "range_resolution_m")
_RATE = ("scan_rate_hz", "scan_period_s")
_TEXT = ("schema", "version", "name", "description")
_KNOWN = (*_TEXT, *_REQUIRED, *_RATE, *_OPTIONAL)


class _FieldError(ValueError):
    """A bad field of a sensor document: ``field`` names it."""

    def __init__(self, field: str | None, reason: str):
        self.field = field
        super().__init__(reason if field is None else f"field {field!r}: {reason}")


def sensor_to_dict(sensor: SensorModel) -> dict[str, Any]:
    """A sensor model as a JSON-ready ``ladar-sensor`` document (version 1).

    Parameters
    ----------
    sensor : SensorModel

    Returns
    -------
    dict
        Angles in degrees, ranges in metres, the rate in Hz (see the module docstring).
    """
    if not isinstance(sensor, SensorModel):
        raise TypeError(f"Expected a SensorModel, got {type(sensor).__name__}")
    return {
        "schema": SENSOR_SCHEMA,
        "version": SENSOR_VERSION,
        "name": sensor.name,
        "description": sensor.description,
        "field_of_view_deg": math.degrees(sensor.field_of_view),
        "angular_resolution_deg": math.degrees(sensor.angular_resolution),
        "start_angle_deg": math.degrees(sensor.start_angle),
        "min_range_m": sensor.min_range,
        "max_range_m": sensor.max_range,
        "range_sigma_m": sensor.range_sigma,
        "scan_rate_hz": sensor.scan_rate,
        "systematic_error_m": sensor.systematic_error,
        "range_resolution_m": sensor.range_resolution,
    }


def _number(doc: dict, field: str) -> float:
    value = doc[field]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _FieldError(field, f"expected a number, got {json.dumps(value)[:40]}")
    if not math.isfinite(value):
        raise _FieldError(field, f"expected a finite number, got {value!r}")
    return float(value)


def _check(field: str, value: float, ok: bool, expected: str) -> float:
    if not ok:
        raise _FieldError(field, f"expected {expected}, got {value!r}")
    return value


def sensor_from_dict(doc: Any, *, name: str = "sensor") -> SensorModel:
    """Build a sensor model from a ``ladar-sensor`` document (:func:`sensor_to_dict`).

    Parameters
    ----------
    doc : dict
        The parsed JSON document.
    name : str
        The model's name when the document has none.

    Returns
    -------
    SensorModel

    Raises
    ------
    ValueError
        Naming the field: a missing required field, a value that is not a finite number or out
        of its range, both or neither of ``scan_rate_hz`` and ``scan_period_s``, a field of
        view that is not a whole number of steps, an unknown field; or a document that is not
        a ``ladar-sensor`` of a known version.
    """
    if not isinstance(doc, dict) or doc.get("schema") != SENSOR_SCHEMA:
        raise _FieldError(
            "schema", f"not a {SENSOR_SCHEMA!r} document (missing or wrong 'schema' field)"
        )
    if doc.get("version") != SENSOR_VERSION:
        raise _FieldError(
            "version",
            f"unsupported sensor version {doc.get('version')!r}; expected {SENSOR_VERSION}",
        )
    unknown = [key for key in doc if key not in _KNOWN]
    if unknown:
        raise _FieldError(
            str(unknown[0]), f"unknown field; the fields of a sensor are {', '.join(_KNOWN)}"
        )
    for field in _REQUIRED:
        if field not in doc:
            raise _FieldError(field, "missing (a required field)")
    rates = [field for field in _RATE if field in doc]
    if len(rates) != 1:
        raise _FieldError(
            rates[1] if rates else "scan_rate_hz",
            "give the rate as one of scan_rate_hz or scan_period_s"
            + (", not both" if rates else " (missing)"),
        )
    for field in ("name", "description"):
        if field in doc and not isinstance(doc[field], str):
            raise _FieldError(field, f"expected a string, got {json.dumps(doc[field])[:40]}")
    fov = _number(doc, "field_of_view_deg")
    _check("field_of_view_deg", fov, 0 < fov <= 360, "a field of view in (0, 360] degrees")
    step = _number(doc, "angular_resolution_deg")
    _check("angular_resolution_deg", step, 0 < step <= fov, "a step in (0, field_of_view_deg]")
    steps = fov / step
    if abs(steps - round(steps)) > 1e-6 * max(steps, 1.0):
        raise _FieldError(
            "angular_resolution_deg",
            f"the field of view, {fov!r} deg, is not a whole number of {step!r} deg steps "
            f"({steps:.4f})",
        )
    full_turn = math.radians(fov) >= FULL_TURN - 1e-9
    start = _number(doc, "start_angle_deg") if "start_angle_deg" in doc else None
    if start is None:
        start = 0.0 if full_turn else -0.5 * fov
    max_range = _number(doc, "max_range_m")
    _check("max_range_m", max_range, max_range > 0, "a positive range in metres")
    min_range = _number(doc, "min_range_m") if "min_range_m" in doc else 0.0
    _check(
        "min_range_m", min_range, 0 <= min_range < max_range, "a range in [0, max_range_m) metres"
    )
    (rate_field,) = rates
    rate = _number(doc, rate_field)
    _check(rate_field, rate, rate > 0, "a positive number")
    sigma = _number(doc, "range_sigma_m")
    _check("range_sigma_m", sigma, sigma >= 0, "a non-negative 1-sigma in metres")
    extras = {}
    for field in ("systematic_error_m", "range_resolution_m"):
        value = _number(doc, field) if field in doc else 0.0
        extras[field] = _check(field, value, value >= 0, "a non-negative number of metres")
    return SensorModel(
        name=doc.get("name", name),
        description=doc.get("description", ""),
        field_of_view=math.radians(fov),
        angular_resolution=math.radians(step),
        start_angle=math.radians(start),
        max_range=max_range,
        min_range=min_range,
        scan_rate=rate if rate_field == "scan_rate_hz" else 1.0 / rate,
        range_sigma=sigma,
        systematic_error=extras["systematic_error_m"],
        range_resolution=extras["range_resolution_m"],
    )


def _line_of(text: str, field: str | None) -> int | None:
    """The 1-based line on which ``field`` is first given as a key in ``text``, if any."""
    if field is None:
        return None
    match = re.search(rf'"{re.escape(field)}"\s*:', text)
    return None if match is None else text.count("\n", 0, match.start()) + 1


def read_sensor(path: str | os.PathLike[str]) -> SensorModel:
    """Read a sensor JSON file (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        A ``ladar-sensor`` JSON file (``.bz2`` and ``.gz`` are decompressed).

    Returns
    -------
    SensorModel
        Named by the document's ``name``, else by the file's name without ``.json``.

    Raises
    ------
    FileFormatError
        Naming the file, and the field (with its line) that is missing, not a number or out of
        range; or the line where the text stops being JSON.
    """
    path = os.fspath(path)
    doc, text = read_json_object(path)
    stem = Path(path).name.split(".json")[0] or "sensor"
    try:
        return sensor_from_dict(doc, name=stem)
    except _FieldError as exc:
        raise FileFormatError(path, _line_of(text, exc.field), str(exc)) from None
    except ValueError as exc:  # what SensorModel itself refuses
        raise FileFormatError(path, None, str(exc)) from None


def write_sensor(path: str | os.PathLike[str], sensor: SensorModel) -> None:
    """Write a sensor model as a ``ladar-sensor`` JSON file (whole or not at all).

    Parameters
    ----------
    path : str or os.PathLike
    sensor : SensorModel
    """
    document = sensor_to_dict(sensor)
    with open_text(path, "w") as out:
        json.dump(document, out, indent=2)
        out.write("\n")
