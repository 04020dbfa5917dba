//! The hydraulic and power-unit tables a design or a rig holds, resolved and checked (part of
//! reading a study; see `load`).

use super::checks::*;
use super::params::{KeyError, defaulted, optional, required};
use super::schema::*;

/// The hydraulic tables designs and rigs share, resolved and checked.
pub(super) struct Hydraulics {
    pub supply: Option<SupplySpec>,
    pub fluid: Option<FluidSpec>,
    pub valve: Option<ValveSpec>,
    pub cylinder: Option<CylinderSpec>,
    pub motor: Option<MotorSpec>,
}

pub(super) fn hydraulics(
    p: &str,
    tables: (&Option<RawSupply>, &Option<RawFluid>, &Option<RawValve>),
    actuators: (&Option<RawCylinder>, &Option<RawMotor>),
    errs: &mut Vec<KeyError>,
) -> Hydraulics {
    let h = Hydraulics {
        supply: required(tables.0, &format!("{p}.supply"), errs),
        fluid: defaulted(tables.1, &format!("{p}.fluid"), errs),
        valve: required(tables.2, &format!("{p}.valve"), errs),
        cylinder: optional(actuators.0, &format!("{p}.cylinder"), errs),
        motor: optional(actuators.1, &format!("{p}.motor"), errs),
    };
    if let Some(s) = &h.supply {
        check_supply(&format!("{p}.supply"), s, errs);
    }
    if let Some(v) = &h.valve {
        check_valve(&format!("{p}.valve"), v, errs);
    }
    if let Some(c) = &h.cylinder {
        check_cylinder(&format!("{p}.cylinder"), c, errs);
    }
    h
}

/// Errors unless exactly the actuator table of `kind` is present (`has` = (cylinder, motor)).
pub(super) fn one_actuator(p: &str, kind: &str, wants_cylinder: bool, has: (bool, bool), errs: &mut Vec<KeyError>) {
    let (want, other, has_want, has_other) =
        if wants_cylinder { ("cylinder", "motor", has.0, has.1) } else { ("motor", "cylinder", has.1, has.0) };
    if !has_want {
        errs.push(KeyError::new(format!("{p}.{want}"), format!("a {kind} needs a [{want}] table")));
    }
    if has_other {
        errs.push(KeyError::new(
            format!("{p}.{other}"),
            format!("a {kind} has no {other}; remove the table or change `kind`"),
        ));
    }
}

/// The `[design.pump]` and `[design.hpu_accumulator]` of design `d` (path `p`) with supply
/// `supply`: the pumps (defaults when the table is absent) for a pumped supply; neither table
/// with the ideal source.
pub(super) fn power_unit_tables(
    p: &str,
    d: &RawDesign,
    supply: Option<&SupplySpec>,
    errs: &mut Vec<KeyError>,
) -> (Option<PumpSpec>, Option<HpuAccumulatorSpec>) {
    let Some(s) = supply else { return (None, None) };
    if s.kind == SupplyKind::Ideal {
        for (table, present) in [("pump", d.pump.is_some()), ("hpu_accumulator", d.hpu_accumulator.is_some())] {
            if present {
                errs.push(KeyError::new(
                    format!("{p}.{table}"),
                    "belongs to a pumped supply; set `supply.kind` to `pressure-compensated` or `fixed-displacement`, or remove the table",
                ));
            }
        }
        return (None, None);
    }
    let pump = defaulted(&d.pump, &format!("{p}.pump"), errs);
    // keys the other kind of pump reads: their `acts` declarations (study/checks/acts.rs)
    let bank = optional(&d.hpu_accumulator, &format!("{p}.hpu_accumulator"), errs);
    if let Some(pu) = &pump {
        check_pump(p, s, pu, errs);
    }
    if let Some(b) = &bank {
        check_whole(&format!("{p}.hpu_accumulator.count"), b.count, errs);
        // the oil the bank holds at the set pressure, isothermal from the precharge (Boyle)
        let held = 1.0 - b.precharge_bar / s.supply_pressure_bar;
        if b.precharge_bar < s.supply_pressure_bar && held < 0.05 {
            super::params::warn(
                &format!("{p}.hpu_accumulator.precharge_bar"),
                &format!(
                    "{} bar against the set pressure of {} bar: the bank holds {:.1} L of oil of its {:.0} L at the set pressure ({:.1} %); a bank usually holds 20–40 % (precharge at 0.7–0.9 × the lowest working pressure)",
                    b.precharge_bar,
                    s.supply_pressure_bar,
                    held * b.count * b.volume_l,
                    b.count * b.volume_l,
                    100.0 * held
                ),
            );
        }
        if b.precharge_bar >= s.supply_pressure_bar {
            errs.push(KeyError::value(
                format!("{p}.hpu_accumulator.precharge_bar"),
                format!(
                    "{} bar is not below the set pressure of {} bar (supply.supply_pressure_bar): the bank would hold no oil; precharge to 0.7–0.9 × the lowest working pressure",
                    b.precharge_bar, s.supply_pressure_bar
                ),
            ));
        }
    }
    (pump, bank)
}
