"""Type stubs of the private extension module rollmotion._rollcore (crates/rollcore-py)."""

from typing import Any, final

__all__ = ["DEFAULT_MAX_BYTES", "CoreModel", "__version__", "simulate"]

__version__: str
DEFAULT_MAX_BYTES: int

@final
class CoreModel:
    def __new__(
        cls,
        *,
        d1: float = 0.0,
        d2: float = 0.0,
        d3: float = 0.0,
        s2: float = 0.0,
        c1: float = 0.0,
        c3: float = 0.0,
        c5: float = 0.0,
        amplitude: float | None = None,
        frequency: float | None = None,
        phase: float = 0.0,
    ) -> CoreModel: ...
    def vanishing_stability_angle(self) -> float | None: ...

def simulate(
    model: CoreModel,
    x0: float,
    v0: float,
    *,
    t_end: float,
    dt: float,
    keep_every: int = 1,
    capsize_angle: float | None = None,
    max_bytes: int = ...,
) -> dict[str, Any]: ...
