"""The library runs whose summaries are kept in tests/data/golden_summaries.json (written by
scripts/make_golden_summaries.py) and compared to the bit by test_library_runs.py."""

from __future__ import annotations

# (train, track): every library train on a library track of its category
TRAIN_TRACKS = [
    ("regional_emu_15kv", "regional_140"),
    ("regional_emu_15kv_etransformer", "regional_140"),
    ("regional_emu_15kv", "stgallen_wil"),
    ("battery_emu_15kv", "stgallen_wil"),
    ("high_speed_25kv", "high_speed_line"),
    ("metro_750v", "yizhuang_metro"),
    ("intercity_1500v", "vasteras_kolback"),
    ("freight_traxx_15kv", "fribourg_bern_freight"),
    ("tram_dlc_750v", "tram_line"),
]
MODES = ["all-out", "reduced-speed", "coasting", "energy-optimal"]
PLANNED = [(train, track, mode) for train, track in TRAIN_TRACKS for mode in MODES]

TRAINS = sorted({t for t, _ in TRAIN_TRACKS})
SWITCHES = [
    {},
    {"partial_switch_off": True},
    {"load_distribution": True},
    {"season": "winter", "storage": "none"},
]
SIMULATED = [(train, s) for train in TRAINS for s in SWITCHES]


def key(*parts: str) -> str:
    return " | ".join(parts)
