//! The report's section on lowering and hoisting: for every run with an operation, the slack
//! and snap figures of each phase it went through (DNV-RP-H103 §4.7.2).

use super::numbers::sig;
use crate::runs::Finished;
use std::fmt::Write;

/// "## Lowering and hoisting", or nothing when no run has an operation.
pub fn section(runs: &[Finished]) -> String {
    let with: Vec<&Finished> =
        runs.iter().filter(|f| f.result.summary.heave().is_some_and(|h| h.operation.is_some())).collect();
    if with.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "## Lowering and hoisting\n\nRuns whose case pays cable out or in (`[case.operation]`), by phase: in the air, in the splash zone (partly submerged against the local wave elevation), fully submerged with the winch moving, and fully submerged with it still. The tension fractions are the least and largest tension over the static submerged weight at that instant; the cable counts as slack when the least falls below the slack limit (DNV-RP-H103 §4.7.2: 0.1), and the largest is the snap-load factor. The slamming impulse is ∫½ρC_sA_p v_r² dt over the water entries.\n\n| design | case | phase | entered (s) | time in it (s) | tension min / max (kN) | min / max over static weight | slack | time below the limit (s) | slamming impulse (kN·s) / peak (kN) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for f in with {
        let Some(o) = f.result.summary.heave().and_then(|h| h.operation.as_ref()) else { continue };
        for p in &o.phases {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} / {} | {} / {} | {} | {} | {} / {} |",
                f.design,
                f.case.clone().unwrap_or_default(),
                p.phase.name(),
                sig(p.entered_s, 4),
                sig(p.duration_s, 4),
                sig(p.tension_kn.min, 4),
                sig(p.tension_kn.max, 4),
                sig(p.min_tension_fraction, 3),
                sig(p.max_tension_fraction, 3),
                if p.slack { "**yes**" } else { "no" },
                sig(p.below_slack_s, 3),
                sig(p.slamming_impulse_n_s * 1e-3, 3),
                sig(p.peak_slamming_kn, 3),
            );
        }
    }
    s.push('\n');
    s
}
