//! Lowering and hoisting while compensating: the load on a cable whose length the winch changes
//! during the run, from the deck through the splash zone to depth (or back).
//!
//! The winch pays out L(t) (a [`PayoutProfile`], an ideal speed source); the compensating
//! actuator hauls in h on top of it. With the crane tip at z_tip above the mean water level and
//! the load's top (where the cable is made fast) at z_a, the stretch is
//! δ = z_tip + h − z_a − L(t) and the tension F_c = k_c δ + b_c δ̇ with k_c = EA/L(t) (2.1, 2.4)
//! and b_c = 2ζ√(k_c m_c) (2.2). Half the cable mass is lumped at the load, half at the tip
//! (2.7); both halves grow as the cable pays out, and the part below the mean water level
//! weighs g(1 − ρ_w/ρ_c) a kilogram, the part above it g. The load's water forces (buoyancy,
//! added mass, drag, slamming) follow its submerged fraction against the local wave elevation
//! ([`SplashBody`]); on a drum (the rotational system) the outer layer's diameter, the ratio
//! i = D_dr/2 and the drum's inertia follow the cable left on it (2.9)–(2.11).
//!
//! The energy account stays closed with four new entries: the winch's work −∫F_c L̇ dt, the
//! water's work on the load ∫(F_b + F_s − m_a f z̈_a) ż_a dt, and the parametric power of the
//! changing masses, weights, stiffness and drum inertia, ½Ṁv² + Ẇz + ½k̇δ² + ½J̇q̇² (what
//! changes a stored energy at a fixed state).

use super::payout::{PayoutProfile, PayoutState};
use crate::constants::GRAVITY_M_S2;
use crate::mechanics::{Cable, Drum, SplashBody, SplashForces};
use crate::sea::surface::SurfaceTable;

/// The drum the cable is spooled on, when the compensating actuator turns it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchDrum {
    pub drum: Drum,
    /// Cable on the drum with nothing paid out, m.
    pub capacity_m: f64,
}

/// The drum at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DrumAt {
    /// The outer layer, 1-based.
    pub layer: usize,
    /// Ratio i = D_dr/2 of the outer layer (2.9, 5.5), m/rad.
    pub ratio_m: f64,
    /// Inertia of drum and wound cable (2.11), kg·m².
    pub inertia_kg_m2: f64,
    /// Its rate, −ρA_c r² L̇ (2.11 differentiated), kg·m²/s.
    pub inertia_rate_kg_m2_s: f64,
}

/// Everything the pay-out sets at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Instant {
    pub payout: PayoutState,
    /// k_c = EA/L (2.1), N/m, and its rate, N/(m·s).
    pub stiffness_n_per_m: f64,
    pub stiffness_rate_n_per_m_s: f64,
    /// b_c = 2ζ√(k_c m_c) (2.2), N·s/m.
    pub damping_n_s_per_m: f64,
    /// Load-end mass without added mass, M_l + ½ρA_cL (2.7), kg, and its rate, kg/s.
    pub end_mass_kg: f64,
    pub end_mass_rate_kg_s: f64,
    /// Weight at the load end (the dry load and the lower cable half, the wet part of the cable
    /// less its buoyancy), N, and its rate, N/s.
    pub end_weight_n: f64,
    pub end_weight_rate_n_s: f64,
    /// The upper cable half at the tip: mass, kg, and weight, N, with their rates.
    pub top_mass_kg: f64,
    pub top_mass_rate_kg_s: f64,
    pub top_weight_n: f64,
    pub top_weight_rate_n_s: f64,
    /// The drum (rotational systems).
    pub drum: Option<DrumAt>,
}

/// The cable and the load at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LoadForces {
    pub stretch_m: f64,
    pub stretch_rate_m_s: f64,
    /// Cable tension F_c, N (nothing when slack).
    pub tension_n: f64,
    /// Height of the load's top above the mean water level, m.
    pub top_z_m: f64,
    /// Water surface at the load, m.
    pub surface_m: f64,
    pub water: SplashForces,
    /// Load acceleration, m/s².
    pub acceleration_m_s2: f64,
    /// Power of buoyancy, slamming and the added-mass force on the load, W.
    pub water_power_w: f64,
    /// Power the drag dissipates, W.
    pub drag_power_w: f64,
}

/// The quasi-static load at one pay-out: following the commanded pay-out in still water.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QuasiStatic {
    /// Tension at the tip, N: the end weight less the buoyancy, the commanded speed's drag and
    /// the commanded acceleration's inertia.
    pub tension_n: f64,
    /// Static submerged weight at the load end, N: the end weight less the buoyancy (what the
    /// slack criterion of DNV-RP-H103 §4.7.2 compares with).
    pub static_weight_n: f64,
    /// Stretch, m.
    pub stretch_m: f64,
    /// Height of the load's top above the mean water level, m.
    pub top_z_m: f64,
    /// Submerged fraction.
    pub submerged_fraction: f64,
}

/// A lowering or hoisting operation.
#[derive(Debug, Clone, PartialEq)]
pub struct Lowering {
    pub profile: PayoutProfile,
    pub cable: Cable,
    /// Dry mass of the load M_l, kg.
    pub load_mass_kg: f64,
    /// The load's water properties; its height separates its top (the cable) from its bottom.
    pub body: SplashBody,
    /// Height of the crane tip above the mean water level at the start, m.
    pub tip_height_m: f64,
    /// The wave elevation at the load (the vessel's own realisation, 1.31).
    pub surface: SurfaceTable,
    pub drum: Option<WinchDrum>,
    /// Slack-cable limit: the least tension allowed as a fraction of the quasi-static one
    /// (DNV-RP-H103 §4.7.2: 0.1).
    pub slack_limit: f64,
    /// The load hanging still at the start length.
    pub start: QuasiStatic,
    /// Paid-out length at the start, m.
    pub start_length_m: f64,
}

impl Lowering {
    /// An operation on still water without a drum; the start state follows from the profile.
    pub fn new(profile: PayoutProfile, cable: Cable, load_mass_kg: f64, body: SplashBody, tip_height_m: f64) -> Self {
        let mut l = Lowering {
            profile,
            cable,
            load_mass_kg,
            body,
            tip_height_m,
            surface: SurfaceTable::still(),
            drum: None,
            slack_limit: 0.1,
            start: QuasiStatic::default(),
            start_length_m: 0.0,
        };
        l.start_length_m = l.profile.at(0.0).length_m;
        l.start = l.quasi_static(&l.instant(0.0));
        l
    }

    /// Gravity on a kilogram of cable in water, g(1 − ρ_w/ρ_c), m/s².
    pub fn wet_cable_gravity_m_s2(&self) -> f64 {
        GRAVITY_M_S2 * (1.0 - self.body.water_density_kg_m3 / self.cable.material_density_kg_m3)
    }

    /// The pay-out and what it sets at `t_s`.
    #[inline]
    pub fn instant(&self, t_s: f64) -> Instant {
        let p = self.profile.at(t_s);
        let (l, ld) = (p.length_m, p.speed_m_s);
        let c = &self.cable;
        let k = c.axial_stiffness_n / l; // (2.1)
        let mu = c.linear_mass_kg_per_m;
        // the cable below the mean water level (the tip at its start height)
        let (wet, wet_rate) = if l > self.tip_height_m { (l - self.tip_height_m.max(0.0), ld) } else { (0.0, 0.0) };
        let gw = self.wet_cable_gravity_m_s2();
        let half_w = 0.5 * mu * (GRAVITY_M_S2 * (l - wet) + gw * wet);
        let half_w_rate = 0.5 * mu * (GRAVITY_M_S2 * (ld - wet_rate) + gw * wet_rate);
        let half_m = 0.5 * mu * l; // (2.7), n = 2
        Instant {
            payout: p,
            stiffness_n_per_m: k,
            stiffness_rate_n_per_m_s: -k * ld / l,
            damping_n_s_per_m: 2.0 * c.damping_ratio * (k * mu * l).sqrt(), // (2.2)
            end_mass_kg: self.load_mass_kg + half_m,
            end_mass_rate_kg_s: 0.5 * mu * ld,
            end_weight_n: self.load_mass_kg * GRAVITY_M_S2 + half_w,
            end_weight_rate_n_s: half_w_rate,
            top_mass_kg: half_m,
            top_mass_rate_kg_s: 0.5 * mu * ld,
            top_weight_n: half_w,
            top_weight_rate_n_s: half_w_rate,
            drum: self.drum.map(|d| self.drum_at(&d, &p)),
        }
    }

    /// The drum with `p` paid out: the layer, ratio and inertia of (2.9)–(2.11).
    fn drum_at(&self, d: &WinchDrum, p: &PayoutState) -> DrumAt {
        let st = d.drum.state(&self.cable, d.capacity_m - p.length_m);
        let r = 0.5 * st.effective_diameter_m; // (2.9)
        DrumAt {
            layer: st.layers,
            ratio_m: r,
            inertia_kg_m2: st.inertia_kg_m2,
            inertia_rate_kg_m2_s: -self.cable.linear_mass_kg_per_m * r * r * p.speed_m_s, // (2.11)
        }
    }

    /// Paid-out lengths at which the drum's outer layer changes, in the order paying out
    /// passes them: the capacity less the cable of the full inner layers (2.10), m.
    pub fn layer_change_lengths_m(&self) -> Vec<f64> {
        let Some(d) = &self.drum else { return Vec::new() };
        let mut wound = 0.0;
        let mut out = Vec::new();
        for n in 1..=10_000 {
            wound += d.drum.layer_length_m(&self.cable, n);
            if wound >= d.capacity_m {
                break;
            }
            out.push(d.capacity_m - wound);
        }
        out.reverse();
        out
    }

    /// The quasi-static load at the instant `c`: following the commanded pay-out in still
    /// water with the vessel still, at the stretch its tension gives. The tension carries the
    /// weight less the buoyancy, the drag of the commanded speed and the inertia of the
    /// commanded acceleration, F = W − F_b − F_d(v) + (M + m_a f)a with v = −L̇(1 + F/EA) and
    /// a = −L̈(1 + F/EA), the load moving with the pay-out and the growth of its stretch (2.6);
    /// a fixed point of stretch, submergence and tension, contracting by the buoyancy gradient
    /// over k_c and F/EA.
    pub fn quasi_static(&self, c: &Instant) -> QuasiStatic {
        let b = &self.body;
        let mut q = QuasiStatic::default();
        for _ in 0..6 {
            // the load goes faster than the pay-out by the growth of the stretch, δ = F L/EA
            let along = 1.0 + q.tension_n / self.cable.axial_stiffness_n;
            let (v, a) = (-c.payout.speed_m_s * along, -c.payout.acceleration_m_s2 * along);
            let top = self.tip_height_m - c.payout.length_m - q.stretch_m;
            let w = b.forces(top - b.height_m, v, 0.0, 0.0);
            let f = w.submerged_fraction;
            let tension = c.end_weight_n - w.buoyancy_n - w.drag_n + (c.end_mass_kg + w.added_mass_kg) * a;
            let next = QuasiStatic {
                tension_n: tension,
                static_weight_n: c.end_weight_n - w.buoyancy_n,
                stretch_m: tension / c.stiffness_n_per_m,
                top_z_m: top,
                submerged_fraction: f,
            };
            let settled = next.tension_n == q.tension_n && next.stretch_m == q.stretch_m;
            q = next;
            if settled {
                break;
            }
        }
        q
    }

    /// The cable and the load at `t_s` with the tip `tip_z_m` above its start height moving
    /// at `tip_v_m_s`, the actuator having hauled in `hauled_m` at `hauled_m_s`, and the load
    /// `z_m` above its start position moving at `v_m_s`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn forces(
        &self,
        c: &Instant,
        t_s: f64,
        tip_z_m: f64,
        tip_v_m_s: f64,
        hauled_m: f64,
        hauled_m_s: f64,
        z_m: f64,
        v_m_s: f64,
    ) -> LoadForces {
        let stretch = self.start.stretch_m + tip_z_m + hauled_m - z_m - (c.payout.length_m - self.start_length_m);
        let rate = tip_v_m_s + hauled_m_s - v_m_s - c.payout.speed_m_s;
        // (2.4); a cable cannot push, so the damping cannot take the tension below zero
        let tension =
            if stretch > 0.0 { (c.stiffness_n_per_m * stretch + c.damping_n_s_per_m * rate).max(0.0) } else { 0.0 };
        let top = self.start.top_z_m + z_m;
        let bottom = top - self.body.height_m;
        let (eta, eta_dot, _) = self.surface.at(t_s);
        // the water's vertical velocity at the middle of the submerged part
        let h = (eta - bottom).clamp(0.0, self.body.height_m);
        let w = self.surface.velocity_at_depth(eta_dot, bottom + 0.5 * h);
        let water = self.body.forces(bottom, v_m_s, eta, w);
        let inertia = c.end_mass_kg + water.added_mass_kg;
        let a = (tension - c.end_weight_n + water.buoyancy_n + water.drag_n + water.slamming_n) / inertia;
        LoadForces {
            stretch_m: stretch,
            stretch_rate_m_s: rate,
            tension_n: tension,
            top_z_m: top,
            surface_m: eta,
            water,
            acceleration_m_s2: a,
            water_power_w: (water.buoyancy_n + water.slamming_n - water.added_mass_kg * a) * v_m_s,
            drag_power_w: -water.drag_n * v_m_s,
        }
    }

    /// Power of the changing masses, weights and stiffness at a fixed state: what makes
    /// d/dt(½Mv² + ½m_t v_t² + Wz + W_t z_t + ½kδ²) differ from the forces' power, W. The drum's
    /// ½J̇q̇² is the actuator's ([`DrumAt::inertia_rate_kg_m2_s`]).
    #[inline]
    pub fn parametric_power_w(
        &self,
        c: &Instant,
        f: &LoadForces,
        z_m: f64,
        v_m_s: f64,
        tip_z_m: f64,
        tip_v_m_s: f64,
    ) -> f64 {
        let elastic =
            if f.stretch_m > 0.0 { 0.5 * c.stiffness_rate_n_per_m_s * f.stretch_m * f.stretch_m } else { 0.0 };
        0.5 * c.end_mass_rate_kg_s * v_m_s * v_m_s
            + 0.5 * c.top_mass_rate_kg_s * tip_v_m_s * tip_v_m_s
            + c.end_weight_rate_n_s * z_m
            + c.top_weight_rate_n_s * tip_z_m
            + elastic
    }

    /// The load's position against the commanded descent: the top of the load above where the
    /// quasi-static load would be at this pay-out, m.
    #[inline]
    pub fn load_error_m(&self, c: &Instant, z_m: f64) -> f64 {
        self.load_error_against(&self.quasi_static(c), z_m)
    }

    /// As [`Self::load_error_m`] with the instant's quasi-static load `q` already known.
    #[inline]
    pub fn load_error_against(&self, q: &QuasiStatic, z_m: f64) -> f64 {
        self.start.top_z_m + z_m - q.top_z_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operations::PayoutSpec;

    fn cable() -> Cable {
        Cable {
            diameter_m: 0.034,
            axial_stiffness_n: 51e6,
            linear_mass_kg_per_m: 4.0,
            material_density_kg_m3: 7850.0,
            damping_ratio: 0.1,
        }
    }

    fn body() -> SplashBody {
        SplashBody {
            height_m: 2.5,
            plan_area_m2: 12.0,
            displaced_volume_m3: 30e3 / 7850.0,
            added_mass_kg: 25e3,
            drag_coefficient: 2.5,
            slamming_coefficient: 5.0,
            water_density_kg_m3: 1025.0,
        }
    }

    fn lowering(from: f64, to: f64) -> Lowering {
        let spec = PayoutSpec {
            start_length_m: from,
            target_length_m: to,
            max_speed_m_s: 1.0,
            max_acceleration_m_s2: 0.2,
            start_s: 5.0,
            holds: vec![],
        };
        let mut l = Lowering::new(PayoutProfile::new(&spec).unwrap(), cable(), 30e3, body(), 20.0);
        l.drum = Some(WinchDrum {
            drum: Drum { core_diameter_m: 2.6, width_m: 1.47, empty_inertia_kg_m2: 3e4, cable_capacity_m: 3050.0 },
            capacity_m: 3050.0,
        });
        l
    }

    #[test]
    fn the_rates_are_the_derivatives_of_what_they_belong_to() {
        let l = lowering(10.0, 3000.0);
        // in the air, crossing the surface (cable wet from 20 m) and deep
        for t in [7.0, 18.3, 40.0, 1500.0] {
            let (a, b, d) = (l.instant(t - 1e-4), l.instant(t + 1e-4), 2e-4);
            let c = l.instant(t);
            let fd = |x: f64, y: f64| (y - x) / d;
            assert!(
                (fd(a.stiffness_n_per_m, b.stiffness_n_per_m) - c.stiffness_rate_n_per_m_s).abs()
                    < 1e-6 * c.stiffness_n_per_m,
                "{t}"
            );
            assert!((fd(a.end_mass_kg, b.end_mass_kg) - c.end_mass_rate_kg_s).abs() < 1e-6);
            assert!((fd(a.end_weight_n, b.end_weight_n) - c.end_weight_rate_n_s).abs() < 1e-4);
            assert!((fd(a.top_weight_n, b.top_weight_n) - c.top_weight_rate_n_s).abs() < 1e-4);
            let (ja, jb, jc) = (a.drum.unwrap(), b.drum.unwrap(), c.drum.unwrap());
            if ja.layer == jb.layer {
                assert!((fd(ja.inertia_kg_m2, jb.inertia_kg_m2) - jc.inertia_rate_kg_m2_s).abs() < 1e-4, "{t}");
            }
        }
        // a wet metre of cable weighs g(1 − ρ_w/ρ_c): half of it at each end
        let deep = l.instant(1500.0);
        assert!((deep.end_weight_rate_n_s - 0.5 * 4.0 * l.wet_cable_gravity_m_s2()).abs() < 1e-9);
        assert!(
            (l.instant(7.0).end_weight_rate_n_s - 0.5 * 4.0 * GRAVITY_M_S2 * l.instant(7.0).payout.speed_m_s).abs()
                < 1e-9
        );
    }

    #[test]
    fn the_drum_layer_changes_where_2_10_says() {
        let l = lowering(10.0, 3000.0);
        let changes = l.layer_change_lengths_m();
        // 3050 m on the drum of the report's size: 8 layers, so 7 changes
        assert_eq!(changes.len(), 7);
        let d = l.drum.unwrap();
        let first = 3050.0 - d.drum.layer_length_m(&l.cable, 1);
        assert!((changes[6] - first).abs() < 1e-9, "{} against {first}", changes[6]);
        for (k, &at) in changes.iter().enumerate() {
            let layer =
                |len: f64| l.drum_at(&d, &PayoutState { length_m: len, speed_m_s: 0.0, acceleration_m_s2: 0.0 }).layer;
            // just before it is paid out the outer layer is the (8 − k)th, just after one lower
            assert_eq!(layer(at - 1e-6), 8 - k, "change {k} at {at} m");
            assert_eq!(layer(at + 1e-6), 7 - k);
        }
    }

    #[test]
    fn the_load_starts_at_rest_hanging_at_its_quasi_static_stretch() {
        // 10 m from a tip 20 m up: the load in the air, its bottom 7.5 m above the water
        let l = lowering(10.0, 3000.0);
        assert_eq!(l.start.submerged_fraction, 0.0);
        let c = l.instant(0.0);
        assert!((l.start.tension_n - (30e3 + 20.0) * GRAVITY_M_S2).abs() < 1e-6);
        let f = l.forces(&c, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!((f.tension_n - l.start.tension_n).abs() < 1e-9 * l.start.tension_n);
        assert!(f.acceleration_m_s2.abs() < 1e-12);
        assert!(l.load_error_m(&c, 0.0).abs() < 1e-12);
        // 18.75 m from the same tip: the top 1.25 m up less the stretch, just over half in
        let h = lowering(18.75, 3000.0);
        let f = (1.25 + h.start.stretch_m) / 2.5;
        assert!((h.start.submerged_fraction - f).abs() < 1e-12, "{} against {f}", h.start.submerged_fraction);
        let buoyancy = f * 1025.0 * GRAVITY_M_S2 * 30e3 / 7850.0;
        assert!((h.start.tension_n - ((30e3 + 37.5) * GRAVITY_M_S2 - buoyancy)).abs() < 1e-6);
        let c = h.instant(0.0);
        let f = h.forces(&c, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(f.acceleration_m_s2.abs() < 1e-9, "{}", f.acceleration_m_s2);
    }
}
