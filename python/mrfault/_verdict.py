"""The verdicts of the decision stage (:class:`mrfault.Monitor`, :func:`mrfault.detect`)."""

from __future__ import annotations

from enum import IntEnum

__all__ = ["Verdict"]


class Verdict(IntEnum):
    """What a decision stage concludes at a sample (the codes of ``Detection.verdict``).

    ``UNDETERMINED`` while the building barely moves or, for the monitor's sequential
    test, during its warm-up; ``HEALTHY`` while no alarm is raised; ``STIFFNESS`` or
    ``DAMPING`` while the alarm of that kind is raised (for the monitor: its sequential
    test has confirmed the estimated ``|dA|`` above the kind's threshold and not yet seen
    it fall back). ``COIL`` and ``STUCK_VOLTAGE`` are the MR
    damper's voltage faults, named by :func:`mrfault.detect` given a ``damper``: no
    effective voltage whatever is commanded, or one stuck at another level. ``FAULT``:
    the isolator changed and the kind is not named yet (``stage="glr"`` raises it first
    and names stiffness or damping once the data separate the two). ``SENSOR``: a sensor's
    gain changed, not the isolator (the redundant set ``x, phi, a_base, a_ground``; the
    alarm's ``sensor`` names the channel, docs/sensors.md); an isolator fault at the same
    sample takes precedence in the verdict, and each has its own alarm event.
    """

    UNDETERMINED = -1
    HEALTHY = 0
    STIFFNESS = 1
    DAMPING = 2
    COIL = 3
    STUCK_VOLTAGE = 4
    FAULT = 5
    SENSOR = 6

    def __str__(self) -> str:
        # ``Verdict.STIFFNESS`` on every Python version: 3.11 changed ``str()`` of an
        # IntEnum member to the integer's (``"1"``), which reads as a bare code in logs.
        return f"{type(self).__name__}.{self.name}"
