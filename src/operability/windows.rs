//! Weather windows in an hourly record: how much of the time lies in workable spells of at
//! least a given length, and how long one waits for such a spell to begin (the two figures
//! DNV-ST-N001 asks of a weather-restricted operation besides its operability).

/// Weather windows of one criterion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Windows {
    /// Shortest workable spell that counts, h.
    pub min_duration_h: f64,
    /// Fraction of the recorded hours inside workable spells of at least that length.
    pub fraction_in_windows: f64,
    /// Number of such spells.
    pub count: usize,
    /// Mean over the recorded hours of the wait until such a spell begins (0 inside one with
    /// enough of it left), h; hours after the last one are left out.
    pub mean_wait_h: f64,
}

/// Weather windows of the hours `hour` (increasing; a missing hour breaks a spell) that pass
/// (`pass`), for spells of at least `min_duration_h`.
pub fn windows(hour: &[i64], pass: &[bool], min_duration_h: f64) -> Windows {
    let n = hour.len().min(pass.len());
    let need = min_duration_h.ceil().max(1.0) as i64;
    // the passing run from each hour on: its length in hours, counted backwards
    let mut run = vec![0i64; n + 1];
    for k in (0..n).rev() {
        let next_contiguous = k + 1 < n && hour[k + 1] == hour[k] + 1;
        run[k] = if pass[k] { 1 + if next_contiguous { run[k + 1] } else { 0 } } else { 0 };
    }
    // spells: maximal runs, counted at their first hour
    let (mut in_windows, mut count) = (0i64, 0usize);
    for k in 0..n {
        let starts = pass[k] && (k == 0 || !pass[k - 1] || hour[k - 1] + 1 != hour[k]);
        if starts && run[k] >= need {
            in_windows += run[k];
            count += 1;
        }
    }
    // the wait from each hour to the next hour from which `need` workable hours follow
    let (mut sum, mut m) = (0.0, 0usize);
    let mut next_start: Option<i64> = None;
    for k in (0..n).rev() {
        if run[k] >= need {
            next_start = Some(hour[k]);
        }
        if let Some(s) = next_start {
            sum += (s - hour[k]) as f64;
            m += 1;
        }
    }
    Windows {
        min_duration_h,
        fraction_in_windows: if n > 0 { in_windows as f64 / n as f64 } else { 0.0 },
        count,
        mean_wait_h: if m > 0 { sum / m as f64 } else { f64::INFINITY },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spells_gaps_and_waits_by_hand() {
        // hours 0–9 then a gap, 12–15; workable: 1,2,3 | 5,6 | 8,9 (broken by the gap) | 12,13,14
        let hour: Vec<i64> = (0..10).chain(12..16).collect();
        let pass = [false, true, true, true, false, true, true, false, true, true, true, true, true, false];
        let w = windows(&hour, &pass, 3.0);
        // spells of ≥ 3 h: 1–3 and 12–14 (8–9 is cut by the missing hours 10, 11)
        assert_eq!(w.count, 2);
        assert!((w.fraction_in_windows - 6.0 / 14.0).abs() < 1e-12);
        // waits: hour 0 → 1; 1 → 0; 2, 3 → (next start 12) 10, 9; 4 → 8; … 9 → 3; 12 → 0; 13–15 none
        let waits = [1.0, 0.0, 10.0, 9.0, 8.0, 7.0, 6.0, 5.0, 4.0, 3.0, 0.0];
        assert!((w.mean_wait_h - waits.iter().sum::<f64>() / waits.len() as f64).abs() < 1e-12);
        // 1 h spells: every workable hour counts
        let w1 = windows(&hour, &pass, 1.0);
        assert_eq!(w1.count, 4);
        assert!((w1.fraction_in_windows - 10.0 / 14.0).abs() < 1e-12);
    }
}
