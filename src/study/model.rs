//! The resolved study: checked values in study units, and the merged document they came from.
//!
//! Everything downstream (simulation, sizing, the optimiser, the report, the sized and best
//! studies) reads a [`Study`], never the file again: a study edited in memory
//! (`Study::edited`, in [`super::load`]) is what every task uses.

use super::schema::*;
use crate::sea::scatter::ScatterTable;
use std::path::{Path, PathBuf};

/// A resolved design.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub head: DesignHead,
    pub supply: SupplySpec,
    pub fluid: FluidSpec,
    pub valve: ValveSpec,
    pub cylinder: Option<CylinderSpec>,
    pub motor: Option<MotorSpec>,
    pub drum: Option<DrumSpec>,
    pub accumulator: Option<AccumulatorSpec>,
    pub controller: ControllerSpec,
    /// What the controller believes about the plant.
    pub controller_model: ControllerModelSpec,
    /// The feedforward's heave prediction.
    pub heave_predictor: Option<HeavePredictorSpec>,
    /// The pumps of a power unit (`supply.kind` other than `ideal`).
    pub pump: Option<PumpSpec>,
    /// The accumulator bank on the power unit's pressure line.
    pub hpu_accumulator: Option<HpuAccumulatorSpec>,
    /// Anti-cavitation make-up check valves from a boost line.
    pub makeup: Option<MakeUpSpec>,
    /// How the design is sized (`heavecomp size`).
    pub sizing: Option<SizingSpec>,
}

/// A resolved load case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub spec: CaseSpec,
    pub load: LoadSpec,
    pub cable: CableSpec,
    /// Sea-water density of the study's `[sea]` (buoyancy, added mass and drag), kg/m³.
    pub water_density_kg_m3: f64,
    /// Lowering or hoisting during the run (`[case.operation]`).
    pub operation: Option<CaseOperation>,
}

/// A case's operation with what the study around it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOperation {
    pub spec: OperationSpec,
    /// The crane tip above the mean water level at rest: the base height plus the tip's
    /// height in the base frame, m.
    pub tip_height_m: f64,
}

/// A resolved rig.
#[derive(Debug, Clone, PartialEq)]
pub struct RigDef {
    pub head: RigHead,
    pub supply: SupplySpec,
    pub fluid: FluidSpec,
    pub valve: ValveSpec,
    pub cylinder: Option<CylinderSpec>,
    pub motor: Option<MotorSpec>,
    pub load: RigLoadSpec,
    pub control: RigControlSpec,
}

/// A loaded, checked study.
#[derive(Debug, Clone)]
pub struct Study {
    /// Where the study came from: names it in messages and anchors relative paths.
    pub path: PathBuf,
    /// File stem, the default output folder name.
    pub stem: String,
    /// The study as a TOML document with `based_on` merged: what the values below were
    /// resolved from, and what the sized and best studies are written from.
    pub document: toml::Table,
    /// The study text as read (or as written from an edited document), for the report.
    pub source: String,
    /// Values outside their typical range and other judgements: the study runs, and the
    /// command line prints these first.
    pub warnings: Vec<super::params::KeyError>,
    pub meta: StudyMeta,
    pub simulation: Simulation,
    pub sea: Option<Sea>,
    /// Seas every design × case runs on (`simulate`); none: the one sea of `[sea]`.
    pub scatter: Option<Scatter>,
    pub crane: CraneSpec,
    /// The sensors every design's controller reads.
    pub sensors: SensorSpec,
    /// Tolerances of the as-built plant; runs then also go over its samples.
    pub uncertainty: Option<UncertaintySpec>,
    /// Design requirements from the sea for sizing.
    pub requirements: Requirements,
    /// The optimiser's settings and variables.
    pub optimise: Option<OptimiseSpec>,
    /// The `tune` task's settings (its variables are `variables`).
    pub tune: Option<TuneSpec>,
    pub variables: Vec<VariableSpec>,
    /// Each variable's catalogue (`[[variable]] catalogue`), in the order of `variables`.
    pub catalogues: Vec<Option<super::catalogue::Catalogue>>,
    /// Figures of the specification to compare against in the report.
    pub references: Vec<ReferenceSpec>,
    /// The frequency sweep of the `bode` task.
    pub bode: Option<BodeSpec>,
    /// The one-key sweeps of the `sweep` task.
    pub sweeps: Vec<SweepSpec>,
    /// The site and criteria of the `operability` task (its record read during checking).
    pub operability: Option<OperabilityDef>,
    pub designs: Vec<Design>,
    pub cases: Vec<Case>,
    pub rigs: Vec<RigDef>,
    /// The MRU record, read during checking when the sea is `mru-file`.
    pub mru: Option<crate::vessel::MruRecord>,
    /// The vessel that responds to the sea (`[vessel]` other than `wave-following`); `None`:
    /// the vessel follows the waves.
    pub vessel: Option<VesselDef>,
}

/// A vessel that responds to the sea: its table and the RAOs it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct VesselDef {
    pub spec: VesselSpec,
    pub raos: crate::vessel::response::VesselRaos,
}

impl VesselDef {
    /// The crane base from the RAO reference point, m.
    pub fn crane_base_m(&self) -> [f64; 3] {
        let c = &self.spec.crane_base_m;
        [c[0], c[1], c[2]]
    }
}

impl Study {
    /// The design named `name`.
    pub fn design(&self, name: &str) -> Option<&Design> {
        self.designs.iter().find(|d| d.head.name == name)
    }

    /// The case named `name`.
    pub fn case(&self, name: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.spec.name == name)
    }

    /// The study file as it was given: its path relative to the working folder when it lies
    /// under it (`studies/x.toml` however it was named), else as given; `/` between folders.
    pub fn given_path(&self) -> String {
        let cwd = std::env::current_dir().ok();
        let p = match (self.path.is_absolute(), &cwd) {
            (true, Some(c)) => self.path.strip_prefix(c).map(|r| r.to_path_buf()).unwrap_or_else(|_| self.path.clone()),
            _ => self.path.clone(),
        };
        p.components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/")
            .replace("//", "/")
    }

    /// The study file's name (no folder), for headers.
    pub fn file_name(&self) -> String {
        self.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
    }

    /// The study on one sea of a scatter: its seed, H_s and T_p scaled.
    pub fn on_sea(&self, sc: &SeaScenario) -> Study {
        let mut s = self.clone();
        s.simulation.seed = sc.seed;
        if let Some(sea) = &mut s.sea {
            sea.hs_m = sea.hs_m.map(|h| h * sc.hs_factor);
            sea.tp_s = sea.tp_s.map(|t| t * sc.tp_factor);
        }
        if let (Some(h), Some(v)) = (sc.heading_deg, &mut s.vessel) {
            v.spec.wave_heading_deg = h;
        }
        s
    }

    /// The seas the study's runs go on: its scatter, or its one sea.
    pub fn seas(&self) -> Vec<Option<SeaScenario>> {
        match &self.scatter {
            Some(sc) => sc.scenarios().into_iter().map(Some).collect(),
            None => vec![None],
        }
    }

    /// The headings the study's vessel meets the seas at, deg: those of `[scatter]`, or of
    /// `[operability]`, or the vessel's own; none for a vessel that follows the waves.
    pub fn vessel_headings_deg(&self) -> Vec<f64> {
        let Some(v) = &self.vessel else { return Vec::new() };
        let operability = self.operability.as_ref().and_then(|o| o.spec.wave_headings_deg.clone());
        self.scatter
            .as_ref()
            .and_then(|s| s.wave_headings_deg.clone())
            .or(operability)
            .unwrap_or_else(|| vec![v.spec.wave_heading_deg])
    }

    /// The warnings as `key: message` lines, for the outputs.
    pub fn warning_lines(&self) -> Vec<String> {
        self.warnings.iter().map(|w| format!("{}: {}", w.key, w.message)).collect()
    }

    /// A path given in the study, relative to the study file.
    pub fn relative(&self, file: &str) -> PathBuf {
        self.path.parent().unwrap_or(Path::new(".")).join(file)
    }
}

/// The sea one occupied cell runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSea {
    /// (H_s bin, period bin).
    pub cell: (usize, usize),
    /// Hours (occurrences) of the cell.
    pub hours: u64,
    /// Significant wave height the cell runs at, m.
    pub hs_m: f64,
    /// The table's period at the cell's centre (T_z or T_p), s.
    pub period_s: f64,
    /// Peak period of the spectrum run, s.
    pub tp_s: f64,
}

/// The hourly record as the weather windows need it: the hour of each row since the epoch and
/// its cell (`None`: outside the table).
#[derive(Debug, Clone, PartialEq)]
pub struct Hourly {
    pub hours: Vec<i64>,
    pub cells: Vec<Option<(usize, usize)>>,
}

/// A checked `[operability]`.
#[derive(Debug, Clone, PartialEq)]
pub struct OperabilityDef {
    pub spec: OperabilitySpec,
    pub criteria: Vec<CriterionSpec>,
    pub table: ScatterTable,
    /// The occupied cells in row order, with their seas.
    pub cells: Vec<CellSea>,
    /// The record's hours, for the weather windows (a record with `time_utc`).
    pub hourly: Option<Hourly>,
    /// The FNV-1a digest of the record file's bytes (a record table).
    pub record_digest: Option<String>,
    /// The wave headings every cell runs at, deg (`operability.wave_headings_deg`); one `None`
    /// without them: the vessel's own heading, or none for a wave-following vessel.
    pub headings: Vec<Option<f64>>,
    /// Designs and cases assessed, in study order.
    pub designs: Vec<String>,
    pub cases: Vec<String>,
    /// T_z/T_p of the study's spectrum (1 for a T_p table).
    pub tz_over_tp: f64,
}

impl OperabilityDef {
    /// Whether every cell runs at the list of `wave_headings_deg` (the outputs then gain the
    /// heading columns).
    pub fn at_headings(&self) -> bool {
        self.spec.wave_headings_deg.is_some()
    }
}
