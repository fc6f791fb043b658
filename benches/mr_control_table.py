"""Peak responses of the isolated building with the semi-active MR damper, issue #12.

For each record: passive-off (0 V), passive-on (V_max), semi-active (the Lyapunov law
of Jansen & Dyke 2000) and clipped (Dyke et al. 1996's clipping of a desired viscous force)
with ``mf.MRDamper()``; peak base displacement, peak absolute
acceleration ``|x'' + a_g| = |c v + Phi| / m`` and peak damper force (the controllable
part ``u (alpha_b w + c0_b v)``, and the whole isolator force ``Phi``), each also as a
ratio to passive-off. Prints a Markdown table (docs/mr_damper.md, "Using it").

    python benches/mr_control_table.py
"""

from __future__ import annotations

import mrfault as mf
import numpy as np

RECORDS = [
    "el_centro_1940_180",
    "loma_prieta_1989_corralitos_000",
    "san_fernando_1971_pacoima_dam_164",
]
CONTROLS = ["passive-off", "passive-on", "semiactive", "clipped"]


def peaks(gm: mf.GroundMotion, control: str, damper: mf.MRDamper) -> dict[str, float]:
    p = damper.params
    sim = mf.simulate(gm, damper=damper, control=control)
    accel = (p.c * sim.v + sim.phi) / p.m
    return {
        "x": float(np.max(np.abs(sim.x))),
        "a": float(np.max(np.abs(accel))) / 9.80665,
        "fd": float(np.max(np.abs(sim.damper_force))),
        "phi": float(np.max(np.abs(sim.phi))),
        "on": float(np.mean(sim.voltage > 0)),
    }


def main() -> None:
    damper = mf.MRDamper()
    print(
        "| record | control | peak base displacement [mm] | peak absolute acceleration [g] "
        "| peak damper force [kN] | peak isolator force [kN] | time at V > 0 |"
    )
    print("|---|---|---|---|---|---|---|")
    for name in RECORDS:
        gm = mf.records.load(name)
        rows = {c: peaks(gm, c, damper) for c in CONTROLS}
        off = rows["passive-off"]
        for control, r in rows.items():
            print(
                f"| {name} | {control} | {1e3 * r['x']:.1f} ({r['x'] / off['x']:.2f}) "
                f"| {r['a']:.3f} ({r['a'] / off['a']:.2f}) | {1e-3 * r['fd']:.0f} "
                f"| {1e-3 * r['phi']:.0f} ({r['phi'] / off['phi']:.2f}) | {100 * r['on']:.0f} % |"
            )


if __name__ == "__main__":
    main()
