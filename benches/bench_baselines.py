"""mrfault against the NumPy/SciPy and numba baselines: ``python benches/bench_baselines.py``.

The same as ``mrfault bench`` (options: ``--repeats N``, ``--quick``, ``--strict``, see
``--help``); the code lives in :mod:`mrfault.benchmarks.runner` so that it ships in the
wheel. Needs ``pip install "mrfault[bench]"``.
"""

import sys

from mrfault.benchmarks.runner import main

if __name__ == "__main__":
    sys.exit(main())
