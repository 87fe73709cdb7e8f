from typing import Optional, Sequence, Tuple

from ._native import (
    ClaimsResult as ClaimsResult,
    EnvelopeResult as EnvelopeResult,
    MapResult as MapResult,
    ParameterError as ParameterError,
    Params as Params,
    SimulationError as SimulationError,
    SimulationResult as SimulationResult,
    SweepResult as SweepResult,
    __version__ as __version__,
    claims as claims,
    map as map,
    simulate as simulate,
    sweep as sweep,
)

def envelope(
    signal: Sequence[float],
    sample_rate_hz: float,
    params: Params,
    *,
    band: Optional[Tuple[float, float]] = None,
    baseline: Optional[Sequence[float]] = None,
    unit: str = "m_per_s2",
) -> EnvelopeResult:
    """Envelope analysis of any 1-D sequence of samples, as `bearing envelope` makes it."""
