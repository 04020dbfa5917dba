//! The study file's core tables: `[study]`, `[simulation]`, `[sea]`, `[scatter]`, `[crane]`,
//! `[cable]`, `[[case]]` with its load, `[[design]]` with its supply, fluid, valve, cylinder,
//! motor, accumulator, drum and controller, and `[[rig]]`.

use super::kinds::*;
use super::power::SupplyKind;
use crate::gas::GasModelKind;
use crate::params;
use crate::study::params::Acts;
use crate::study::params::Check::*;
use serde::Serialize;

params! {
    /// Study identity and the tasks `heavecomp run` performs.
    pub struct StudyMeta / RawStudyMeta ("study") {
        /// Human-readable name.
        name: String ["-"];
        /// What the study is for, and where its numbers come from.
        description: String ["-"] = "";
        /// Tasks run by `heavecomp run`: `simulate`, `inspect`, `size`, `optimise`, `bode`,
        /// `sweep`, `operability`.
        tasks: Vec<Task> ["-"] = vec![Task::Simulate, Task::Inspect];
    }
}

params! {
    /// Time span, integration and output settings.
    pub struct Simulation / RawSimulation ("simulation") {
        /// Simulated time.
        duration_s: f64 ["s"], check AboveUpTo(0.0, 1e7);
        /// `dormand-prince` (adaptive, the default) or `rk4` (fixed step).
        integrator: IntegratorKind ["-"] = IntegratorKind::DormandPrince;
        /// Fixed RK4 integration step.
        step_s: f64 ["s"] = 1e-4, check Range(1e-7, 1e-2);
        /// Relative error tolerance of the adaptive integrator.
        relative_tolerance: f64 ["-"] = 1e-6, check Range(1e-12, 1e-2);
        /// Largest step of the adaptive integrator.
        max_step_s: f64 ["s"] = 0.01, check Range(1e-5, 0.1);
        /// Interval between rows of `timeseries.csv` (a multiple of the step).
        output_interval_s: f64 ["s"] = 0.05, check Range(1e-6, 1e4);
        /// Format of each run's time series: `csv` (`timeseries.csv`) or `parquet`
        /// (`timeseries.parquet`: the same columns and values, units in its metadata); the
        /// command line's `--format` overrides it.
        timeseries_format: TimeseriesFormat ["-"] = TimeseriesFormat::Csv;
        /// Seed of the sea-state realisation.
        seed: u64 ["-"] = 1u64;
        /// Grid on which the crane-tip motion is tabulated for the inner loop.
        tip_table_step_s: f64 ["s"] = 0.02, check Range(1e-4, 0.05);
        /// A load excursion beyond this ends the run as unstable.
        max_load_error_m: f64 ["m"] = 20.0, check Range(0.01, 1e4);
        /// A chamber pressure beyond this ends the run as unstable (absolute).
        max_pressure_bar: f64 ["bar"] = 2000.0, check Range(10.0, 1e5);
        /// A cable speed at the actuator beyond this ends the run as unstable.
        max_cable_speed_m_s: f64 ["m/s"] = 20.0, check Range(0.1, 1000.0);
    }
}

params! {
    /// Sea state or measured vessel motion (section 1.5). The MRU sits at the crane base and its
    /// heave is the wave elevation (the report neglects the vessel's response).
    pub struct Sea / RawSea ("sea") {
        /// `jonswap`, `pierson-moskowitz`, `regular`, `mru-file` or `calm`.
        kind: SeaKind ["-"];
        /// Significant wave height H_s (spectral kinds). Typical: the North Atlantic scatter
        /// diagram of DNV-RP-C205 (table C-2) ends at H_s 17 m.
        hs_m: Option<f64> ["m"] = None, check Range(0.01, 30.0), typical AboveUpTo(0.0, 17.0), acts Acts::Is("kind", &["jonswap", "pierson-moskowitz"]);
        /// Peak period T_p (spectral kinds). Typical: wind seas and swell, 3–25 s (DNV-RP-C205).
        tp_s: Option<f64> ["s"] = None, check Range(1.0, 40.0), typical Range(3.0, 25.0), acts Acts::Is("kind", &["jonswap", "pierson-moskowitz"]);
        /// JONSWAP peak enhancement γ.
        gamma: f64 ["-"] = 3.3, check Range(1.0, 10.0), acts Acts::Is("kind", &["jonswap"]);
        /// Number of harmonic components (figure 2 uses 38).
        components: u64 ["-"] = 38u64, check Range(1.0, 10000.0), acts Acts::Is("kind", &["jonswap", "pierson-moskowitz"]);
        /// Lower edge of the frequency band (default 0.4 ω_p).
        omega_min_rad_s: Option<f64> ["rad/s"] = None, check Range(0.01, 100.0), acts Acts::Is("kind", &["jonswap", "pierson-moskowitz"]);
        /// Upper edge of the frequency band (default 4 ω_p).
        omega_max_rad_s: Option<f64> ["rad/s"] = None, check Range(0.01, 100.0), acts Acts::Is("kind", &["jonswap", "pierson-moskowitz"]);
        /// Significant roll amplitude (twice the standard deviation); 0 for none.
        roll_significant_amplitude_deg: f64 ["deg"] = 0.0, check Range(0.0, 30.0);
        /// Peak period of the roll spectrum (default: the wave T_p).
        roll_tp_s: Option<f64> ["s"] = None, check Range(1.0, 60.0), acts Acts::Positive("roll_significant_amplitude_deg");
        /// Significant pitch amplitude; 0 for none.
        pitch_significant_amplitude_deg: f64 ["deg"] = 0.0, check Range(0.0, 30.0);
        /// Peak period of the pitch spectrum (default: the wave T_p).
        pitch_tp_s: Option<f64> ["s"] = None, check Range(1.0, 60.0), acts Acts::Positive("pitch_significant_amplitude_deg");
        /// Amplitude of a `regular` wave.
        amplitude_m: Option<f64> ["m"] = None, check Range(0.001, 20.0), acts Acts::Is("kind", &["regular"]);
        /// Period of a `regular` wave.
        period_s: Option<f64> ["s"] = None, check Range(1.0, 40.0), acts Acts::Is("kind", &["regular"]);
        /// MRU record for `mru-file`, relative to the study file (columns in docs/model.md).
        file: Option<String> ["path"] = None, acts Acts::Is("kind", &["mru-file"]);
        /// Sea-water density.
        water_density_kg_m3: f64 ["kg/m³"] = 1025.0, check Range(900.0, 1100.0);
    }
}

params! {
    /// A scatter of seas: every design runs every case on each sea (seed × H_s factor × T_p
    /// factor around `[sea]`), as the optimiser's candidates do; the report gives the mean over
    /// the seas of each design × case. `best.toml` carries the optimiser's.
    pub struct Scatter / RawScatter ("scatter") {
        /// Seeds of the sea's random phases (instead of `[simulation] seed`).
        seeds: Vec<u64> ["-"];
        /// Factors on `[sea] hs_m`.
        hs_factors: Vec<f64> ["-"] = vec![1.0], check AboveUpTo(0.0, 10.0);
        /// Factors on `[sea] tp_s`.
        tp_factors: Vec<f64> ["-"] = vec![1.0], check AboveUpTo(0.0, 10.0);
        /// Wave headings the vessel meets the seas at (a `[vessel]` with RAOs), instead of
        /// `vessel.wave_heading_deg`: 180 head seas, 90 beam seas.
        wave_headings_deg: Option<Vec<f64>> ["deg"] = None, check Range(-360.0, 360.0);
    }
}

/// One sea of a scatter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeaScenario {
    pub seed: u64,
    pub hs_factor: f64,
    pub tp_factor: f64,
    /// The wave heading the vessel meets this sea at, deg (`None`: the vessel's own).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

impl SeaScenario {
    /// A folder-safe label, e.g. `seed11` or `seed11-hs1.2-tp0.9`.
    pub fn label(&self) -> String {
        let mut s = format!("seed{}", self.seed);
        if self.hs_factor != 1.0 {
            s.push_str(&format!("-hs{}", self.hs_factor));
        }
        if self.tp_factor != 1.0 {
            s.push_str(&format!("-tp{}", self.tp_factor));
        }
        if let Some(h) = self.heading_deg {
            s.push_str(&format!("-heading{h}"));
        }
        s
    }
}

impl Scatter {
    /// Every sea, H_s factor outermost, then T_p factor, then seed.
    pub fn scenarios(&self) -> Vec<SeaScenario> {
        let mut out = Vec::new();
        let headings: Vec<Option<f64>> = match &self.wave_headings_deg {
            Some(h) => h.iter().map(|&x| Some(x)).collect(),
            None => vec![None],
        };
        for &heading_deg in &headings {
            for &hs_factor in &self.hs_factors {
                for &tp_factor in &self.tp_factors {
                    for &seed in &self.seeds {
                        out.push(SeaScenario { seed, hs_factor, tp_factor, heading_deg });
                    }
                }
            }
        }
        out
    }
}

params! {
    /// Rigid knuckle-boom crane, Denavit–Hartenberg parameters of table 1. The MRU is at its base.
    pub struct CraneSpec / RawCrane ("crane") {
        /// d₁: pedestal height.
        pedestal_height_m: f64 ["m"] = 3.0, check Range(0.0, 100.0);
        /// a₂: boom length.
        boom_length_m: f64 ["m"] = 15.0, check Range(0.0, 200.0);
        /// a₃: jib length.
        jib_length_m: f64 ["m"] = 12.0, check Range(0.0, 200.0);
        /// q₁: slew angle from the vessel's x axis (90: over the side).
        slew_deg: f64 ["deg"] = 90.0, check Range(-360.0, 360.0);
        /// q₂: boom angle above horizontal.
        boom_angle_deg: f64 ["deg"] = 45.0, check Range(-90.0, 90.0);
        /// q₃: jib angle relative to the boom.
        jib_angle_deg: f64 ["deg"] = -60.0, check Range(-180.0, 180.0);
    }
}

params! {
    /// Hoisting cable (section 2.1).
    pub struct CableSpec / RawCable ("cable") {
        /// Nominal diameter d_c.
        diameter_mm: f64 ["mm"], check Range(1.0, 500.0);
        /// Axial stiffness E·A_c.
        axial_stiffness_mn: f64 ["MN"], check Range(0.1, 1e5);
        /// Mass per metre ρ·A_c.
        linear_mass_kg_per_m: f64 ["kg/m"], check Range(0.01, 1000.0);
        /// Density of the cable material (buoyancy).
        material_density_kg_m3: f64 ["kg/m³"] = 7850.0, check Range(1000.0, 20000.0);
        /// Damping ratio ζ of (2.2).
        damping_ratio: f64 ["-"] = 0.1, check Range(0.0, 2.0);
        /// Where the upper half of the cable mass sits: `crane-tip` (report) or `moves-with-cable`.
        top_half_mass: TopHalfMass ["-"] = TopHalfMass::CraneTip;
    }
}

params! {
    /// Load at the end of the cable (section 2.2).
    pub struct LoadSpec / RawLoad ("case.load") {
        /// Dry mass M_l. Allowed: up to the largest crane vessels' 20 000 t; typical: compensated
        /// subsea lifts, up to 1000 t.
        mass_t: f64 ["t"], check Range(0.01, 20000.0), typical AboveUpTo(0.0, 1000.0);
        /// Mean density of the load (sets its displaced volume and buoyancy).
        density_kg_m3: f64 ["kg/m³"] = 7850.0, check Range(1030.0, 20000.0);
        /// Hydrodynamic added mass m_a (2.7).
        added_mass_t: f64 ["t"] = 0.0, check Range(0.0, 20000.0);
        /// Drag coefficient C_d (2.8).
        drag_coefficient: f64 ["-"] = 1.0, check Range(0.0, 10.0);
        /// Projected area A_f (2.8).
        projected_area_m2: f64 ["m²"] = 4.0, check Range(0.0, 2000.0);
    }
}

params! {
    /// A load case: operating depth and the load on the cable.
    pub struct CaseSpec / RawCaseHead ("case") {
        /// Name used for output folders.
        name: String ["-"];
        /// Operating depth: unstretched cable length below the crane tip L_c (the deepest ocean
        /// is 10.9 km).
        depth_m: f64 ["m"], check Range(1.0, 12000.0);
        /// Displacement of a variable motor for this case, overriding its schedule.
        motor_displacement_l_per_rad: Option<f64> ["L/rad"] = None, check Range(1e-3, 1000.0);
    }
}

params! {
    /// Supply, tank and relief valves.
    pub struct SupplySpec / RawSupply ("design.supply") {
        /// `ideal` (the report's constant pressure, any flow), `pressure-compensated` or
        /// `fixed-displacement` (pumps of `[design.pump]` holding `supply_pressure_bar` by a
        /// compensator or a relief valve, with the pressure line as a state).
        kind: SupplyKind ["-"] = SupplyKind::Ideal;
        /// Supply pressure p_s (absolute). Typical: up to 420 bar, the rating of standard
        /// industrial hydraulic components (ISO 4413 systems; 350 bar is the common series).
        supply_pressure_bar: f64 ["bar"], check AboveUpTo(1.0, 1000.0), typical AboveUpTo(1.0, 420.0);
        /// Tank pressure p_t (absolute).
        tank_pressure_bar: f64 ["bar"] = 1.0, check Range(0.5, 50.0);
        /// Overall pump efficiency η in p_s q_P/η.
        pump_efficiency: f64 ["-"] = 0.9, check Range(0.3, 1.0);
        /// Relief-valve cracking pressure on each actuator line (absolute; default 1.15 p_s; a
        /// value far above the supply, such as 10 000 bar, leaves the relief shut).
        relief_pressure_bar: Option<f64> ["bar"] = None, check Range(1.0, 1e4);
        /// Relief flow at 10 % over the cracking pressure.
        relief_rated_flow_lpm: f64 ["L/min"] = 1000.0, check Range(1.0, 1e5);
    }
}

params! {
    /// Anti-cavitation make-up circuit: a boost (charge) line held at `boost_pressure_bar` by a
    /// charge pump and its relief, feeding each actuator line through a check valve, so that a
    /// chamber the load drives to suction bottoms at the boost pressure less the cracking
    /// pressure instead of going to vacuum. Absent: the report's circuit, without one.
    pub struct MakeUpSpec / RawMakeUp ("design.makeup") {
        /// Boost pressure (absolute). Default 21 bar (20 bar gauge): closed-circuit charge
        /// pumps hold 15–21 bar gauge (Cross Company, "Hydraulic charge pumps": 222–300 psi
        /// back pressure), winch circuits 20–30 bar.
        boost_pressure_bar: f64 ["bar"] = 21.0, check Range(1.0, 1000.0), typical Range(5.0, 50.0);
        /// Cracking pressure of each check valve (a soft-spring cartridge check valve: 0.3–1
        /// bar).
        cracking_pressure_bar: f64 ["bar"] = 0.5, check Range(0.0, 20.0);
        /// Flow of an open check valve at `rated_pressure_drop_bar` beyond cracking.
        rated_flow_lpm: f64 ["L/min"] = 1000.0, check Range(1.0, 1e5);
        /// Pressure drop beyond cracking at which `rated_flow_lpm` passes (linear between).
        rated_pressure_drop_bar: f64 ["bar"] = 5.0, check Range(0.1, 50.0);
        /// Flow of the charge pump holding the boost line (its relief returns what the check
        /// valves do not take); a run warns when the make-up flow exceeds it.
        charge_flow_lpm: f64 ["L/min"] = 100.0, check Range(0.1, 1e5);
        /// Overall efficiency of the charge pump (a gear pump: 0.8–0.9).
        charge_pump_efficiency: f64 ["-"] = 0.85, check Range(0.3, 1.0);
    }
}

/// Relief cracking pressure over the supply pressure when the study gives none.
pub const RELIEF_OVER_SUPPLY: f64 = 1.15;

impl SupplySpec {
    /// Relief-valve cracking pressure (absolute), bar: the study's, or 1.15 p_s.
    pub fn relief_set_bar(&self) -> f64 {
        self.relief_pressure_bar.unwrap_or(RELIEF_OVER_SUPPLY * self.supply_pressure_bar)
    }
}

params! {
    /// Hydraulic oil.
    pub struct FluidSpec / RawFluid ("design.fluid") {
        /// Effective bulk modulus β. Typical: mineral oil 1.4–2.0 GPa, less with hoses and
        /// entrained air (Merritt, Hydraulic Control Systems, 1967, §2.4: 0.7–1.4 GPa effective).
        bulk_modulus_mpa: f64 ["MPa"] = 1400.0, check Range(50.0, 3000.0), typical Range(500.0, 2200.0);
        /// Density ρ.
        density_kg_m3: f64 ["kg/m³"] = 870.0, check Range(500.0, 1500.0);
        /// Below this absolute pressure released air softens the oil (β → 0 at 0 bar).
        air_release_pressure_bar: f64 ["bar"] = 3.0, check Range(0.01, 50.0);
    }
}

params! {
    /// Four-way proportional valve (sections 3.1–3.2). Give either the catalogue rating
    /// (`rated_flow_lpm` at `rated_pressure_drop_bar` per metering edge) or the geometry
    /// (`discharge_coefficient`, `area_gradient_mm`, `spool_stroke_mm`).
    pub struct ValveSpec / RawValve ("design.valve") {
        /// Flow through one metering edge at full opening and the rated pressure drop.
        rated_flow_lpm: Option<f64> ["L/min"] = None, check Range(0.1, 1e5);
        /// Pressure drop per metering edge at which `rated_flow_lpm` is rated. Catalogues rate
        /// servo valves at 35 bar and proportional valves at 5 bar per edge (70 and 10 bar
        /// across the valve, ISO 10770-1); below 1 bar is no rating.
        rated_pressure_drop_bar: Option<f64> ["bar"] = None, check Range(1.0, 500.0);
        /// Discharge coefficient C_d (3.2): about 0.6–0.7 for a sharp-edged orifice (Merritt,
        /// *Hydraulic control systems*, 1967, §2.4); below 0.3 is no metering edge.
        discharge_coefficient: Option<f64> ["-"] = None, check Range(0.3, 1.0);
        /// Flow-area gradient b = A_v/x_v (3.9).
        area_gradient_mm: Option<f64> ["mm"] = None, check Range(0.01, 1e4);
        /// Spool stroke x_v,max at ±10 V.
        spool_stroke_mm: Option<f64> ["mm"] = None, check Range(0.05, 100.0);
        /// Overlap in percent of the stroke (negative: underlap).
        overlap_percent: f64 ["%"] = 0.0, check Range(-20.0, 20.0);
        /// Laminar leakage of each metering edge (K_c of 3.14 at centre).
        leakage_lpm_per_bar: f64 ["L/min/bar"] = 0.0, check Range(0.0, 100.0);
        /// Spool natural frequency (bandwidth). Typical: large proportional valves 5–30 Hz,
        /// servo valves up to a few hundred Hz (Moog and Bosch Rexroth data sheets).
        spool_natural_frequency_hz: f64 ["Hz"] = 30.0, check Range(0.1, 2000.0), typical Range(2.0, 500.0);
        /// Spool damping ratio.
        spool_damping_ratio: f64 ["-"] = 0.8, check Range(0.05, 10.0);
        /// Pressure drop below which the orifice law is blended to laminar.
        laminar_transition_bar: f64 ["bar"] = 0.1, check Range(1e-3, 50.0);
        /// Check valve in the supply line (no back-flow into the pump).
        supply_check_valve: bool ["-"] = true;
    }
}

params! {
    /// Asymmetric double-acting cylinder with sheaves (sections 3.1–3.2).
    pub struct CylinderSpec / RawCylinder ("design.cylinder") {
        /// Piston diameter D.
        bore_mm: f64 ["mm"], check Range(10.0, 2000.0);
        /// Rod diameter (rod side, chamber 2).
        rod_mm: f64 ["mm"], check Range(0.0, 2000.0);
        /// Second rod through chamber 1, for a double-rod cylinder; unset: single rod.
        second_rod_mm: Option<f64> ["mm"] = None, check Range(0.0, 2000.0);
        /// Stroke (a centimetre to the 30 m of the longest cylinders built).
        stroke_m: f64 ["m"], check Range(0.01, 30.0);
        /// Dead volume of the piston-side chamber at full retraction, lines included.
        dead_volume_piston_l: f64 ["L"] = 10.0, check Range(0.01, 1e4);
        /// Dead volume of the rod-side chamber at full extension, lines included.
        dead_volume_rod_l: f64 ["L"] = 10.0, check Range(0.01, 1e4);
        /// Internal leakage C_im.
        internal_leakage_lpm_per_bar: f64 ["L/min/bar"] = 0.0, check Range(0.0, 100.0);
        /// External leakage C_em per chamber.
        external_leakage_lpm_per_bar: f64 ["L/min/bar"] = 0.0, check Range(0.0, 100.0);
        /// Viscous friction B_p.
        viscous_friction_kn_s_per_m: f64 ["kN·s/m"] = 10.0, check Range(0.0, 1e5);
        /// Coulomb friction.
        coulomb_friction_kn: f64 ["kN"] = 0.0, check Range(0.0, 1e5);
        /// Mass of piston, rod and sheave block m_t.
        moving_mass_kg: f64 ["kg"] = 1000.0, check Range(1.0, 1e6);
        /// Cable length change per unit piston stroke (2 for the sheave arrangement of figure 6;
        /// typical reevings 1–8).
        sheave_ratio: f64 ["-"] = 2.0, check Range(0.1, 20.0), typical Range(1.0, 8.0);
        /// End-stop contact stiffness.
        end_stop_stiffness_mn_per_m: f64 ["MN/m"] = 100.0, check Range(1.0, 1e6);
        /// End-stop damping ratio (with the moving mass).
        end_stop_damping_ratio: f64 ["-"] = 0.7, check Range(0.0, 10.0);
    }
}

params! {
    /// Hydraulic motor on the drum (section 3.4).
    pub struct MotorSpec / RawMotor ("design.motor") {
        /// Displacement D_m.
        displacement_l_per_rad: f64 ["L/rad"], check Range(1e-3, 1000.0);
        /// Oil volume on side A (motor half plus lines).
        volume_a_l: f64 ["L"] = 10.0, check Range(0.01, 1e4);
        /// Oil volume on side B.
        volume_b_l: f64 ["L"] = 10.0, check Range(0.01, 1e4);
        /// Internal (cross-port) leakage.
        internal_leakage_lpm_per_bar: f64 ["L/min/bar"] = 0.0, check Range(0.0, 100.0);
        /// External (drain) leakage per side.
        external_leakage_lpm_per_bar: f64 ["L/min/bar"] = 0.0, check Range(0.0, 100.0);
        /// Viscous friction B_m.
        viscous_friction_knm_s_per_rad: f64 ["kN·m·s/rad"] = 0.0, check Range(0.0, 1e6);
        /// Coulomb friction torque.
        coulomb_friction_knm: f64 ["kN·m"] = 0.0, check Range(0.0, 1e6);
        /// Motor rotors and gearing, referred to the drum shaft.
        inertia_kg_m2: f64 ["kg·m²"] = 0.0, check Range(0.0, 1e8);
        /// Variable displacement (section 7.3): per load case D_m = T_static/(f·(p_s − p_t)),
        /// limited to [min_displacement_l_per_rad, displacement_l_per_rad].
        variable_displacement: bool ["-"] = false;
        /// f: static load pressure aimed at, as a fraction of p_s − p_t.
        target_load_pressure_fraction: f64 ["-"] = 0.85, check Range(0.1, 1.0);
        /// Smallest displacement of a variable motor (default: a quarter of the largest).
        min_displacement_l_per_rad: Option<f64> ["L/rad"] = None, check Range(1e-3, 1000.0);
    }
}

params! {
    /// Passive cylinder fed by a nitrogen accumulator, on the same sheave block as the active
    /// cylinder (chapter 4, figure 15; translational designs). The rod side is vented to tank.
    pub struct AccumulatorSpec / RawAccumulator ("design.accumulator") {
        /// `bender-refit` (default; fitted to Span et al. 2000), `bender-report` (table 4 as
        /// printed: it reads high, +4.99 % at 350 bar and 250 K against Span et al. 2000) or `ideal`.
        gas_model: GasModelKind ["-"] = GasModelKind::BenderRefit;
        /// Gas volume at mid-stroke V_N2 (the report's example: 5 × the swept volume); or give
        /// the accumulator by its precharge instead (`precharge_bar`, `accumulator_volume_l`).
        gas_volume_l: Option<f64> ["L"] = None, check Range(0.1, 1e6), acts Acts::All(&[Acts::Unset("precharge_bar"), Acts::Unset("accumulator_volume_l")]);
        /// Precharge pressure (absolute) of the empty accumulator, as on its nameplate; with
        /// `accumulator_volume_l` it fixes the gas mass, and the gas volume at mid-stroke follows
        /// from the pressure there (the real-gas density at the ambient temperature).
        precharge_bar: Option<f64> ["bar"] = None, check Range(1.0, 1000.0);
        /// Temperature at which the precharge was set; unset: `ambient_temperature_k`.
        precharge_temperature_k: Option<f64> ["K"] = None, check Range(200.0, 400.0);
        /// Gas volume of the empty accumulator (its size), with `precharge_bar`.
        accumulator_volume_l: Option<f64> ["L"] = None, check Range(0.1, 1e6);
        /// Gas pressure at mid-stroke (absolute); unset: the pressure at which the passive
        /// cylinder carries the static load of each case.
        gas_pressure_mid_bar: Option<f64> ["bar"] = None, check Range(1.0, 1000.0);
        /// Ambient and initial gas temperature T_a.
        ambient_temperature_k: f64 ["K"] = 293.15, check Range(200.0, 400.0);
        /// `time-constant`, `adiabatic` or `isothermal`.
        thermal: Thermal ["-"] = Thermal::TimeConstant;
        /// τ = m c_v/(hA) at the initial state (4.22).
        thermal_time_constant_s: f64 ["s"] = 60.0, check Range(0.1, 1e5), acts Acts::Is("thermal", &["time-constant"]);
        /// Passive cylinder piston diameter.
        passive_bore_mm: f64 ["mm"], check Range(10.0, 2000.0);
        /// Oil volume of the passive chamber at full retraction, line included.
        passive_dead_volume_l: f64 ["L"] = 10.0, check Range(0.01, 1e4);
        /// Passive piston and rod mass.
        passive_moving_mass_kg: f64 ["kg"] = 500.0, check Range(0.0, 1e6);
        /// Line loss between accumulator and passive cylinder at `line_rated_flow_lpm` (half
        /// laminar, half turbulent there).
        line_pressure_drop_bar: f64 ["bar"] = 2.0, check Range(0.01, 500.0);
        /// Flow at which `line_pressure_drop_bar` is given.
        line_rated_flow_lpm: f64 ["L/min"] = 1000.0, check Range(1.0, 1e5);
        /// Length of the line (its oil inertance ρ l/A).
        line_length_m: f64 ["m"] = 10.0, check Range(0.1, 1000.0);
        /// Inner diameter of the line.
        line_diameter_mm: f64 ["mm"] = 50.0, check Range(1.0, 1000.0);
    }
}

params! {
    /// Winch drum (section 2.3).
    pub struct DrumSpec / RawDrum ("design.drum") {
        /// Core (empty) diameter d_D.
        core_diameter_m: f64 ["m"], check Range(0.05, 20.0);
        /// Width between flanges w_D.
        width_m: f64 ["m"], check Range(0.05, 20.0);
        /// Inertia of the empty drum J_d0.
        empty_inertia_kg_m2: f64 ["kg·m²"], check Range(1.0, 1e9);
        /// Cable spooled on the drum with nothing paid out.
        cable_capacity_m: f64 ["m"], check Range(1.0, 20000.0);
        /// Largest number of layers the flanges allow.
        max_layers: u64 ["-"] = 12u64, check Range(1.0, 100.0);
    }
}

params! {
    /// Controller (chapter 5): PD on the crane-tip error, feedforward, tension feedback.
    pub struct ControllerSpec / RawController ("design.controller") {
        /// Proportional gain on the crane-tip position error (5.1).
        kp_v_per_m: f64 ["V/m"], check Range(0.0, 1e6);
        /// Derivative gain on the crane-tip error rate (5.1).
        kd_v_s_per_m: f64 ["V·s/m"] = 0.0, check Range(0.0, 1e5);
        /// Velocity feedforward from the MRU through the inverse valve model (5.5–5.7).
        feedforward: bool ["-"] = false;
        /// Cable-tension feedback (5.8–5.9).
        tension_feedback: bool ["-"] = false;
        /// Multiplier on the actuator acceleration of (5.9).
        tension_gain: f64 ["-"] = 1.0, check Range(0.0, 100.0), acts Acts::Is("tension_feedback", &["true"]);
        /// Leak time constant of the tension loop's velocity integrator.
        tension_leak_time_s: f64 ["s"] = 20.0, check AboveUpTo(0.0, 1e5), acts Acts::Is("tension_feedback", &["true"]);
        /// Feed the actuator's static leakage flow forward with the velocity demand (needs
        /// `feedforward` or `tension_feedback`).
        leakage_compensation: bool ["-"] = true, acts Acts::Any(&[Acts::Is("feedforward", &["true"]), Acts::Is("tension_feedback", &["true"])]);
        /// Evaluate the inverse valve (5.7) at the force the demanded motion needs,
        /// F₀ + J·a + B·v, rather than at the static force F₀.
        dynamic_feedforward: bool ["-"] = true, acts Acts::Any(&[Acts::Is("feedforward", &["true"]), Acts::Is("tension_feedback", &["true"])]);
        /// Volumetric efficiency η_v of (5.6).
        volumetric_efficiency: f64 ["-"] = 1.0, check Range(0.3, 1.0);
        /// Cycle time of the digital controller, which reads the `[sensors]` at its instants
        /// and holds its valve command between them; 0: continuous on exact signals (the
        /// report's controller).
        cycle_time_s: f64 ["s"] = 0.0, check Range(0.0, 1.0);
        /// Apply each cycle's command one cycle later (the computation time).
        computation_delay: bool ["-"] = false, acts Acts::Positive("cycle_time_s");
        /// Time constant of the first-order filter on the error's difference quotient (the
        /// derivative of a digital controller); 0: no filter.
        derivative_filter_time_s: f64 ["s"] = 0.01, check Range(0.0, 10.0), acts Acts::Positive("cycle_time_s");
        /// Corner of a second-order Butterworth low-pass on the measured cable force the
        /// tension feedback reads (a digital controller); unset: none.
        force_low_pass_hz: Option<f64> ["Hz"] = None, check Positive, acts Acts::All(&[Acts::Positive("cycle_time_s"), Acts::Is("tension_feedback", &["true"])]);
        /// Corner of a second-order Butterworth low-pass on the crane-tip acceleration the
        /// feedforward reads; unset: none.
        acceleration_low_pass_hz: Option<f64> ["Hz"] = None, check Positive, acts Acts::All(&[Acts::Positive("cycle_time_s"), Acts::Is("feedforward", &["true"])]);
        /// Centre of a notch on the valve command, at the actuator's hydraulic mode (`inspect`
        /// gives it); unset: none.
        notch_hz: Option<f64> ["Hz"] = None, check Positive, acts Acts::Positive("cycle_time_s");
        /// Put the notch at the hydraulic mode ω_h/2π of (3.19, 3.29) of the design on each
        /// case (what `inspect` reports), instead of at `notch_hz`.
        notch_at_hydraulic_mode: bool ["-"] = false, acts Acts::All(&[Acts::Positive("cycle_time_s"), Acts::Unset("notch_hz")]);
        /// Width of the notch between its −3 dB points.
        notch_width_hz: f64 ["Hz"] = 2.0, check Positive, acts Acts::Any(&[Acts::Set("notch_hz"), Acts::Is("notch_at_hydraulic_mode", &["true"])]);
    }
}

params! {
    /// The digital controller's heave prediction (`src/control/prediction.rs`): an AR model of
    /// the crane-tip velocity, fitted online by recursive least squares, predicts the velocity
    /// and acceleration the feedforward reads a horizon past each reading, to cancel the loop's
    /// latency (MRU latency, the cycle's hold and computation delay, the valve's lag). Needs a
    /// digital controller with feedforward. Absent: the feedforward reads the newest reading.
    pub struct HeavePredictorSpec / RawHeavePredictor ("design.heave_predictor") {
        /// How far past a reading's sample instant the feedforward's tip velocity and
        /// acceleration are predicted (the loop's latency: a few tens of ms).
        horizon_s: f64 ["s"], check Range(0.0, 10.0);
        /// Order of the AR model (a sea of n spectral lines is predicted exactly at order 2n;
        /// 24 predicts the shipped seas to 0.1 % of σ at 0.1 s, `tests/heave_prediction.rs`).
        order: u64 ["-"] = 24u64, check Range(2.0, 32.0);
        /// Spacing of the samples the model learns from: a whole number of the readings'
        /// periods (an 8 s sea is 32 samples a period at 0.25 s).
        sample_spacing_s: f64 ["s"] = 0.25, check AboveUpTo(0.0, 10.0);
        /// Time constant of the model's forgetting: the record it learns from.
        memory_s: f64 ["s"] = 300.0, check AboveUpTo(0.0, 1e5), typical AboveUpTo(0.0, 3600.0);
    }
}

params! {
    /// A design: its name and kind; hardware in the sub-tables.
    pub struct DesignHead / RawDesignHead ("design") {
        /// Name used for output folders.
        name: String ["-"];
        /// `translational` or `rotational`.
        kind: DesignKind ["-"];
    }
}

params! {
    /// A component test rig; hardware in `[rig.supply]`, `[rig.fluid]`, `[rig.valve]` and
    /// `[rig.cylinder]` or `[rig.motor]`.
    pub struct RigHead / RawRigHead ("rig") {
        /// Name used for the output folder.
        name: String ["-"];
        /// `cylinder` or `motor`.
        kind: RigKind ["-"];
        /// Simulated time (overrides `[simulation]`).
        duration_s: Option<f64> ["s"] = None, check AboveUpTo(0.0, 1e7);
        /// Initial chamber pressures [p1, p2] (absolute; default: valve centred holding the load).
        initial_pressure_bar: Option<Vec<f64>> ["bar"] = None;
    }
}

params! {
    /// What the rig actuator drives. Use the translational keys with a cylinder and the
    /// rotational keys with a motor.
    pub struct RigLoadSpec / RawRigLoad ("rig.load") {
        /// Mass added to the cylinder's moving mass.
        mass_kg: f64 ["kg"] = 0.0, check Range(0.0, 1e7);
        /// Viscous damping on a cylinder.
        damping_n_s_per_m: f64 ["N·s/m"] = 0.0, check Range(0.0, 1e10);
        /// Spring to the start position, cylinder.
        stiffness_n_per_m: f64 ["N/m"] = 0.0, check Range(0.0, 1e12);
        /// Constant force opposing extension, F_L of (3.12).
        force_n: f64 ["N"] = 0.0;
        /// Inertia added to the motor's.
        inertia_kg_m2: f64 ["kg·m²"] = 0.0, check Range(0.0, 1e8);
        /// Viscous damping on a motor.
        damping_n_m_s_per_rad: f64 ["N·m·s/rad"] = 0.0, check Range(0.0, 1e10);
        /// Torsion spring to the start angle, motor.
        stiffness_n_m_per_rad: f64 ["N·m/rad"] = 0.0, check Range(0.0, 1e12);
        /// Constant torque opposing positive rotation, T_L of (3.26).
        torque_n_m: f64 ["N·m"] = 0.0;
    }
}

params! {
    /// Rig drive: open-loop valve command or a P/PD position or speed loop, and its test signal.
    /// Signal values are in V (open loop), m or rad (position), m/s or rad/s (speed).
    pub struct RigControlSpec / RawRigControl ("rig.control") {
        /// `open-loop`, `position` or `speed`.
        mode: RigMode ["-"];
        /// Loop gain (V per m or rad; V per m/s or rad/s).
        kp: f64 ["V/unit"] = 0.0, check Range(0.0, 1e9);
        /// Derivative gain of the position loop.
        kd: f64 ["V·s/unit"] = 0.0, check Range(0.0, 1e9);
        /// `constant`, `step`, `sine` or `chirp`.
        signal: SignalKind ["-"];
        /// Constant value, value before a step, or offset of a sine/chirp.
        initial: f64 ["V or unit"] = 0.0, check Range(-1e6, 1e6);
        /// Value after a step.
        final_value: f64 ["V or unit"] = 0.0, check Range(-1e6, 1e6);
        /// Time of a step; start of a sine.
        start_s: f64 ["s"] = 0.0, check Range(0.0, 1e7);
        /// Amplitude of a sine or chirp.
        amplitude: f64 ["V or unit"] = 0.0, check Range(0.0, 1e6);
        /// Sine frequency; chirp start frequency.
        frequency_hz: f64 ["Hz"] = 1.0, check Range(1e-3, 1e4);
        /// Chirp end frequency.
        end_frequency_hz: f64 ["Hz"] = 10.0, check Range(1e-3, 1e4);
        /// Chirp sweep time.
        sweep_s: f64 ["s"] = 10.0, check Range(1e-3, 1e7);
    }
}
