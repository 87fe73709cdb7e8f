"""bearing_dynamics: a rotor on a ball bearing with clearance, from Python.

The bindings of the bearing-dynamics Rust crates: the same runs as the ``bearing``
command line, with the same numbers bit for bit.

>>> import bearing_dynamics as b
>>> r = b.simulate(b.Params.paper().with_(speed_rpm=1200))
>>> r.summary["f_vc_hz"]
70.0

- ``Params``: a validated parameter set (``Params.paper()``, ``Params.from_toml``,
  ``p.with_(speed_rpm=3000)``, ``p.to_dict()``).
- ``simulate``: one operating point (time series as NumPy arrays, summary dict).
- ``sweep``, ``map``: bifurcation sweeps and regime maps (``table``: a dict of
  columns, ``pandas.DataFrame(result.table)``).
- ``envelope``: envelope analysis and defect diagnosis of any signal.
- ``claims``: the paper's claims, measured.

Bad input raises ``ParameterError`` (a ``ValueError``), a failed run
``SimulationError`` (a ``RuntimeError``). Long runs release the GIL, take a
``progress(fraction)`` callback and stop on Ctrl-C (``KeyboardInterrupt``).
"""

from __future__ import annotations

import numpy as _np

from ._native import (
    ClaimsResult,
    EnvelopeResult,
    MapResult,
    ParameterError,
    Params,
    SimulationError,
    SimulationResult,
    SweepResult,
    __version__,
    claims,
    map,
    simulate,
    sweep,
)
from ._native import envelope as _envelope

# What an error that is not about one field says about it (the raising code sets
# them on the instance when it is).
ParameterError.parameter = None
ParameterError.value = None
ParameterError.allowed = None

# `map` is left out of `__all__`: a star import would shadow the builtin.
__all__ = [
    "ClaimsResult",
    "EnvelopeResult",
    "MapResult",
    "ParameterError",
    "Params",
    "SimulationError",
    "SimulationResult",
    "SweepResult",
    "__version__",
    "claims",
    "envelope",
    "simulate",
    "sweep",
]


def envelope(signal, sample_rate_hz, params, *, band=None, baseline=None, unit="m_per_s2"):
    """Envelope analysis of ``signal`` (any 1-D sequence of numbers) sampled at
    ``sample_rate_hz``, for the bearing and speed of ``params``, as ``bearing
    envelope`` makes it; ``band=(lo, hi)`` in Hz, or the kurtogram's;
    ``baseline``, a healthy record at the same rate to judge the defect families
    against (``bearing envelope --baseline``)."""
    x = _np.ascontiguousarray(signal, dtype=_np.float64)
    if x.ndim != 1:
        e = ParameterError(f"signal = an array of shape {x.shape}: allowed: a 1-D sequence of samples")
        e.parameter, e.value, e.allowed = "signal", str(x.shape), "a 1-D sequence of samples"
        raise e
    if baseline is not None:
        baseline = _np.ascontiguousarray(baseline, dtype=_np.float64)
    return _envelope(x, float(sample_rate_hz), params, band=band, baseline=baseline, unit=unit)
