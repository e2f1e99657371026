"""A result as OpenSim Storage (``.sto``), motion (``.mot``) or CSV table, and a reader of the Storage format.

OpenSim's text Storage format (its ``STOFileAdapter`` / legacy ``Storage``): a header of lines, ``key=value`` pairs
among them (``version=1``, ``nRows``, ``nColumns`` counting the time column, ``inDegrees``), closed by
``endheader``; then one tab-separated line of column labels starting with ``time`` and one line per sample.
``.mot`` files are the same format holding the model's coordinates (angles in degrees when ``inDegrees=yes``).

A ``.mot`` motion holds the skeleton's coordinates under the OpenSim model's names (``ball_x``, ``ball_z``,
``ball``, ``ankle``, ... ; :mod:`leglab.outputs.opensim`).  The *display* table is for reading and plotting, not
OpenSim's states (those are :func:`leglab.outputs.opensim.write_states`: radians under state paths, what
``StatesTrajectory`` loads; ``leglab jump --sto``).  Display columns (SI units; angles in degrees with
``in_degrees``): the joint angles under the model's joint names, the root's translation where the model
has one (``ball_tx``, ``ball_ty`` for the long jumper's ball), the whole-body COM (``com_x``, ``com_y``), per muscle
``<m>/excitation`` (STIM), ``<m>/activation`` (Hatze active state q), ``<m>/fiber_length`` (l_CE, m),
``<m>/tendon_force`` (F_SE, N), and the ground reaction force ``ground_force_vx``, ``ground_force_vy`` (N;
OpenSim's external-load naming).  Names with a slash follow OpenSim 4's state-variable paths so the columns map onto
an OpenSim model's muscles.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from leglab.results import MuscleJumpResult
from leglab.util.io import atomic_path

#: what a Storage file of this module holds: the display table, or the motion (coordinates)
KINDS = ("display", "motion")


def table(result, kind: str = "display"):
    """(labels, data (n, len(labels)), angular column mask) of ``result`` for a Storage file of ``kind``.

    ``"motion"``: time and the skeleton's coordinates (root x, root height, foot angle, joints: the names of the
    ``.osim`` models, :mod:`leglab.outputs.opensim`), so the file drives the OpenSim model; ``"display"``: joint
    angles, root translation, COM, muscle and GRF columns.  Angles stay in rad here; :func:`write_storage` converts
    them.
    """
    if kind not in KINDS:
        hint = " (OpenSim's states: leglab.outputs.opensim.write_states)" if kind == "states" else ""
        raise ValueError(f"kind = {kind!r} is unknown; expected one of {list(KINDS)}{hint}")
    if kind == "motion" and getattr(result, "coordinates", ()):
        # OpenSim's motion: the skeleton's coordinates under the .osim model's names (leglab.outputs.opensim)
        n = len(result.coordinates)
        return (["time", *result.coordinates], np.column_stack([result.t, result.coordinate_values]),
                np.array([False, False, False] + [True] * (n - 2)))
    cols, labels, angular = [np.asarray(result.t, float)], ["time"], [False]
    if result.joint_angles is not None:
        for j, name in enumerate(result.joint_names):
            cols.append(result.joint_angles[:, j])
            labels.append(name)
            angular.append(True)
    ball = getattr(result, "ball", None)
    if ball is not None:
        cols += [ball[:, 0], ball[:, 1]]
        labels += ["ball_tx", "ball_ty"]
        angular += [False, False]
    if kind == "display":
        cols += [result.com[:, 0], result.com[:, 1]]
        labels += ["com_x", "com_y"]
        angular += [False, False]
        for m in result.muscles:
            for key, what in (("stim", "excitation"), ("q", "activation"), ("lce", "fiber_length"),
                              ("fse", "tendon_force")):
                cols.append(getattr(result, key)[m])
                labels.append(f"{m}/{what}")
                angular.append(False)
        cols += [result.grf[:, 0], result.grf[:, 1]]
        labels += ["ground_force_vx", "ground_force_vy"]
        angular += [False, False]
    return labels, np.column_stack(cols), np.array(angular)


def _check_suffix(path: Path, suffixes) -> None:
    if path.suffix.lower() not in suffixes:
        raise ValueError(f"output file {str(path)!r} must end in {' or '.join(suffixes)}")


def write_storage(result: MuscleJumpResult, path: str | os.PathLike, kind: str = "display",
                  in_degrees: bool = True) -> Path:
    """Write a jump as a table in OpenSim's Storage format, atomically: the display table or the motion.

    Display columns: time, joint angles, ball_tx/ty, com_x/y, then per muscle excitation, activation, fiber_length
    and tendon_force, and the GRF (ground_force_vx/vy) -- to read and plot, not OpenSim's states
    (:func:`leglab.outputs.opensim.write_states`); ``kind="motion"`` writes the coordinates alone.

    Args:
        result: a squat or long jump.
        path: ``.sto`` (states) or ``.mot`` (motion).
        kind: ``"display"`` or ``"motion"``.
        in_degrees: joint angles in degrees (OpenSim's ``inDegrees=yes``).

    Returns:
        The path written.
    """
    path = Path(path)
    _check_suffix(path, (".sto", ".mot"))
    labels, data, angular = table(result, kind)
    if in_degrees:
        data = data.copy()
        data[:, angular] = np.degrees(data[:, angular])
    name = f"leglab {result.model} {'coordinates' if kind == 'motion' else 'display table'}"
    return write_table(path, labels, data, name, in_degrees=in_degrees)


def write_table(path: str | os.PathLike, labels, data: np.ndarray, name: str, *, in_degrees: bool,
                suffixes=(".sto", ".mot")) -> Path:
    """The one Storage writer: ``labels`` (``time`` first) and ``data`` (rows) under OpenSim's header, atomically.

    Args:
        path: the file.
        labels: column labels.
        data: (rows, columns) values, angles already in the unit ``in_degrees`` states.
        name: the header's first line.
        in_degrees: what ``inDegrees`` says.
        suffixes: the allowed file endings.

    Returns:
        The path written.
    """
    path = Path(path)
    _check_suffix(path, suffixes)
    header = [name, "version=1", f"nRows={data.shape[0]}", f"nColumns={data.shape[1]}",
              f"inDegrees={'yes' if in_degrees else 'no'}", "",
              "Units are S.I. units (second, meters, Newtons, ...)",
              f"Angles are in {'degrees' if in_degrees else 'radians'}.", "", "endheader"]
    lines = header + ["\t".join(labels)] + ["\t".join(_fmt(v) for v in row) for row in data]
    with atomic_path(path, suffix=path.suffix) as tmp:
        Path(tmp).write_text("\n".join(lines) + "\n")
    return path


def write_csv(result: MuscleJumpResult, path: str | os.PathLike, in_degrees: bool = False) -> Path:
    """Write the display table of :func:`write_storage` as CSV (one header line of labels), atomically.

    Args:
        result: a squat or long jump.
        path: the ``.csv`` file.
        in_degrees: joint angles in degrees (default rad).

    Returns:
        The path written.
    """
    path = Path(path)
    _check_suffix(path, (".csv",))
    labels, data, angular = table(result, "display")
    if in_degrees:
        data = data.copy()
        data[:, angular] = np.degrees(data[:, angular])
        labels = [f"{lab}_deg" if a else lab for lab, a in zip(labels, angular)]
    lines = [",".join(labels)] + [",".join(_fmt(v) for v in row) for row in data]
    with atomic_path(path, suffix=".csv") as tmp:
        Path(tmp).write_text("\n".join(lines) + "\n")
    return path


def _fmt(v: float) -> str:
    return repr(float(v)) if math.isfinite(v) else "nan"


def _is_number(x: str) -> bool:
    try:
        float(x)
        return True
    except ValueError:
        return False


def read_storage(path: str | os.PathLike) -> tuple[dict, list, np.ndarray]:
    """Read an OpenSim Storage / motion file (this module's or OpenSim's).

    Reads ``key=value`` header lines up to ``endheader`` (also the legacy ``datarows N`` / ``datacolumns N``), then
    the label line and the rows.

    Args:
        path: the ``.sto`` / ``.mot`` file.

    Returns:
        (header dict, column labels, data array (rows, columns)).

    Raises:
        ValueError: naming the file when the table does not match its header.
    """
    from leglab.util.io import read_text
    path = Path(path)
    name = f"storage file {str(path)!r}"
    text = read_text(path, "storage file").splitlines()
    header, i = _storage_header(text, name)
    rows = [(n + 1, ln) for n, ln in enumerate(text[i + 1:], start=i + 1) if ln.strip()]
    if not rows:
        raise ValueError(f"{name} has no column labels after 'endheader' (line {i + 1})")
    labels = _cells(rows[0][1])
    data = np.array([_storage_row(name, line_no, ln, len(labels)) for line_no, ln in rows[1:]],
                    float).reshape(-1, len(labels))
    for key, n in (("nRows", data.shape[0]), ("nColumns", data.shape[1])):
        if key in header:
            try:
                stated = int(header[key])
            except ValueError:
                raise ValueError(f"{name}: header {key}={header[key][:40]!r} is not a whole number") from None
            if stated != n:
                raise ValueError(f"{name}: header {key}={stated} but the table has {n}")
    return header, labels, data


def _storage_header(text: list, name: str) -> tuple[dict, int]:
    """(``key=value`` header, index of the ``endheader`` line); the legacy ``datarows N`` / ``datacolumns N`` too."""
    header, i = {}, 0
    while i < len(text) and text[i].strip() != "endheader":
        line = text[i].strip()
        if "=" in line:
            k, v = line.split("=", 1)
            header[k.strip()] = v.strip()
        elif line.split(" ")[0] in ("datarows", "datacolumns") and len(line.split()) == 2:
            header[{"datarows": "nRows", "datacolumns": "nColumns"}[line.split()[0]]] = line.split()[1]
        i += 1
    if i == len(text):
        raise ValueError(f"{name} has no 'endheader' line")
    return header, i


def _cells(line: str) -> list:
    return line.split("\t") if "\t" in line else line.split()


def _storage_row(name: str, line_no: int, line: str, n_labels: int) -> list:
    """One data row as floats, or a ValueError naming the file, the line and what is wrong."""
    cells = _cells(line)
    if len(cells) != n_labels:
        raise ValueError(f"{name}, line {line_no}: {len(cells)} values for {n_labels} columns "
                         "(a truncated or garbled row)")
    try:
        return [float(x) for x in cells]
    except ValueError:
        bad = next(x for x in cells if not _is_number(x))
        what = "an empty value (a truncated row)" if not bad.strip() else f"{bad[:40]!r} is not a number"
        raise ValueError(f"{name}, line {line_no}: {what}") from None
