//! Minimum-installed-power sizing as a geometric program.
//!
//! Variables: the actuator capacity C (piston area A_p or displacement D_m), the load pressure
//! p_L, the supply pressure p_s, the flow Q and the installed pump power P. Objective: P.
//! Constraints, each a monomial or posynomial ≤ 1:
//! - load (3.5)/(3.23): L/(η_m C p_L) ≤ 1;
//! - speed (3.6)/(3.24): C s/(η_v Q) ≤ 1;
//! - valve (3.7): (p_L + p_t + ρQ²/(C_d A_v)²)/p_s ≤ 1 with the largest valve A_v available;
//! - valve authority (3.4): p_L/(f p_s) ≤ 1 (f = ⅔ is the maximum-power point);
//! - pump power: p_s Q/(η_p P) ≤ 1;
//! - ratings and catalogue ranges: p_L ≤ rating, p_s within its range (or fixed), C within the
//!   catalogue range, Q ≤ the largest pump.
//!
//! With p_s fixed and f = ⅔ the authority binds and the optimum is the classical design; a
//! free p_s under an actuator rating, or a large valve with less authority, move it.

use super::gp::{Failure, Problem, Solution, Term};

/// Requirements and limits of one convex sizing, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexInput {
    /// Cylinder (N, m/s, m²) or motor (N·m, rad/s, m³/rad).
    pub rotational: bool,
    /// Load L to carry.
    pub load: f64,
    /// Actuator speed s.
    pub speed: f64,
    pub mechanical_efficiency: f64,
    pub volumetric_efficiency: f64,
    pub pump_efficiency: f64,
    /// f of the authority constraint p_L ≤ f p_s.
    pub load_pressure_fraction: f64,
    pub oil_density_kg_m3: f64,
    pub discharge_coefficient: f64,
    pub tank_pressure_pa: f64,
    /// Fixed p_s, or its (min, max).
    pub supply: SupplyPressure,
    pub actuator_rating_pa: Option<f64>,
    /// Capacity range (m² or m³/rad).
    pub capacity_range: Option<(f64, f64)>,
    /// Flow area of the largest valve per edge, m²; None: no valve limit.
    pub max_valve_area_m2: Option<f64>,
    pub max_pump_flow_m3_s: Option<f64>,
    /// Fix the capacity (catalogue snapping).
    pub fixed_capacity: Option<f64>,
}

/// How the supply pressure enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupplyPressure {
    Fixed(f64),
    Range(f64, f64),
}

/// A solved convex sizing.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexResult {
    pub capacity: f64,
    pub load_pressure_pa: f64,
    pub supply_pressure_pa: f64,
    pub flow_m3_s: f64,
    /// Installed pump power p_s Q/η_p, W.
    pub power_w: f64,
    /// Smallest valve flow area per edge that passes Q at the optimum (3.8), m².
    pub valve_area_m2: f64,
    /// Active constraints: name and price d log P/d log(relaxation).
    pub active: Vec<(String, f64)>,
    /// Per requirement or limit: name, d log P/d log(value) (≈ % power per % change).
    pub sensitivities: Vec<(String, f64)>,
    pub iterations: u32,
}

/// Why the convex sizing has no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum ConvexError {
    /// No design meets every requirement: the conflicting ones, and by how much each of the
    /// relaxed ones would have to give.
    Infeasible {
        conflicting: Vec<String>,
        relax: Vec<(String, f64)>,
    },
    Solver(String),
}

impl std::fmt::Display for ConvexError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConvexError::Infeasible { conflicting, relax } => {
                write!(f, "no design meets every requirement; these are in conflict: {}", conflicting.join("; "))?;
                let short: f64 = relax.iter().map(|(_, x)| x).product();
                if short > 1.0 {
                    write!(f, " (between them they fall short by {:.1} %)", (short - 1.0) * 100.0)?;
                }
                Ok(())
            }
            ConvexError::Solver(s) => write!(f, "the convex solver stopped: {s}"),
        }
    }
}

struct Built {
    problem: Problem,
    // variable indices
    cap: usize,
    pl: usize,
    ps: usize,
    q: usize,
    p: usize,
}

fn build(inp: &ConvexInput) -> Built {
    let (load_name, speed_name, cap_name, eq_load, eq_speed) = if inp.rotational {
        ("load torque", "shaft speed", "displacement", "(3.23)", "(3.24)")
    } else {
        ("load force", "piston speed", "piston area", "(3.5)", "(3.6)")
    };
    let mut g = Problem::default();
    let cap = g.add_var(cap_name);
    let pl = g.add_var("load pressure");
    let ps = g.add_var("supply pressure");
    let q = g.add_var("flow");
    let p = g.add_var("pump power");
    let k_load = g.add_param(load_name, inp.load);
    let k_speed = g.add_param(speed_name, inp.speed);
    let k_em = g.add_param("mechanical efficiency", inp.mechanical_efficiency);
    let k_ev = g.add_param("volumetric efficiency", inp.volumetric_efficiency);
    let k_ep = g.add_param("pump efficiency", inp.pump_efficiency);
    let k_f = g.add_param("load pressure fraction", inp.load_pressure_fraction);
    g.at_most_one(
        &format!("{load_name} {eq_load}"),
        vec![Term::constant(1.0).param(k_load, 1.0).param(k_em, -1.0).var(cap, -1.0).var(pl, -1.0)],
    );
    g.at_most_one(
        &format!("{speed_name} {eq_speed}"),
        vec![Term::constant(1.0).param(k_speed, 1.0).param(k_ev, -1.0).var(cap, 1.0).var(q, -1.0)],
    );
    let mut valve = vec![Term::constant(1.0).var(pl, 1.0).var(ps, -1.0)];
    if inp.tank_pressure_pa > 0.0 {
        let k_t = g.add_param("tank pressure", inp.tank_pressure_pa);
        valve.push(Term::constant(1.0).param(k_t, 1.0).var(ps, -1.0));
    }
    if let Some(av) = inp.max_valve_area_m2 {
        let k_rho = g.add_param("oil density", inp.oil_density_kg_m3);
        let k_cd = g.add_param("discharge coefficient", inp.discharge_coefficient);
        let k_av = g.add_param("largest valve", av);
        valve.push(Term::constant(1.0).param(k_rho, 1.0).param(k_cd, -2.0).param(k_av, -2.0).var(q, 2.0).var(ps, -1.0));
    }
    g.at_most_one("valve pressure drop (3.7)", valve);
    g.at_most_one(
        "valve authority: p_L ≤ f·p_s (3.4)",
        vec![Term::constant(1.0).var(pl, 1.0).param(k_f, -1.0).var(ps, -1.0)],
    );
    g.at_most_one(
        "pump power p_s·Q/η_p",
        vec![Term::constant(1.0).var(ps, 1.0).var(q, 1.0).param(k_ep, -1.0).var(p, -1.0)],
    );
    match inp.supply {
        SupplyPressure::Fixed(v) => {
            let k = g.add_param("supply pressure", v);
            g.equals_one("supply pressure fixed", Term::constant(1.0).var(ps, 1.0).param(k, -1.0));
        }
        SupplyPressure::Range(lo, hi) => {
            let kl = g.add_param("lowest supply pressure", lo);
            let kh = g.add_param("highest supply pressure", hi);
            g.at_most_one("supply pressure ≥ its minimum", vec![Term::constant(1.0).param(kl, 1.0).var(ps, -1.0)]);
            g.at_most_one("supply pressure ≤ pump rating", vec![Term::constant(1.0).var(ps, 1.0).param(kh, -1.0)]);
        }
    }
    if let Some(r) = inp.actuator_rating_pa {
        let k = g.add_param("actuator pressure rating", r);
        g.at_most_one("load pressure ≤ actuator rating", vec![Term::constant(1.0).var(pl, 1.0).param(k, -1.0)]);
    }
    if let Some((lo, hi)) = inp.capacity_range {
        let kl = g.add_param(&format!("smallest catalogue {cap_name}"), lo);
        let kh = g.add_param(&format!("largest catalogue {cap_name}"), hi);
        g.at_most_one(
            &format!("{cap_name} ≥ catalogue minimum"),
            vec![Term::constant(1.0).param(kl, 1.0).var(cap, -1.0)],
        );
        g.at_most_one(
            &format!("{cap_name} ≤ catalogue maximum"),
            vec![Term::constant(1.0).var(cap, 1.0).param(kh, -1.0)],
        );
    }
    if let Some(c) = inp.fixed_capacity {
        let k = g.add_param(&format!("catalogue {cap_name}"), c);
        g.equals_one(&format!("{cap_name} fixed"), Term::constant(1.0).var(cap, 1.0).param(k, -1.0));
    }
    if let Some(qm) = inp.max_pump_flow_m3_s {
        let k = g.add_param("largest pump flow", qm);
        g.at_most_one("flow ≤ largest pump", vec![Term::constant(1.0).var(q, 1.0).param(k, -1.0)]);
    }
    g.objective = Some(Term::constant(1.0).var(p, 1.0));
    Built { problem: g, cap, pl, ps, q, p }
}

/// Solves the convex sizing. Where several designs need the same least power (p_s and p_L
/// free together under the authority constraint), a second solve picks the one with the least
/// flow (the highest pressure: the smallest actuator, valve and lines); prices and
/// sensitivities are those of the power.
pub fn solve(inp: &ConvexInput) -> Result<ConvexResult, ConvexError> {
    let b = build(inp);
    match b.problem.solve() {
        Ok(s) => {
            let mut out = result(inp, &b, &s);
            let mut tie = b.problem.clone();
            let k = tie.add_param("least power", s.objective * (1.0 + 1e-7));
            tie.at_most_one("power at its least", vec![Term::constant(1.0).var(b.p, 1.0).param(k, -1.0)]);
            tie.objective = Some(Term::constant(1.0).var(b.q, 1.0));
            if let Ok(t) = tie.solve() {
                let x = result(inp, &b, &t);
                out.capacity = x.capacity;
                out.load_pressure_pa = x.load_pressure_pa;
                out.supply_pressure_pa = x.supply_pressure_pa;
                out.flow_m3_s = x.flow_m3_s;
                out.valve_area_m2 = x.valve_area_m2;
            }
            Ok(out)
        }
        Err(Failure::Infeasible) => Err(diagnose(&b.problem)),
        Err(Failure::Unbounded) => Err(ConvexError::Solver("unbounded: a requirement is missing".into())),
        Err(Failure::Numerical(m)) => Err(ConvexError::Solver(m)),
    }
}

fn result(inp: &ConvexInput, b: &Built, s: &Solution) -> ConvexResult {
    let g = &b.problem;
    let (ps, pl, q) = (s.x[b.ps], s.x[b.pl], s.x[b.q]);
    let dp = 0.5 * (ps - inp.tank_pressure_pa - pl);
    let active =
        g.constraints.iter().zip(&s.price).filter(|(_, z)| z.abs() > 1e-5).map(|(c, z)| (c.name.clone(), *z)).collect();
    ConvexResult {
        capacity: s.x[b.cap],
        load_pressure_pa: pl,
        supply_pressure_pa: ps,
        flow_m3_s: q,
        power_w: s.x[b.p],
        valve_area_m2: crate::hydraulics::valve::flow_area_for_m2(
            q,
            dp.max(0.0),
            inp.discharge_coefficient,
            inp.oil_density_kg_m3,
        ),
        active,
        sensitivities: g.param_names.iter().cloned().zip(s.sensitivity.iter().copied()).collect(),
        iterations: s.iterations,
    }
}

/// Names the conflicting requirements from the elastic problem.
fn diagnose(g: &Problem) -> ConvexError {
    match g.elastic() {
        Ok(el) => {
            let conflicting = g
                .constraints
                .iter()
                .zip(&el)
                .filter(|(_, (f, price))| *price > 1e-5 || *f > 1.0 + 1e-6)
                .map(|(c, _)| c.name.clone())
                .collect();
            let relax = g
                .constraints
                .iter()
                .zip(&el)
                .filter(|(_, (f, _))| *f > 1.0 + 1e-6)
                .map(|(c, (f, _))| (c.name.clone(), *f))
                .collect();
            ConvexError::Infeasible { conflicting, relax }
        }
        Err(e) => ConvexError::Solver(format!("infeasible, and the elastic problem failed: {e:?}")),
    }
}
