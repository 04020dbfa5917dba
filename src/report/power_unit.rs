//! The report's power-unit section: for every run on a pumped supply, what the pumps did and
//! what the ship pays for it.

use super::numbers::sig;
use crate::runs::Finished;
use std::fmt::Write;

/// "## Hydraulic power unit", or nothing when no run has a pumped supply.
pub fn section(runs: &[Finished]) -> String {
    let with: Vec<&Finished> =
        runs.iter().filter(|f| f.result.summary.heave().is_some_and(|h| h.power_unit.is_some())).collect();
    if with.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "## Hydraulic power unit\n\nRuns on a pumped supply (`[design.supply] kind`). Energies over the run; shaft power is the pumps' (Wilson's loss model), electric power is it over the motor efficiency. Heat to the cooler is everything dissipated in the oil: valve throttling, leakage, reliefs, pump losses, compensator standby and the accumulator lines. Pump-limited: the supply fell below the compensator's droop band, or the accumulator bank nearly emptied.\n\n| design | case | pump-limited | supply min / max (bar) | at full displacement (%) | peak / mean shaft power (kW) | power limit (kW) | pumps' full flow / peak delivery (L/min) | electric / shaft / hydraulic energy (kWh) | pump losses (kWh) | throttling (kWh) | heat to cooler, mean / peak (kW) | bank oil min / max (L) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for f in with {
        let sm = &f.result.summary;
        let Some(pu) = sm.heave().and_then(|h| h.power_unit) else { continue };
        let Some(e) = sm.energy_kwh.power_unit else { continue };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} / {} | {} | {} / {} | {} | {} / {} | {} / {} / {} | {} | {} | {} / {} | {} |",
            f.design,
            f.case.clone().unwrap_or_default(),
            if pu.pump_limited { "**yes**" } else { "no" },
            sig(pu.supply_pressure_bar.min, 4),
            sig(pu.supply_pressure_bar.max, 4),
            sig(100.0 * pu.full_displacement_fraction, 3),
            sig(pu.peak_shaft_power_kw, 4),
            sig(sm.mean_pump_power_kw, 4),
            pu.power_limit_kw.map_or("–".to_string(), |p| sig(p, 4)),
            sig(pu.pump_full_flow_lpm, 4),
            sig(pu.peak_pump_delivery_lpm, 4),
            sig(e.electric, 4),
            sig(e.shaft, 4),
            sig(e.hydraulic, 4),
            sig(e.pump_losses, 3),
            sig(e.throttling, 4),
            sig(pu.heat_to_cooler_mean_kw, 4),
            sig(pu.heat_to_cooler_peak_kw, 4),
            pu.bank.map_or("–".to_string(), |b| format!(
                "{} / {}",
                sig(b.oil_volume_l.min, 3),
                sig(b.oil_volume_l.max, 3)
            )),
        );
    }
    s.push('\n');
    s
}
