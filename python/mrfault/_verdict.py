"""The verdicts of the fault estimator, :class:`mrfault.FaultEstimator`."""

from __future__ import annotations

from enum import IntEnum

__all__ = ["Verdict"]


class Verdict(IntEnum):
    """What the fault estimator concludes at a sample (the codes of ``FaultEstimates.verdict``).

    ``UNDETERMINED`` while less than one memory of samples has been seen or the building
    barely moves; ``HEALTHY`` while both estimated fault sizes stay within the threshold;
    ``STIFFNESS`` or ``DAMPING`` for the kind whose estimated ``|dA|`` exceeds it (the
    larger one if both do).
    """

    UNDETERMINED = -1
    HEALTHY = 0
    STIFFNESS = 1
    DAMPING = 2

    def __str__(self) -> str:
        # ``Verdict.STIFFNESS`` on every Python version: 3.11 changed ``str()`` of an
        # IntEnum member to the integer's (``"1"``), which reads as a bare code in logs.
        return f"{type(self).__name__}.{self.name}"
