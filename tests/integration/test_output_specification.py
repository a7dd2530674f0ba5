"""Output_Specification names are checked: a misspelled signal is an error naming it, not a column
dropped from the workbook."""

from __future__ import annotations

import subprocess
import sys


def test_a_misspelled_signal_is_refused_before_any_file_is_written(tmp_path):
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(
        "general_inputs: {track: regional_140}\n"
        "output_specification: {standard_output: [time_s, speed_kmhh, pantograph_kw]}\n"
    )
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "run", str(scenario), "--out", str(out)], capture_output=True, text=True
    )
    assert r.returncode == 2
    assert (
        f"{scenario}: output_specification.standard_output[1]: 'speed_kmhh' is not a signal of this run "
        "(did you mean 'speed_kmh'?)" in r.stderr
    )
    assert not out.exists() or not any(out.iterdir())
