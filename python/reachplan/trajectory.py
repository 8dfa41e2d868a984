"""The trajectory object every model returns.

A :class:`Trajectory` is an immutable function of time. ``traj(t, nu=0)`` evaluates the
``nu``-th time derivative at a scalar or an array ``t`` (seconds), like scipy's curves.

Units: positions in the unit of ``start``/``end`` (call it m), times in s, the ``nu``-th
derivative in m/s**nu.

Outside ``[start_time, end_time]`` the trajectory holds its boundary state: the position stays
at its value at the nearest end and every derivative (``nu >= 1``) is zero. For a movement that
does not end at rest this makes the derivatives jump at the ends. A NaN time gives NaN.

The class is compiled (``reachplan._core``): it holds the core's trajectory and evaluates it
over whole arrays; ``to_dataframe`` builds a pandas table and ``plot`` calls
:func:`reachplan.plotting.plot_trajectories`. Its subclasses
:class:`~reachplan.BoundaryTrajectory` and :class:`~reachplan.MinimumTimeTrajectory` add the
model's data.
"""

from __future__ import annotations

from . import _core

__all__ = ["Trajectory", "derivative_name", "MAX_SAMPLES"]

Trajectory = _core.Trajectory

MAX_SAMPLES: int = _core.MAX_SAMPLES
"""Largest number of samples one evaluation or sampling call makes (TooLargeError beyond)."""

derivative_name = _core.derivative_name
"""``derivative_name(nu)``: ``position``, ``velocity``, ... for nu = 0, 1, ...;
``derivative_<nu>`` beyond (the column names of ``sample`` and ``to_dataframe``)."""
