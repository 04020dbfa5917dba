//! Winch drum with cable layers (section 2.3, eqs. 2.9–2.11).

use super::cable::Cable;

/// Drum properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drum {
    /// Core (empty) diameter d_D in m.
    pub core_diameter_m: f64,
    /// Width between flanges w_D in m.
    pub width_m: f64,
    /// Inertia of the empty drum (and what turns with it) J_d0 in kg·m².
    pub empty_inertia_kg_m2: f64,
    /// Total cable length spooled on the drum when no cable is paid out, in m.
    pub cable_capacity_m: f64,
}

/// What the drum carries at one operating depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumState {
    /// Cable still on the drum in m.
    pub wound_length_m: f64,
    /// Number of layers, the outer one possibly partial.
    pub layers: usize,
    /// Effective diameter of the outer layer D_dr in m (2.9).
    pub effective_diameter_m: f64,
    /// Inertia of drum plus wound cable in kg·m² (2.11).
    pub inertia_kg_m2: f64,
}

impl Drum {
    /// Effective diameter of layer `n` (1-based) (2.9).
    pub fn layer_diameter_m(&self, cable: &Cable, n: usize) -> f64 {
        self.core_diameter_m + cable.diameter_m + 2.0 * (n as f64 - 1.0) * 0.8 * cable.diameter_m
    }

    /// Cable length of a full layer `n` in m (2.10).
    pub fn layer_length_m(&self, cable: &Cable, n: usize) -> f64 {
        std::f64::consts::PI * self.layer_diameter_m(cable, n) * self.width_m / cable.diameter_m
    }

    /// Layers, diameter and inertia with `wound_length_m` of cable on the drum.
    pub fn state(&self, cable: &Cable, wound_length_m: f64) -> DrumState {
        let mut left = wound_length_m.max(0.0);
        let mut inertia = self.empty_inertia_kg_m2;
        let mut n = 1;
        loop {
            let full = self.layer_length_m(cable, n);
            let r = 0.5 * self.layer_diameter_m(cable, n);
            let here = left.min(full);
            inertia += cable.linear_mass_kg_per_m * here * r * r; // (2.11), pro rata for a partial layer
            left -= here;
            if left <= 0.0 || n > 10_000 {
                break;
            }
            n += 1;
        }
        DrumState {
            wound_length_m,
            layers: n,
            effective_diameter_m: self.layer_diameter_m(cable, n),
            inertia_kg_m2: inertia,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable() -> Cable {
        Cable {
            diameter_m: 0.034,
            axial_stiffness_n: 5e7,
            linear_mass_kg_per_m: 4.0,
            material_density_kg_m3: 7850.0,
            damping_ratio: 0.1,
        }
    }

    #[test]
    fn layers_diameter_and_inertia_follow_2_9_to_2_11() {
        let c = cable();
        let d = Drum { core_diameter_m: 2.6, width_m: 1.47, empty_inertia_kg_m2: 3e4, cable_capacity_m: 3050.0 };
        assert!((d.layer_diameter_m(&c, 1) - 2.634).abs() < 1e-12);
        assert!((d.layer_diameter_m(&c, 8) - (2.634 + 14.0 * 0.0272)).abs() < 1e-12);
        let l1 = d.layer_length_m(&c, 1);
        assert!((l1 - std::f64::consts::PI * 2.634 * 1.47 / 0.034).abs() < 1e-9);
        // half a first layer
        let s = d.state(&c, 0.5 * l1);
        assert_eq!(s.layers, 1);
        assert!((s.inertia_kg_m2 - (3e4 + 4.0 * 0.5 * l1 * 1.317f64.powi(2))).abs() < 1e-6);
        // a full drum of 3050 m needs 8 layers and ends near 3 m
        let full = d.state(&c, 3050.0);
        assert_eq!(full.layers, 8);
        assert!((full.effective_diameter_m - 3.0).abs() < 0.05);
        assert!(full.inertia_kg_m2 > 5e4 && full.inertia_kg_m2 < 6.5e4);
    }
}
