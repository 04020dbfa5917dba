//! The load hanging on the cable below the crane tip (sections 2.1–2.2): a spring–damper
//! span with half its mass at the load end (2.7) and the other half at the top, where it sits
//! at the crane tip or moves with the cable at the tip sheave.
//!
//! Vertical coordinates, up positive, earth frame; z is the load's excursion from its static
//! position. With the cable's top end raised by Δ relative to the tip (the actuator hauling in)
//! the stretch is δ = δ₀ + z_tip + Δ − z and the tension F_c = k_c δ + b_c δ̇ (2.1–2.4), nothing
//! when slack. The load: M_tot z̈ = F_c − (F_g − F_b) − b_l(ż)ż (2.6–2.8).

use super::{CableSpan, Load};

crate::state_block! {
    /// The state the suspended load owns, and the energy through the cable.
    pub struct SuspensionState {
        /// Load excursion z from its static position.
        z_m ["m", 1e-6],
        /// Load velocity ż.
        v_m_s ["m/s", 1e-6],
        /// Energy dissipated by the cable's damping (2.2).
        cable_damping_j ["J", f64::INFINITY],
        /// Energy dissipated by the load's drag (2.8).
        drag_j ["J", f64::INFINITY],
        /// Work of the cable tension on the load ∫F_c ż dt.
        work_on_load_j ["J", f64::INFINITY],
        /// Work done on the cable by the moving crane tip.
        vessel_work_j ["J", f64::INFINITY],
    }
}

/// A load on a cable span, with the static quantities of its case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    pub span: CableSpan,
    pub load: Load,
    /// Mass at the load end M_tot (2.7), kg.
    pub load_end_mass_kg: f64,
    /// Submerged weight of load and lower half cable, N.
    pub load_weight_n: f64,
    /// Upper half of the cable mass, kg.
    pub top_mass_kg: f64,
    /// The upper half moves with the cable at the tip (else it sits at the crane tip).
    pub top_moves_with_cable: bool,
    /// Submerged gravity of cable material g(1 − ρ_w/ρ_c), m/s².
    pub cable_gravity_m_s2: f64,
    /// Static tension at the tip, N.
    pub static_tension_n: f64,
    /// Static cable stretch δ₀, m.
    pub static_stretch_m: f64,
}

/// The cable and load at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CableForces {
    /// Stretch δ, m.
    pub stretch_m: f64,
    /// Stretch rate δ̇, m/s.
    pub stretch_rate_m_s: f64,
    /// Tension F_c, N.
    pub tension_n: f64,
    /// Drag on the load, N (along its velocity).
    pub drag_n: f64,
    /// Load acceleration z̈, m/s².
    pub acceleration_m_s2: f64,
}

impl Suspension {
    /// The cable and load with the tip at `tip_z_m` (from its mean), moving at `tip_v_m_s`,
    /// and the cable's top end raised by `hauled_m` at `hauled_m_s` relative to the tip.
    #[inline]
    pub fn forces(
        &self,
        tip_z_m: f64,
        tip_v_m_s: f64,
        hauled_m: f64,
        hauled_m_s: f64,
        s: &SuspensionState,
    ) -> CableForces {
        let stretch = self.static_stretch_m + tip_z_m - s.z_m + hauled_m;
        let stretch_rate = tip_v_m_s - s.v_m_s + hauled_m_s;
        let tension = self.span.tension_n(stretch, stretch_rate); // (2.1)–(2.4)
        let drag = self.load.drag_n(s.v_m_s); // (2.8)
        CableForces {
            stretch_m: stretch,
            stretch_rate_m_s: stretch_rate,
            tension_n: tension,
            drag_n: drag,
            acceleration_m_s2: (tension - self.load_weight_n - drag) / self.load_end_mass_kg, // (2.6)
        }
    }

    /// Upper cable mass that moves with the actuator, kg.
    pub fn top_mass_on_actuator(&self) -> f64 {
        if self.top_moves_with_cable { self.top_mass_kg } else { 0.0 }
    }

    /// Force at the tip sheave the actuator carries per unit ratio: the tension, and the upper
    /// half's weight and tip-driven inertia when that half moves with the cable, N.
    #[inline]
    pub fn sheave_force_n(&self, tension_n: f64, tip_a_m_s2: f64) -> f64 {
        if self.top_moves_with_cable {
            tension_n + self.top_mass_kg * (self.cable_gravity_m_s2 + tip_a_m_s2)
        } else {
            tension_n
        }
    }

    /// Rates of the block, with `f` at the same state, the tip moving at `tip_v_m_s` and the
    /// upper half accelerating at `top_a_m_s2` (the tip's, plus the cable's at the sheave when
    /// it moves with the cable).
    #[inline]
    pub fn rates(&self, s: &SuspensionState, f: &CableForces, tip_v_m_s: f64, top_a_m_s2: f64) -> SuspensionState {
        SuspensionState {
            z_m: s.v_m_s,
            v_m_s: f.acceleration_m_s2,
            cable_damping_j: self.span.damping_power_w(f.stretch_m, f.stretch_rate_m_s),
            drag_j: f.drag_n * s.v_m_s,
            work_on_load_j: f.tension_n * s.v_m_s,
            // the tip sheave pushes on the cable with the tension plus the upper half's weight and
            // inertia
            vessel_work_j: tip_v_m_s * (f.tension_n + self.top_mass_kg * (self.cable_gravity_m_s2 + top_a_m_s2)),
        }
    }
}

impl SuspensionState {
    /// Adds the energy through the cable between `from` and `self` to the account.
    pub fn account(&self, from: &SuspensionState, acc: &mut crate::energy::EnergyAccount) {
        acc.vessel_work_j += self.vessel_work_j - from.vessel_work_j;
        acc.cable_damping_j += self.cable_damping_j - from.cable_damping_j;
        acc.load_drag_j += self.drag_j - from.drag_j;
        acc.work_on_load_j += self.work_on_load_j - from.work_on_load_j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::GRAVITY_M_S2;
    use crate::mechanics::Cable;

    fn suspension(top_moves: bool) -> Suspension {
        let cable = Cable {
            diameter_m: 0.034,
            axial_stiffness_n: 51e6,
            linear_mass_kg_per_m: 4.0,
            material_density_kg_m3: 7850.0,
            damping_ratio: 0.1,
        };
        let span = cable.span(1000.0);
        let load = Load {
            mass_kg: 30e3,
            displaced_volume_m3: 30e3 / 7850.0,
            added_mass_kg: 0.0,
            drag_coefficient: 1.0,
            projected_area_m2: 4.0,
            water_density_kg_m3: 1025.0,
        };
        let g = GRAVITY_M_S2 * (1.0 - 1025.0 / 7850.0);
        let w = load.submerged_weight_n() + 0.5 * span.mass_kg * g;
        Suspension {
            span,
            load,
            load_end_mass_kg: 30e3 + 0.5 * span.mass_kg,
            load_weight_n: w,
            top_mass_kg: 0.5 * span.mass_kg,
            top_moves_with_cable: top_moves,
            cable_gravity_m_s2: g,
            static_tension_n: w,
            static_stretch_m: w / span.stiffness_n_per_m,
        }
    }

    #[test]
    fn at_the_static_state_the_load_is_in_equilibrium_and_a_rise_stretches_the_cable() {
        let s = suspension(false);
        let f = s.forces(0.0, 0.0, 0.0, 0.0, &SuspensionState::default());
        assert!((f.tension_n - s.static_tension_n).abs() < 1e-9 * s.static_tension_n);
        assert!(f.acceleration_m_s2.abs() < 1e-12);
        // hauling in 1 cm stretches the cable by 1 cm: k_c·0.01 more tension (2.4)
        let f = s.forces(0.0, 0.0, 0.01, 0.0, &SuspensionState::default());
        assert!((f.tension_n - s.static_tension_n - 0.01 * 51e6 / 1000.0).abs() < 1e-12 * s.static_tension_n);
        // a slack cable carries nothing and the load falls at its submerged weight over M_tot
        let f = s.forces(0.0, 0.0, -1.01 * s.static_stretch_m, 0.0, &SuspensionState::default());
        assert_eq!(f.tension_n, 0.0);
        assert!((f.acceleration_m_s2 + s.load_weight_n / s.load_end_mass_kg).abs() < 1e-12);
        // the upper half adds its weight and inertia only when it moves with the cable
        assert_eq!(s.sheave_force_n(1e5, 2.0), 1e5);
        let m = suspension(true);
        assert!((m.sheave_force_n(1e5, 2.0) - 1e5 - m.top_mass_kg * (m.cable_gravity_m_s2 + 2.0)).abs() < 1e-9);
    }
}
