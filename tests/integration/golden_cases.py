"""The library runs whose summaries are kept in tests/data/golden_summaries.json (written by
scripts/make_golden_summaries.py) and compared to the bit by test_library_runs.py."""

from __future__ import annotations

# (train, track, band of the net consumption in Wh per tonne-km): every library train on a library
# track of its category; the bands and the published ranges they are set around are in
# python/railwatt/library/trains/README.md
LIBRARY_CASES = [
    ("regional_emu_15kv", "regional_140", (15, 80)),
    ("regional_emu_15kv_etransformer", "regional_140", (15, 80)),
    ("regional_emu_15kv", "stgallen_wil", (10, 60)),
    ("battery_emu_15kv", "stgallen_wil", (3, 60)),
    ("high_speed_25kv", "high_speed_line", (20, 90)),
    ("metro_750v", "yizhuang_metro", (15, 80)),
    ("intercity_1500v", "vasteras_kolback", (10, 60)),
    ("freight_traxx_15kv", "fribourg_bern_freight", (5, 40)),
    ("tram_dlc_750v", "tram_line", (15, 90)),
]
TRAIN_TRACKS = [(train, track) for train, track, _ in LIBRARY_CASES]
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
