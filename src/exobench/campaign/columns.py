"""The columns of the campaign's table that are its own (an axis may not take their names)."""

from __future__ import annotations

FIGURES = (
    "mean_Nm",
    "peak_Nm",
    "truth_mean_Nm",
    "truth_peak_Nm",
    "truth_rms_error_Nm",
    "truth_rms_error_pct",
    "truth_peak_error_pct",
    "with_device_mean_Nm",
    "without_device_mean_Nm",
)
"""The per-joint figures of `JointAssistStatistics`, each a column."""

TABLE_COLUMNS = frozenset(
    {
        "point_id",
        "status",
        "failure",
        "condition",
        "condition_load_kg",
        "joint",
        "phase",
        "verdict",
        "replay_difference_rms_deg",
        *FIGURES,
    }
)
"""Every column of ``results.parquet`` besides the axes'."""
