//! Geometric programs, solved in log space with clarabel's exponential cones.
//!
//! A problem has positive variables, named parameters and named constraints: posynomials ≤ 1
//! or monomials = 1. With y = log x a monomial c·Πx^a is exp(a·y + log c), so a monomial
//! constraint is linear in y and a posynomial Σ exp(a_k·y + b_k) ≤ 1 becomes
//! exp(a_k·y + b_k) ≤ t_k (an exponential cone each) with Σ t_k ≤ 1 (Boyd, Kim, Vandenberghe &
//! Hassibi, "A tutorial on geometric programming", Optim. Eng. 8, 2007, §2.5). The objective is
//! a monomial, minimised as its logarithm.
//!
//! The duals give, without re-solving, d log(objective)/d log(parameter) for every parameter
//! and the relative price of relaxing every constraint (ibid. §5.1).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    SupportedConeT::{ExponentialConeT, NonnegativeConeT, ZeroConeT},
};

/// One term c·Π params^e·Π vars^a of a posynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Constant factor (> 0).
    pub coefficient: f64,
    /// (parameter index, exponent).
    pub params: Vec<(usize, f64)>,
    /// (variable index, exponent).
    pub vars: Vec<(usize, f64)>,
}

impl Term {
    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        Term { coefficient: c, params: Vec::new(), vars: Vec::new() }
    }
    /// Multiplies by variable `v` to the power `e`.
    pub fn var(mut self, v: usize, e: f64) -> Self {
        self.vars.push((v, e));
        self
    }
    /// Multiplies by parameter `p` to the power `e`.
    pub fn param(mut self, p: usize, e: f64) -> Self {
        self.params.push((p, e));
        self
    }
}

/// Kind of constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Posynomial ≤ 1.
    AtMostOne,
    /// Monomial = 1.
    EqualsOne,
}

/// A named constraint.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    pub name: String,
    pub terms: Vec<Term>,
    pub sense: Sense,
}

/// A geometric program: minimise a monomial objective.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Problem {
    pub var_names: Vec<String>,
    pub param_names: Vec<String>,
    pub param_values: Vec<f64>,
    pub constraints: Vec<Constraint>,
    /// Monomial objective.
    pub objective: Option<Term>,
}

/// A solved program.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Variable values.
    pub x: Vec<f64>,
    /// Objective value.
    pub objective: f64,
    /// Per constraint: d log(objective)/d log(relaxation u) of "≤ u", ≥ 0 (0 when inactive).
    pub price: Vec<f64>,
    /// Per parameter: d log(objective)/d log(parameter).
    pub sensitivity: Vec<f64>,
    pub iterations: u32,
}

/// Why a program has no solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// No point meets every constraint.
    Infeasible,
    /// The objective can go to zero (a requirement is missing).
    Unbounded,
    /// The solver stopped without an answer.
    Numerical(String),
}

impl Problem {
    /// Adds a variable, returns its index.
    pub fn add_var(&mut self, name: &str) -> usize {
        self.var_names.push(name.to_string());
        self.var_names.len() - 1
    }
    /// Adds a parameter with its value (> 0), returns its index.
    pub fn add_param(&mut self, name: &str, value: f64) -> usize {
        self.param_names.push(name.to_string());
        self.param_values.push(value);
        self.param_names.len() - 1
    }
    /// Adds Σ terms ≤ 1.
    pub fn at_most_one(&mut self, name: &str, terms: Vec<Term>) {
        self.constraints.push(Constraint { name: name.to_string(), terms, sense: Sense::AtMostOne });
    }
    /// Adds term = 1.
    pub fn equals_one(&mut self, name: &str, term: Term) {
        self.constraints.push(Constraint { name: name.to_string(), terms: vec![term], sense: Sense::EqualsOne });
    }

    /// log of a term's constant part, and the variable exponents as a dense row.
    fn log_term(&self, t: &Term, n: usize) -> (f64, Vec<f64>) {
        let mut b = t.coefficient.ln();
        for &(p, e) in &t.params {
            b += e * self.param_values[p].ln();
        }
        let mut a = vec![0.0; n];
        for &(v, e) in &t.vars {
            a[v] += e;
        }
        (b, a)
    }

    /// Solves the program.
    pub fn solve(&self) -> Result<Solution, Failure> {
        self.solve_inner(false).map(|(s, _)| s)
    }

    /// Solves with every inequality relaxed to ≤ exp(σ_i), σ_i ≥ 0, minimising Σσ_i. Returns
    /// per constraint the factor exp(σ_i) by which it had to be relaxed and its price in the
    /// relaxed problem; the constraints with a price are the ones in conflict.
    pub fn elastic(&self) -> Result<Vec<(f64, f64)>, Failure> {
        self.solve_inner(true).map(|(s, sig)| sig.into_iter().zip(s.price).collect())
    }

    fn solve_inner(&self, elastic: bool) -> Result<(Solution, Vec<f64>), Failure> {
        let nv = self.var_names.len();
        let nt: usize = self.constraints.iter().filter(|c| c.terms.len() > 1).map(|c| c.terms.len()).sum();
        let ns = if elastic { self.constraints.len() } else { 0 };
        let n = nv + nt + ns;
        let np = self.param_values.len();
        // rows: s = b − A x ∈ K; db/dlog(param) kept in `bp`
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut b: Vec<f64> = Vec::new();
        let mut bp: Vec<Vec<f64>> = Vec::new();
        let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
        // row of each constraint's price
        let mut price_row = vec![0usize; self.constraints.len()];
        let mut exp_rows = Vec::new();
        let mut next_t = nv;
        let param_row = |t: &Term, sign: f64| {
            let mut r = vec![0.0; np];
            for &(p, e) in &t.params {
                r[p] += sign * e;
            }
            r
        };
        // equalities first (zero cone), then inequalities (nonnegative), then exponential cones
        for (ci, c) in self.constraints.iter().enumerate() {
            if c.sense != Sense::EqualsOne {
                continue;
            }
            let (bt, a) = self.log_term(&c.terms[0], nv);
            let mut row = a;
            row.resize(n, 0.0);
            // a·y + b = 0 → s = −b − a·y
            rows.push(row);
            b.push(-bt);
            bp.push(param_row(&c.terms[0], -1.0));
            price_row[ci] = rows.len() - 1;
            cones.push(ZeroConeT(1));
        }
        for (ci, c) in self.constraints.iter().enumerate() {
            if c.sense != Sense::AtMostOne {
                continue;
            }
            let mut row = vec![0.0; n];
            let sigma = if elastic { Some(nv + nt + ci) } else { None };
            if c.terms.len() == 1 {
                // a·y + b − σ ≤ 0 → s = −b − (a·y − σ) ≥ 0
                let (bt, a) = self.log_term(&c.terms[0], nv);
                row[..nv].copy_from_slice(&a);
                if let Some(s) = sigma {
                    row[s] = -1.0;
                }
                b.push(-bt);
                bp.push(param_row(&c.terms[0], -1.0));
            } else {
                // Σ t_k ≤ exp(σ): linearised as Σ t_k ≤ 1 + σ (exact at σ = 0, where prices are read)
                for (k, t) in c.terms.iter().enumerate() {
                    row[next_t + k] = 1.0;
                    exp_rows.push((next_t + k, t));
                }
                if let Some(s) = sigma {
                    row[s] = -1.0;
                }
                next_t += c.terms.len();
                b.push(1.0);
                bp.push(vec![0.0; np]);
            }
            rows.push(row);
            price_row[ci] = rows.len() - 1;
            cones.push(NonnegativeConeT(1));
        }
        if elastic {
            for s in 0..ns {
                let mut row = vec![0.0; n];
                row[nv + nt + s] = -1.0;
                rows.push(row);
                b.push(0.0);
                bp.push(vec![0.0; np]);
                cones.push(NonnegativeConeT(1));
            }
        }
        for (tk, t) in exp_rows {
            // (x, y, z) = (a·y + b, 1, t_k) with y·exp(x/y) ≤ z
            let (bt, a) = self.log_term(t, nv);
            let mut r1 = vec![0.0; n];
            for (j, v) in a.iter().enumerate() {
                r1[j] = -v;
            }
            rows.push(r1);
            b.push(bt);
            bp.push(param_row(t, 1.0));
            rows.push(vec![0.0; n]);
            b.push(1.0);
            bp.push(vec![0.0; np]);
            let mut r3 = vec![0.0; n];
            r3[tk] = -1.0;
            rows.push(r3);
            b.push(0.0);
            bp.push(vec![0.0; np]);
            cones.push(ExponentialConeT());
        }
        let mut q = vec![0.0; n];
        let mut obj_const = 0.0;
        let mut obj_param = vec![0.0; np];
        if elastic {
            for s in 0..ns {
                q[nv + nt + s] = 1.0;
            }
        } else {
            let o = self.objective.as_ref().ok_or_else(|| Failure::Numerical("no objective".into()))?;
            let (bo, a) = self.log_term(o, nv);
            q[..nv].copy_from_slice(&a);
            obj_const = bo;
            obj_param = param_row(o, 1.0);
        }
        let a_mat = CscMatrix::from(&rows);
        let p_mat = CscMatrix::zeros((n, n));
        let settings = DefaultSettings { verbose: false, max_iter: 200, ..DefaultSettings::default() };
        let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &b, &cones, settings)
            .map_err(|e| Failure::Numerical(format!("{e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => return Err(Failure::Infeasible),
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => return Err(Failure::Unbounded),
            s => return Err(Failure::Numerical(format!("{s:?}"))),
        }
        let x: Vec<f64> = sol.x[..nv].iter().map(|y| y.exp()).collect();
        let price = price_row.iter().map(|&r| sol.z[r]).collect();
        // p* = q·x + c with dp*/db = −z
        let sensitivity =
            (0..np).map(|j| obj_param[j] - (0..b.len()).map(|r| sol.z[r] * bp[r][j]).sum::<f64>()).collect();
        // relaxation factors: exp(σ) for a monomial row, 1 + σ for a posynomial one
        let sig = if elastic {
            let sig = sol.x[nv + nt..].iter().map(|s| s.max(0.0));
            sig.zip(&self.constraints).map(|(s, c)| if c.terms.len() > 1 { 1.0 + s } else { s.exp() }).collect()
        } else {
            vec![]
        };
        Ok((
            Solution { x, objective: (sol.obj_val + obj_const).exp(), price, sensitivity, iterations: sol.iterations },
            sig,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The box of Boyd et al. §2.1 reduced: maximise h·w·d (minimise its inverse) with wall
    /// area 2(hw + hd) ≤ A_wall and floor w·d ≤ A_flr, aspect ratios free. Optimum by hand:
    /// the floor constraint binds, hw + hd ≤ A_wall/2 with w = d gives h = A_wall/(4w).
    #[test]
    fn box_volume_matches_hand_solution_and_duals_match_finite_differences() {
        let build = |a_wall: f64, a_flr: f64| {
            let mut p = Problem::default();
            let (h, w, d) = (p.add_var("h"), p.add_var("w"), p.add_var("d"));
            let pw = p.add_param("A_wall", a_wall);
            let pf = p.add_param("A_flr", a_flr);
            p.at_most_one(
                "wall",
                vec![
                    Term::constant(2.0).var(h, 1.0).var(w, 1.0).param(pw, -1.0),
                    Term::constant(2.0).var(h, 1.0).var(d, 1.0).param(pw, -1.0),
                ],
            );
            p.at_most_one("floor", vec![Term::constant(1.0).var(w, 1.0).var(d, 1.0).param(pf, -1.0)]);
            p.at_most_one("w <= d", vec![Term::constant(1.0).var(w, 1.0).var(d, -1.0)]);
            p.objective = Some(Term::constant(1.0).var(h, -1.0).var(w, -1.0).var(d, -1.0));
            p
        };
        let s = build(100.0, 10.0).solve().unwrap();
        // w = d = √10, h = 100/(4√10): volume = 25√10
        let vol = 1.0 / s.objective;
        assert!((vol - 25.0 * 10f64.sqrt()).abs() / vol < 1e-6, "{vol}");
        // w/d is flat to second order at the optimum: the shape is known to √(tolerance)
        assert!((s.x[1] - 10f64.sqrt()).abs() < 1e-3 && (s.x[2] - 10f64.sqrt()).abs() < 1e-3, "{:?}", s.x);
        // volume ∝ A_wall·A_flr^½ → d log(1/V)/d log A_wall = −1, A_flr: −½
        assert!((s.sensitivity[0] + 1.0).abs() < 1e-6, "{:?}", s.sensitivity);
        assert!((s.sensitivity[1] + 0.5).abs() < 1e-6, "{:?}", s.sensitivity);
        assert!(s.price[0] > 0.9 && s.price[1] > 0.4);
        let h = 1e-4;
        let s2 = build(100.0 * (1.0 + h), 10.0).solve().unwrap();
        let fd = (s2.objective.ln() - s.objective.ln()) / (1.0 + h).ln();
        assert!((fd - s.sensitivity[0]).abs() < 1e-4, "{fd}");
    }

    #[test]
    fn equality_and_infeasibility_are_reported() {
        let mut p = Problem::default();
        let x = p.add_var("x");
        let c = p.add_param("c", 3.0);
        p.equals_one("x = c", Term::constant(1.0).var(x, 1.0).param(c, -1.0));
        p.objective = Some(Term::constant(1.0).var(x, 2.0));
        let s = p.solve().unwrap();
        assert!((s.x[0] - 3.0).abs() < 1e-7);
        assert!((s.sensitivity[0] - 2.0).abs() < 1e-6, "{:?}", s.sensitivity);
        p.at_most_one("x <= 2", vec![Term::constant(0.5).var(x, 1.0)]);
        assert_eq!(p.solve(), Err(Failure::Infeasible));
        let mut q = Problem::default();
        let x = q.add_var("x");
        let lo = q.add_param("lo", 4.0);
        q.at_most_one("x >= lo", vec![Term::constant(1.0).var(x, -1.0).param(lo, 1.0)]);
        q.at_most_one("x <= 2", vec![Term::constant(0.5).var(x, 1.0)]);
        q.at_most_one("x <= 10", vec![Term::constant(0.1).var(x, 1.0)]);
        q.objective = Some(Term::constant(1.0).var(x, 1.0));
        assert_eq!(q.solve(), Err(Failure::Infeasible));
        let el = q.elastic().unwrap();
        // x ≥ 4 and x ≤ 2 conflict by a factor 2 in total; x ≤ 10 plays no part
        let total: f64 = el[0].0 * el[1].0;
        assert!((total - 2.0).abs() < 1e-5, "{el:?}");
        assert!(el[0].1 > 0.5 && el[1].1 > 0.5 && el[2].1 < 1e-6, "{el:?}");
    }
}
