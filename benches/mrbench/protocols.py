"""The record sets and isolators of issue 21's protocols, shared by the evaluation benches
(``benches/eval_decision.py``, ``benches/eval_sensors.py``).

- Records: ``"peer"``, the six horizontal PEER records of ``mrfault evaluate``; or
  ``"stochastic"``, ``count`` draws of ``mf.records.stochastic`` (Clough-Penzien filtered
  white noise under a Saragoni-Hart envelope), record ``k`` from seed
  ``STOCHASTIC_SEED0 + k`` with the model's defaults (Kanai-Tajimi firm ground, 2.5 Hz and
  0.6, a 0.25 Hz high-pass, 30 s, expected Arias intensity 1.5 m/s). No one has tuned the
  detector to them: their seeds were fixed here before any was run.
- Isolators: ``"paper"``, ``mf.IsolatorParams()``; or ``"yielding"``, the lead-rubber
  bearing ``mf.bearings.lead_rubber_bearing()`` (yield displacement 1.5 cm, post-yield
  period 2.5 s, ``Qd/W`` 0.11, ``n`` 2), the detector's model exact (the plant's own
  parameters).
"""

from __future__ import annotations

import mrfault as mf
from mrfault.cli.commands import EVALUATE_RECORDS

#: The first seed of the stochastic records (record k: this + k).
STOCHASTIC_SEED0 = 2100
#: The prefix of a stochastic record's name; the rest is its seed.
STOCHASTIC_PREFIX = "stochastic:"


def record_names(kind: str, count: int) -> list[str]:
    """The records of one protocol: ``"peer"`` (the six) or ``"stochastic"`` (count)."""
    if kind == "peer":
        return list(EVALUATE_RECORDS)
    if kind == "stochastic":
        return [f"{STOCHASTIC_PREFIX}{STOCHASTIC_SEED0 + k}" for k in range(count)]
    raise ValueError(f"records must be 'peer' or 'stochastic', got {kind!r}")


def load(name: str) -> mf.GroundMotion:
    """A record by name: a bundled PEER record, or ``stochastic:SEED``."""
    if name.startswith(STOCHASTIC_PREFIX):
        return mf.records.stochastic(int(name[len(STOCHASTIC_PREFIX):]))
    return mf.records.load(name)


def isolator(kind: str) -> mf.IsolatorParams:
    """The plant's isolator, also the detector's model: ``"paper"`` or ``"yielding"``."""
    if kind == "paper":
        return mf.IsolatorParams()
    if kind == "yielding":
        return mf.bearings.lead_rubber_bearing()
    raise ValueError(f"isolator must be 'paper' or 'yielding', got {kind!r}")
