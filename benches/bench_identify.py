"""Cost of the commissioning calibration: ``mf.identify`` on El Centro 1940 (180).

Run: ``python benches/bench_identify.py [repeats]``. Prints the median wall time per fit
and the iterations, for the noise-free and the noisy record (0.1 mm, 1 mm/s, 1 kN, seeded),
on the plant whose kappa is 8 % above nominal, starting from the nominal parameters.
"""

from __future__ import annotations

import statistics
import sys
import time
import warnings

import mrfault as mf
import numpy as np


def main(repeats: int = 7) -> None:
    nominal = mf.IsolatorParams()
    truth = nominal.replace(kappa=1.08 * nominal.kappa)
    sim = mf.simulate(mf.records.load("el_centro_1940_180"), params=truth)
    rng = np.random.default_rng(2010)
    n = len(sim.t)
    noisy = (
        sim.x + rng.normal(0.0, 1e-4, n),
        sim.v + rng.normal(0.0, 1e-3, n),
        sim.phi + rng.normal(0.0, 1e3, n),
    )
    print(f"El Centro 1940 (180), {n} samples at dt = {sim.t[1] - sim.t[0]:g} s")
    for label, (x, v, phi) in (("noise-free", (sim.x, sim.v, sim.phi)), ("noisy", noisy)):
        times = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            for _ in range(repeats):
                start = time.perf_counter()
                ident = mf.identify(sim.t, x, v, phi)
                times.append(time.perf_counter() - start)
        median = statistics.median(times)
        print(
            f"{label:10s}: median {1e3 * median:7.1f} ms per fit over {repeats} runs, "
            f"{ident.iterations} iterations ({1e3 * median / ident.iterations:.1f} ms each, "
            f"{1e9 * median / ident.iterations / n:.0f} ns per sample and iteration)"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
