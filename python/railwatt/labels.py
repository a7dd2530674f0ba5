"""What a person reads for a key: the one table of labels for the summary's keys, the Sections
columns and the time series' signals (the core's data dictionary, ``_core.signal_dictionary()``,
gives their templates and meanings), shared by the HTML and XLSX reports, the PNGs and the
command's text. The unit is read off the key (``railwatt.units``)."""

from __future__ import annotations

import re

from .units import unit_of

#: the chain's ids as words
CHAIN_WORDS = {
    "dc_link": "DC link",
    "e_transformer": "e-transformer",
    "dlc": "DLC",
    "dlc_converter": "DLC converter",
    "onboard_battery_converter": "on-board battery converter",
    "onboard_battery_load": "on-board battery load",
    "motor_inverter": "motor inverter",
}


def words(chain_id: str) -> str:
    """A chain id (block, load, storage) as words: ``dc_link`` -> "DC link"."""
    return CHAIN_WORDS.get(chain_id, chain_id.replace("_", " "))


#: summary keys, Sections columns and fixed signals -> label (without the unit)
LABELS: dict[str, str] = {
    # the run
    "train": "Train",
    "topology": "Topology",
    "season": "Season",
    "steps": "Steps",
    "distance_km": "Distance",
    "duration_s": "Duration (with dwell)",
    "running_s": "Running time",
    "dwell_s": "Dwell time",
    "scheduled_s": "Scheduled running time",
    "achieved_s": "Achieved running time",
    "achieved_vs_scheduled_s": "Achieved / scheduled running time",
    "deviation_s": "Deviation from the timetable",
    "shortfall_s": "Shortfall (cannot be kept)",
    "all_out_s": "All-out running time",
    "mode": "Driving mode",
    "section": "Section",
    "from": "From",
    "to": "To",
    "start_km": "Start",
    "end_km": "End",
    # energies
    "energy_pantograph_net_kwh": "Net energy at the pantograph",
    "energy_pantograph_net_corrected_kwh": "Net energy at the pantograph, storage brought back",
    "energy_pantograph_consumed_kwh": "Energy drawn at the pantograph",
    "energy_pantograph_regenerated_kwh": "Energy fed back at the pantograph",
    "energy_wheel_traction_kwh": "Traction energy at the wheel",
    "energy_wheel_braking_kwh": "Braking energy at the wheel",
    "energy_electrodynamic_brake_kwh": "Electrodynamic braking at the wheel",
    "energy_friction_brake_kwh": "Friction braking",
    "energy_rheostat_kwh": "Burnt in the rheostat",
    "energy_auxiliary_kwh": "Auxiliaries (with cooling)",
    "energy_auxiliary_base_kwh": "Auxiliaries' base load",
    "energy_cooling_kwh": "Cooling of the chain",
    "energy_onboard_battery_kwh": "On-board battery supply",
    "energy_unserved_kwh": "Unserved demand",
    "energy_unserved_unelectrified_kwh": "Unserved demand off the wire",
    "energy_storage_change_kwh": "Change of stored energy",
    "energy_storage_charged_kwh": "Storage charged",
    "energy_storage_discharged_kwh": "Storage discharged",
    "losses_kwh": "Losses",
    "losses_total_kwh": "Losses, all blocks",
    "traction_losses_kwh": "Traction losses (motors and inverters)",
    "traction_losses_all_on_kwh": "Traction losses with every motor on",
    "traction_loss_saving_kwh": "Traction losses saved by switching off",
    "storage_losses_kwh": "Storage losses",
    # indicators
    "wh_per_km": "Net energy per km",
    "wh_per_tkm": "Net energy per tonne-km",
    "regenerated_share": "Fed back, share of the energy drawn",
    "peak_pantograph_power_kw": "Peak power at the pantograph",
    "peak_regenerated_power_kw": "Peak power fed back",
    "max_adhesion_utilisation": "Peak adhesion utilisation",
    "max_traction_excess_kn": "Largest traction above the effort curve",
    "soc_start": "State of charge at the start",
    "soc_end": "State of charge at the end",
    "soc_min": "Lowest state of charge",
    "energy_balance_residual": "Energy balance residual (pantograph)",
    "vehicle_balance_residual": "Energy balance residual (vehicle)",
    "position_deviation_max_m": "Largest position deviation from the profile",
    "cooling_unconverged_steps": "Steps whose cooling loop did not converge",
    "ed_brake_limited_steps": "Steps with the electrodynamic brake limited",
    "traction_limit_exceeded_steps": "Steps above the effort curve",
    "warnings": "Warnings",
    # fixed signals
    "time_s": "Time",
    "position_m": "Position",
    "distance_m": "Distance in the step",
    "speed_start_kmh": "Speed at the step's start",
    "speed_end_kmh": "Speed at the step's end",
    "speed_kmh": "Speed (step mean)",
    "acceleration_mps2": "Acceleration",
    "gradient_permille": "Gradient",
    "curve_radius_m": "Curve radius",
    "tunnel": "In a tunnel",
    "neutral_section": "In a neutral section",
    "electrified": "Under catenary",
    "force_wheel_kn": "Force at the wheel",
    "force_inertia_kn": "Inertial force",
    "force_resistance_kn": "Running resistance",
    "force_gradient_kn": "Gradient force",
    "force_curve_kn": "Curve resistance",
    "force_electrodynamic_kn": "Electrodynamic force",
    "force_friction_kn": "Friction brake force",
    "force_traction_max_kn": "Largest traction force",
    "force_ed_brake_max_kn": "Largest electrodynamic brake force",
    "power_wheel_kw": "Power at the wheel",
    "power_electrodynamic_kw": "Electrodynamic power at the wheel",
    "power_friction_brake_kw": "Friction brake power",
    "adhesion_utilisation": "Adhesion utilisation",
    "motor_speed_rpm": "Motor speed",
    "motor_torque_nm": "Motor torque",
    "cooling_kw": "Cooling demand",
    "auxiliary_kw": "Auxiliary demand",
    "rheostat_kw": "Rheostat",
    "pantograph_kw": "Power at the pantograph",
    "unserved_kw": "Unserved demand",
    "active_motors": "Motors on",
}

#: the other words a report's headings use: table headings, column groups, the inputs panel
PAGE_WORDS = frozenset(
    {
        "Quantity",
        "Value",
        "Unit",
        "Field",
        "Figure",
        "Term",
        "Block",
        "Phase",
        "Time",
        "Energy",
        "At the pantograph",
        "At the wheel",
        "In the chain",
        "Losses",
        "Train file",
        "Line",
        "Trajectory",
        "railwatt",
        "Date",
    }
)

#: signal templates of the data dictionary: pattern -> label, ``{}`` the chain id in words
_TEMPLATES: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"^(.+)_p_in_kw$"), "{}: power at the wheel side"),
    (re.compile(r"^(.+)_p_out_kw$"), "{}: power at the supply side"),
    (re.compile(r"^(.+)_internal_loss_kw$"), "{}: internal loss"),
    (re.compile(r"^(.+)_loss_kw$"), "{}: loss"),
    (re.compile(r"^(.+)_in_kw$"), "{}: power from the traction side"),
    (re.compile(r"^(.+)_out_kw$"), "{}: power toward the supply"),
    (re.compile(r"^group_(.+)_power_kw$"), "Traction group {}: power"),
    (re.compile(r"^(.+)_power_kw$"), "{}: power (+ charging)"),
    (re.compile(r"^(.+)_voltage_v$"), "{}: voltage"),
    (re.compile(r"^(.+)_current_a$"), "{}: current (+ charging)"),
    (re.compile(r"^(.+)_soc_by_energy$"), "{}: state of charge by energy"),
    (re.compile(r"^(.+)_soc$"), "{}: state of charge"),
    (re.compile(r"^(.+)_limit$"), "{}: at a limit"),
    (re.compile(r"^loss_(.+)_kwh$"), "Loss: {}"),
    (re.compile(r"^(.+)_kw$"), "{}: demand"),
]


def label(key: str) -> str:
    """The label of a summary key, Sections column or signal (without its unit). A key the table
    does not know is an error: every key a report shows has its label here (a test checks)."""
    if key in LABELS:
        return LABELS[key]
    for pattern, text in _TEMPLATES:
        m = pattern.match(key)
        if m:
            w = words(m.group(1))
            return text.format(w[:1].upper() + w[1:])
    raise KeyError(f"no label for '{key}' (add it to railwatt/labels.py)")


#: the unit of a key (``""`` for none), by the one rule of ``railwatt.units``
unit = unit_of


def heading(key: str) -> str:
    """Label with its unit: "Net energy at the pantograph [kWh]"."""
    u = unit(key)
    return f"{label(key)} [{u}]" if u else label(key)
