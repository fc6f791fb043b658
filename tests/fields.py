"""The attribute names of ``Simulation`` and ``Detection`` (the public API), shared by the tests."""

SIMULATION_FIELDS = ("t", "x", "v", "w", "phi", "f", "delta_a")
DETECTION_FIELDS = (
    "t",
    "f_hat",
    "y_hat",
    "y_hat_dot",
    "x_h",
    "y_h",
    "w_h",
    "w_hat",
    "w_hat_dot",
    "w_h_dot",
    "residual",
)
