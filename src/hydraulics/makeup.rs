//! Anti-cavitation (make-up) check valves: from a boost line held at a charge pressure into
//! each actuator line, so that a chamber the load drives to suction is refilled instead of
//! going to vacuum. Each check valve opens when the chamber falls below the boost pressure less
//! its cracking pressure and passes a flow linear in the pressure below that (the relief
//! valve's characteristic, mirrored).

/// The boost line and its check valves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MakeUp {
    /// Boost (charge) pressure, absolute, Pa.
    pub boost_pa: f64,
    /// Cracking pressure of a check valve, Pa.
    pub cracking_pa: f64,
    /// Flow gradient of an open check valve, m³/(s·Pa).
    pub gradient_m3_s_per_pa: f64,
    /// Flow of the charge pump that holds the boost line (its relief returns what the check
    /// valves do not take), m³/s.
    pub charge_flow_m3_s: f64,
    /// Overall efficiency of the charge pump.
    pub charge_pump_efficiency: f64,
}

/// The make-up flows into both lines at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MakeUpFlows {
    /// Flow into line 1 (A), m³/s.
    pub q1_m3_s: f64,
    /// Flow into line 2 (B), m³/s.
    pub q2_m3_s: f64,
    /// Hydraulic power the boost line delivers, (p_b − p_t)(q₁ + q₂), W.
    pub delivered_w: f64,
    /// Power lost across the check valves, Σ (p_b − p) q, W.
    pub check_valve_w: f64,
}

impl MakeUp {
    /// Pressure (absolute) below which a check valve opens, Pa.
    pub fn opening_pa(&self) -> f64 {
        self.boost_pa - self.cracking_pa
    }

    /// Flow of one check valve into a line at pressure `p_pa`, m³/s.
    #[inline]
    pub fn flow(&self, p_pa: f64) -> f64 {
        self.gradient_m3_s_per_pa * (self.opening_pa() - p_pa).max(0.0)
    }

    /// Both lines' flows at pressures `p1`, `p2` with the tank at `p_t` (Pa).
    #[inline]
    pub fn flows(&self, p1: f64, p2: f64, p_t: f64) -> MakeUpFlows {
        let (q1, q2) = (self.flow(p1), self.flow(p2));
        MakeUpFlows {
            q1_m3_s: q1,
            q2_m3_s: q2,
            delivered_w: (self.boost_pa - p_t) * (q1 + q2),
            check_valve_w: (self.boost_pa - p1) * q1 + (self.boost_pa - p2) * q2,
        }
    }

    /// Shaft power of the charge pump, (p_b − p_t) Q_c / η, W: it runs whether or not the
    /// check valves take its flow.
    pub fn charge_shaft_power_w(&self, p_t: f64) -> f64 {
        (self.boost_pa - p_t) * self.charge_flow_m3_s / self.charge_pump_efficiency
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> MakeUp {
        MakeUp {
            boost_pa: 21e5,
            cracking_pa: 0.5e5,
            gradient_m3_s_per_pa: 1e-3 / 5e5,
            charge_flow_m3_s: 2e-3,
            charge_pump_efficiency: 0.85,
        }
    }

    #[test]
    fn closed_above_the_opening_and_linear_below() {
        let m = unit();
        assert_eq!(m.flow(20.5e5), 0.0);
        assert_eq!(m.flow(300e5), 0.0);
        // 5 bar below the opening: the rated 1e-3 m³/s
        assert!((m.flow(15.5e5) - 1e-3).abs() < 1e-15);
        let f = m.flows(15.5e5, 200e5, 1e5);
        assert_eq!(f.q2_m3_s, 0.0);
        // what the boost delivers is what enters the chamber plus the check valve's loss
        let into_chamber = (15.5e5 - 1e5) * f.q1_m3_s;
        assert!((f.delivered_w - into_chamber - f.check_valve_w).abs() < 1e-9);
        assert!((f.check_valve_w - 5.5e5 * 1e-3).abs() < 1e-9);
    }
}
