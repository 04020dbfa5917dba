//! Figures over the as-built samples of `[uncertainty]`: each figure's mean, P90 and worst over
//! the samples whose plant stayed stable, and the samples that diverged.

use crate::study::schema::Statistic;
use crate::system::RunSummary;
use serde::{Deserialize, Serialize};

/// One as-built sample's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleFigures {
    pub sample: usize,
    pub stable: bool,
    pub reason: Option<String>,
    pub load_error_rms_m: f64,
    pub load_error_peak_m: f64,
    pub tip_error_rms_m: f64,
    pub compensation_load_percent: f64,
    pub pump_energy_kwh: f64,
    pub peak_pressure_bar: f64,
    pub min_pressure_bar: f64,
}

impl SampleFigures {
    /// A sample that has no figures (zeros, left out of the statistics), and why.
    pub fn failed(sample: usize, reason: String) -> Self {
        let n = 0.0;
        SampleFigures {
            sample,
            stable: false,
            reason: Some(reason),
            load_error_rms_m: n,
            load_error_peak_m: n,
            tip_error_rms_m: n,
            compensation_load_percent: n,
            pump_energy_kwh: n,
            peak_pressure_bar: n,
            min_pressure_bar: n,
        }
    }

    /// From the summary of sample `sample`'s run (NaN figures when it diverged before any).
    pub fn of(sample: usize, s: &RunSummary) -> Self {
        let h = s.heave();
        let g = |f: fn(&crate::system::HeaveFigures) -> f64| h.map_or(f64::NAN, f);
        SampleFigures {
            sample,
            stable: s.stable,
            reason: s.reason.clone(),
            load_error_rms_m: g(|h| h.load_error_m.rms),
            load_error_peak_m: g(|h| h.load_error_peak_m()),
            tip_error_rms_m: g(|h| h.tip_error_m.rms),
            compensation_load_percent: g(|h| h.compensation.load_percent),
            pump_energy_kwh: s.pump_energy_kwh,
            peak_pressure_bar: g(|h| h.peak_pressure_bar),
            min_pressure_bar: g(|h| h.min_pressure_bar),
        }
    }
}

/// One figure over the stable samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stat {
    pub mean: f64,
    /// The value a tenth of the samples do worse than (linear interpolation between order
    /// statistics, Hyndman & Fan 1996 type 7).
    pub p90: f64,
    pub worst: f64,
}

impl Stat {
    /// Of `values`; `higher_is_worse` says which way is worse. NaN figures when empty.
    pub fn of(values: &[f64], higher_is_worse: bool) -> Self {
        if values.is_empty() {
            return Stat { mean: f64::NAN, p90: f64::NAN, worst: f64::NAN };
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        if !higher_is_worse {
            v.reverse();
        }
        let q = 0.9 * (v.len() - 1) as f64;
        let (i, frac) = (q.floor() as usize, q.fract());
        let p90 = if i + 1 < v.len() { v[i] + frac * (v[i + 1] - v[i]) } else { v[i] };
        Stat { mean: v.iter().sum::<f64>() / v.len() as f64, p90, worst: v[v.len() - 1] }
    }

    /// The chosen statistic.
    pub fn get(&self, s: Statistic) -> f64 {
        match s {
            Statistic::Mean => self.mean,
            Statistic::P90 => self.p90,
            Statistic::Worst => self.worst,
        }
    }
}

/// A run's figures over the as-built samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spread {
    pub samples: usize,
    /// Samples whose plant diverged (left out of the statistics; any makes the design fail a
    /// robust optimisation).
    pub diverged: usize,
    /// The statistic `compare` ranks on.
    pub statistic: Statistic,
    pub load_error_rms_m: Stat,
    pub load_error_peak_m: Stat,
    pub tip_error_rms_m: Stat,
    pub compensation_load_percent: Stat,
    pub pump_energy_kwh: Stat,
    pub peak_pressure_bar: Stat,
    pub min_pressure_bar: Stat,
    /// Every sample (written to `uncertainty.csv`).
    #[serde(skip)]
    pub per_sample: Vec<SampleFigures>,
}

impl Spread {
    /// Over the samples `per_sample`.
    pub fn of(per_sample: Vec<SampleFigures>, statistic: Statistic) -> Self {
        let ok: Vec<&SampleFigures> = per_sample.iter().filter(|s| s.stable).collect();
        let col = |f: fn(&SampleFigures) -> f64| ok.iter().map(|s| f(s)).collect::<Vec<f64>>();
        Spread {
            samples: per_sample.len(),
            diverged: per_sample.len() - ok.len(),
            statistic,
            load_error_rms_m: Stat::of(&col(|s| s.load_error_rms_m), true),
            load_error_peak_m: Stat::of(&col(|s| s.load_error_peak_m), true),
            tip_error_rms_m: Stat::of(&col(|s| s.tip_error_rms_m), true),
            compensation_load_percent: Stat::of(&col(|s| s.compensation_load_percent), false),
            pump_energy_kwh: Stat::of(&col(|s| s.pump_energy_kwh), true),
            peak_pressure_bar: Stat::of(&col(|s| s.peak_pressure_bar), true),
            min_pressure_bar: Stat::of(&col(|s| s.min_pressure_bar), false),
            per_sample,
        }
    }

    /// `uncertainty.csv`: one row per sample.
    pub fn csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        for s in &self.per_sample {
            w.serialize(s).expect("in-memory");
        }
        w.into_inner().expect("in-memory")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_take_the_worse_side() {
        let v: Vec<f64> = (1..=11).map(f64::from).collect(); // 1 … 11
        let hi = Stat::of(&v, true);
        assert_eq!((hi.mean, hi.p90, hi.worst), (6.0, 10.0, 11.0));
        let lo = Stat::of(&v, false);
        assert_eq!((lo.mean, lo.p90, lo.worst), (6.0, 2.0, 1.0));
        // interpolated: 4 values, q = 2.7
        let s = Stat::of(&[4.0, 1.0, 3.0, 2.0], true);
        assert!((s.p90 - 3.7).abs() < 1e-12);
        assert_eq!(s.get(Statistic::Worst), 4.0);
        assert!(Stat::of(&[], true).mean.is_nan());
    }
}
