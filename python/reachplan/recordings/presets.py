"""Reading options of the two shared datasets (``preset=`` of :func:`read_recordings`)."""

from __future__ import annotations

from types import MappingProxyType
from typing import Any, Mapping

__all__ = ["PRESETS"]

PRESETS: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {
        # TAT-HUM Optotrak aiming (shared/data/tathum_aiming): no header, columns
        # time_s, optotrak_frame, x_mm, y_mm, z_mm; occlusions coded 0,0,0. The time_s column
        # is the PC clock (steps of 2 to 6 ms); the Optotrak frame counter is the exact 250 Hz
        # clock, so the preset takes the time from the frame number.
        "tathum": MappingProxyType(
            {
                "format": "csv",
                "pattern": "*trial*.csv",  # not the calibration files, not the trial log
                "sep": ",",
                "header": None,
                "time_column": 1,
                "time_unit": 1.0 / 250.0,
                "position_columns": [2, 3, 4],
                "length_unit": "mm",
                "missing_sentinel": 0.0,
            }
        ),
        # kinesis reach-to-grasp (shared/data/kinesis_rtg/rtgData.txt): tab-separated with a
        # header, 45 trials in long format; the grip point is the mean of index and thumb tips;
        # occluded frames repeat the last position and are flagged by fingersOccluded.
        "kinesis": MappingProxyType(
            {
                "format": "csv",
                "pattern": "*.txt",
                "sep": "\t",
                "header": 0,
                "time_column": "globalTime",
                "time_unit": "ms",
                "trial_column": "trialN",
                "markers": [
                    ["indexXraw", "indexYraw", "indexZraw"],
                    ["thumbXraw", "thumbYraw", "thumbZraw"],
                ],
                "length_unit": "mm",
                "occlusion_columns": ["fingersOccluded"],
                "missing_sentinel": 0.0,
            }
        ),
    }
)
"""Reading options of the two shared datasets, by name (``preset=`` of :func:`read_recordings`);
``pattern`` selects the recordings among the files of a folder."""
