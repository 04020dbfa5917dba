//! Study-file tables of the `operability` task: `[operability]` (the site's scatter table, the
//! seeds and length of the runs per cell) and its `[[operability.criterion]]` list.

use crate::params;
use crate::study::params::Acts;
use crate::study::params::Check::*;
use serde::{Deserialize, Serialize};

/// Which period the scatter table's columns give.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PeriodColumn {
    /// Zero-up-crossing period T_z (converted to T_p for the spectrum, DNV-RP-C205 (3.5.5.3)).
    #[default]
    Tz,
    /// Spectral peak period T_p.
    Tp,
}

impl From<PeriodColumn> for crate::sea::scatter::PeriodKind {
    fn from(p: PeriodColumn) -> Self {
        match p {
            PeriodColumn::Tz => Self::Tz,
            PeriodColumn::Tp => Self::Tp,
        }
    }
}

/// Where in its H_s bin a cell is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HsAt {
    /// The bin's centre.
    #[default]
    Centre,
    /// The bin's upper edge (conservative: every hour of the cell is at or below it).
    Upper,
}

/// How a cell run at several wave headings passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeadingRule {
    /// At every heading: the vessel may meet the seas anywhere in the set (a heading sector the
    /// lift plan allows, or a vessel that cannot turn).
    #[default]
    Every,
    /// At one heading at least: the vessel turns to its best heading for each sea state.
    Best,
}

impl HeadingRule {
    /// The name in the study file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Every => "every",
            Self::Best => "best",
        }
    }
}

/// How an operability study judges its cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OperabilityMethod {
    /// Time-domain runs of the nonlinear model: `seeds` × `duration_s` per cell.
    #[default]
    TimeDomain,
    /// The closed loop linearised at rest and its spectral statistics in each cell's sea over
    /// the same `seeds` × `duration_s` (milliseconds per design and case).
    FrequencyDomain,
    /// The frequency domain for every cell, and the time domain for the cells it cannot
    /// decide: a criterion within `hybrid_band` of its limit, or the linearisation outside its
    /// validity.
    Hybrid,
}

impl OperabilityMethod {
    /// The name in the study file and the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::TimeDomain => "time-domain",
            Self::FrequencyDomain => "frequency-domain",
            Self::Hybrid => "hybrid",
        }
    }
}

/// What a criterion limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriterionKind {
    /// Significant amplitude of the load's heave error, 2σ (DNV-RP-H103 4.3: significant
    /// amplitude of a narrow-banded response), m; at most `limit`.
    LoadMotionSignificant,
    /// Largest |load heave error| over the run, m; at most `limit`.
    LoadMotionMax,
    /// Significant amplitude (2σ) of the load's heave error in the wave band: the output rows'
    /// `load_error_m` high-passed at `cutoff_hz` (second-order Butterworth run forwards and
    /// backwards, zero phase), so that a slow drift an operator corrects with the winch does not
    /// count, m; at most `limit`.
    LoadMotionWaveBand,
    /// Largest |crane-tip compensation error| over the run, m; at most `limit`.
    TipErrorMax,
    /// Slack cable (DNV-RP-H103 4.7.2): the least cable tension over the static tension (the
    /// submerged load and the lower cable half), at least `limit` (the RP's 0.1).
    Slack,
    /// Snap load: the largest cable tension over the static tension (dynamic amplification
    /// factor), at most `limit`.
    Snap,
    /// Highest chamber pressure (absolute), bar; at most `limit`.
    PeakPressure,
    /// Peak pump shaft power, kW; at most `limit`.
    ShaftPower,
    /// Lowest supply pressure of a pumped power unit (absolute), bar; at least `limit`.
    SupplyPressure,
    /// Any number of `summary.json` at the key path `metric`, bounded by `bound`.
    Summary,
}

/// Which side of the limit passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Bound {
    /// The figure must stay at or below the limit.
    Max,
    /// The figure must stay at or above the limit.
    Min,
}

params! {
    /// Operability over a site's scatter diagram (DNV-ST-N001 marine operations): every design
    /// on every case runs each occupied Hs × period cell for `seeds` × `duration_s`; a cell
    /// passes when every criterion holds on every seed, and the operability is the
    /// occurrence-weighted fraction of passing cells. The table comes from an hourly record
    /// (`record`) or is given inline (`occurrences`).
    pub struct OperabilitySpec / RawOperability ("operability") {
        /// Hourly sea-state record (CSV with `hs_m` and `tz_s` or `tp_s`, optionally
        /// `time_utc` in ISO 8601 for the weather windows), relative to the study file.
        record: Option<String> ["path"] = None;
        /// Inline scatter table instead of a record: occurrences (hours, or any weights) per
        /// H_s bin (rows) and period bin (columns).
        occurrences: Option<Vec<Vec<f64>>> ["h"] = None, acts Acts::Unset("record");
        /// Period of an inline table's columns, `tz` or `tp` (a record says by its column).
        period: PeriodColumn ["-"] = PeriodColumn::Tz, acts Acts::Set("occurrences");
        /// Edges of the H_s bins (at least two, increasing).
        hs_edges_m: Vec<f64> ["m"], check NonNegative;
        /// Edges of the period bins (at least two, increasing).
        period_edges_s: Vec<f64> ["s"], check Positive;
        /// Where in its H_s bin a cell runs: `centre` or `upper` (the period is the bin's
        /// centre).
        hs_at: HsAt ["-"] = HsAt::Centre;
        /// Random-phase seeds per cell: the same ones for every design and cell.
        seeds: Vec<u64> ["-"] = vec![1u64, 2u64, 3u64];
        /// Simulated time per run.
        duration_s: f64 ["s"] = 1200.0, check AboveUpTo(0.0, 1e6);
        /// Designs to assess (default: all).
        designs: Option<Vec<String>> ["-"] = None;
        /// Load cases to assess (default: all).
        cases: Option<Vec<String>> ["-"] = None;
        /// Wave headings every cell runs at, on a `[vessel]` with RAOs (180 head seas, 90 beam
        /// seas), instead of `vessel.wave_heading_deg` alone; `heading_rule` says how they
        /// combine.
        wave_headings_deg: Option<Vec<f64>> ["deg"] = None, check Range(-360.0, 360.0);
        /// How a cell run at several headings passes: `every` (at each of them) or `best` (at
        /// one at least: the vessel turns to its best heading for each sea state).
        heading_rule: HeadingRule ["-"] = HeadingRule::Every, acts Acts::Set("wave_headings_deg");
        /// Least lengths of the workable weather windows counted in the hourly record (needs
        /// its `time_utc` column).
        window_hours: Vec<f64> ["h"] = vec![6.0, 12.0, 24.0], check AboveUpTo(0.0, 87600.0), acts Acts::Set("record");
        /// How the cells are judged: `time-domain` (runs of the nonlinear model), `frequency-domain`
        /// (the closed loop linearised, spectral statistics per cell: docs/operability.md,
        /// "Frequency domain") or `hybrid` (the frequency domain, and the time domain for the
        /// cells it cannot decide).
        method: OperabilityMethod ["-"] = OperabilityMethod::TimeDomain;
        /// `hybrid`: the time domain judges a cell whose spectral utilisation of any criterion
        /// lies within this band round 1 (1 − band … 1 + band), for every criterion; unset: each
        /// criterion's own (its `hybrid_band`, or its kind's, from the frequency domain's error
        /// against the time domain at site A: [`CriterionKind::hybrid_band`]).
        hybrid_band: Option<f64> ["-"] = None, check Range(0.0, 10.0), acts Acts::Is("method", &["hybrid"]);
        /// `time-domain`: also screen every cell in the frequency domain and compare the two in the
        /// report and `operability_spectral.csv` (a `hybrid` study compares the cells it runs).
        compare_spectral: bool ["-"] = false, acts Acts::Is("method", &["time-domain"]);
        /// Time simulated at the start of each time-domain run and not counted in its figures:
        /// the plant starts at rest in a sea already under way, and the transient of taking up
        /// its motion is not the sea state's (a motor's chamber pressure can peak 100 bar above
        /// its steady extremes in the first seconds). 0 counts every step, as before.
        start_up_s: f64 ["s"] = 0.0, check Range(0.0, 1e4), acts Acts::Is("method", &["time-domain", "hybrid"]);
        /// Open the report with the answer for the site: which kind of design (translational or
        /// rotational), by how much, why, and what would change it (needs designs of both kinds;
        /// the `simulate` task's runs give the energy, power, pressure and make-up flow).
        answer: bool ["-"] = false;
        /// The criteria (`[[operability.criterion]]`), at least one.
        criterion: Vec<RawCriterion> ["table"] = vec![];
    }
}

params! {
    /// One operability criterion: the figure a run must keep within `limit` (see `kind`).
    pub struct CriterionSpec / RawCriterion ("operability.criterion") {
        /// `load-motion-significant`, `load-motion-max`, `load-motion-wave-band`,
        /// `tip-error-max`, `slack`, `snap`, `peak-pressure`, `shaft-power`, `supply-pressure`
        /// or `summary`.
        kind: CriterionKind ["-"];
        /// The limit, in the kind's unit (m, the tension ratio, bar, kW, or the metric's).
        limit: f64 ["kind's unit"], check Positive;
        /// Key path of `summary.json` (`kind = "summary"`), e.g. `end_stop.hits`.
        metric: Option<String> ["-"] = None, acts Acts::Is("kind", &["summary"]);
        /// `max` or `min` for `kind = "summary"`.
        bound: Option<Bound> ["-"] = None, acts Acts::Is("kind", &["summary"]);
        /// Corner frequency of the high-pass for `kind = "load-motion-wave-band"` (below the
        /// wave band: 0.02 Hz keeps periods under 50 s).
        cutoff_hz: Option<f64> ["Hz"] = None, check Positive, acts Acts::Is("kind", &["load-motion-wave-band"]);
        /// `hybrid`: the band of spectral utilisation round 1 in which the time domain judges
        /// the cell (unset: `operability.hybrid_band`, else the kind's).
        hybrid_band: Option<f64> ["-"] = None, check Range(0.0, 10.0), acts Acts::Is("/operability.method", &["hybrid"]);
        /// Label in the outputs (default: the kind).
        name: Option<String> ["-"] = None;
    }
}

/// The `summary` metrics the frequency domain gives ([`CriterionSpec::spectral_unsupported`]).
pub const SPECTRAL_SUMMARY_METRICS: [&str; 12] = [
    "min_pressure_bar",
    "peak_pressure_bar",
    "load_error_m.rms",
    "load_error_m.max",
    "load_error_m.min",
    "tip_error_m.rms",
    "tip_error_m.max",
    "tip_error_m.min",
    "cable_tension_kn.max",
    "cable_tension_kn.min",
    "peak_flow_lpm",
    "pump_energy_kwh",
];

impl CriterionKind {
    /// The band of spectral utilisation round 1 within which a `hybrid` study runs a cell in the
    /// time domain, from the frequency domain's utilisation against the time domain's at site A
    /// (docs/operability.md, "Frequency domain"): 2σ figures within 10 % (the spectral figure
    /// 0.90 … 1.02 of the runs' on the cells of valid linearisation near a limit), largest
    /// excursions within 35 % (the most probable largest against the worst of three seeds, and
    /// the drift of a stroke towards its end), pressures within 10 % (the level bounds, 0.94 …
    /// 1.02), the tension's extremes within 50 % (slack and snap are the non-Gaussian events a
    /// linear model does not see) and any summary metric within 25 %.
    pub fn hybrid_band(self) -> f64 {
        match self {
            Self::LoadMotionSignificant | Self::LoadMotionWaveBand => 0.15,
            Self::LoadMotionMax | Self::TipErrorMax => 0.35,
            Self::Slack | Self::Snap => 0.5,
            Self::PeakPressure => 0.1,
            Self::ShaftPower => 0.2,
            Self::SupplyPressure | Self::Summary => 0.25,
        }
    }
}

impl CriterionSpec {
    /// Why the frequency domain has no figure for this criterion (`None`: it has one).
    pub fn spectral_unsupported(&self) -> Option<String> {
        match self.kind {
            CriterionKind::SupplyPressure => Some("a pumped supply's pressure is not linearised".into()),
            CriterionKind::Summary => {
                let m = self.metric.as_deref().unwrap_or_default();
                (!SPECTRAL_SUMMARY_METRICS.contains(&m)).then(|| {
                    format!(
                        "the frequency domain gives the summary metrics {} only",
                        SPECTRAL_SUMMARY_METRICS.map(|m| format!("`{m}`")).join(", ")
                    )
                })
            }
            _ => None,
        }
    }

    /// The label of the outputs.
    pub fn label(&self) -> String {
        self.name.clone().unwrap_or_else(|| match self.kind {
            CriterionKind::Summary => self.metric.clone().unwrap_or_default(),
            k => serde_json::to_value(k).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default(),
        })
    }

    /// Which side of the limit passes.
    pub fn bound(&self) -> Bound {
        match self.kind {
            CriterionKind::Slack | CriterionKind::SupplyPressure => Bound::Min,
            CriterionKind::Summary => self.bound.unwrap_or(Bound::Max),
            _ => Bound::Max,
        }
    }
}
