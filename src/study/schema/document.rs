//! A whole study file as parsed (every table optional until resolved), and the list of every
//! table the reference documents.

use super::control::*;
use super::kinds::*;
use super::operability::*;
use super::operation::*;
use super::optimise::*;
use super::power::*;
use super::sizing::*;
use super::tables::*;
use super::uncertainty::*;
use super::vessel::*;
use crate::study::params::TableDoc;
use serde::{Deserialize, Serialize};

/// A design entry with its sub-tables.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDesign {
    pub name: Option<String>,
    pub kind: Option<DesignKind>,
    /// Name of a design whose keys this one starts from (resolved before parsing).
    #[serde(default, skip_serializing)]
    pub based_on: Option<String>,
    pub supply: Option<RawSupply>,
    pub fluid: Option<RawFluid>,
    pub valve: Option<RawValve>,
    pub cylinder: Option<RawCylinder>,
    pub motor: Option<RawMotor>,
    pub drum: Option<RawDrum>,
    pub accumulator: Option<RawAccumulator>,
    pub controller: Option<RawController>,
    pub controller_model: Option<RawControllerModel>,
    pub heave_predictor: Option<RawHeavePredictor>,
    pub pump: Option<RawPump>,
    pub hpu_accumulator: Option<RawHpuAccumulator>,
    pub makeup: Option<RawMakeUp>,
    pub sizing: Option<RawSizing>,
}

/// A load-case entry.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCase {
    pub name: Option<String>,
    pub depth_m: Option<f64>,
    pub motor_displacement_l_per_rad: Option<f64>,
    #[serde(default, skip_serializing)]
    pub based_on: Option<String>,
    pub load: Option<RawLoad>,
    /// Overrides the study's `[cable]`.
    pub cable: Option<RawCable>,
    /// Lowering or hoisting during the run.
    pub operation: Option<RawOperation>,
}

/// A rig entry.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRig {
    pub name: Option<String>,
    pub kind: Option<RigKind>,
    pub duration_s: Option<f64>,
    pub initial_pressure_bar: Option<Vec<f64>>,
    #[serde(default, skip_serializing)]
    pub based_on: Option<String>,
    pub supply: Option<RawSupply>,
    pub fluid: Option<RawFluid>,
    pub valve: Option<RawValve>,
    pub cylinder: Option<RawCylinder>,
    pub motor: Option<RawMotor>,
    pub load: Option<RawRigLoad>,
    pub control: Option<RawRigControl>,
}

/// A whole study file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    pub study: Option<RawStudyMeta>,
    pub simulation: Option<RawSimulation>,
    pub sea: Option<RawSea>,
    pub vessel: Option<RawVessel>,
    pub crane: Option<RawCrane>,
    pub scatter: Option<RawScatter>,
    pub sensors: Option<RawSensors>,
    pub uncertainty: Option<RawUncertainty>,
    pub cable: Option<RawCable>,
    pub sizing: Option<RawRequirements>,
    pub optimise: Option<RawOptimise>,
    pub tune: Option<RawTune>,
    #[serde(default)]
    pub variable: Vec<RawVariable>,
    #[serde(default)]
    pub reference: Vec<RawReference>,
    pub bode: Option<RawBode>,
    #[serde(default)]
    pub sweep: Vec<RawSweep>,
    pub operability: Option<RawOperability>,
    #[serde(default)]
    pub design: Vec<RawDesign>,
    #[serde(default)]
    pub case: Vec<RawCase>,
    #[serde(default)]
    pub rig: Vec<RawRig>,
}

/// Every table, in the order of the reference.
pub fn all_tables() -> Vec<TableDoc> {
    vec![
        StudyMeta::DOC,
        Simulation::DOC,
        Sea::DOC,
        VesselSpec::DOC,
        Scatter::DOC,
        SensorSpec::DOC,
        UncertaintySpec::DOC,
        CraneSpec::DOC,
        CableSpec::DOC,
        CaseSpec::DOC,
        LoadSpec::DOC,
        OperationSpec::DOC,
        DesignHead::DOC,
        SupplySpec::DOC,
        MakeUpSpec::DOC,
        PumpSpec::DOC,
        HpuAccumulatorSpec::DOC,
        FluidSpec::DOC,
        ValveSpec::DOC,
        CylinderSpec::DOC,
        MotorSpec::DOC,
        DrumSpec::DOC,
        AccumulatorSpec::DOC,
        ControllerSpec::DOC,
        ControllerModelSpec::DOC,
        HeavePredictorSpec::DOC,
        SizingSpec::DOC,
        Requirements::DOC,
        OptimiseSpec::DOC,
        TuneSpec::DOC,
        VariableSpec::DOC,
        ReferenceSpec::DOC,
        BodeSpec::DOC,
        SweepSpec::DOC,
        OperabilitySpec::DOC,
        CriterionSpec::DOC,
        RigHead::DOC,
        RigLoadSpec::DOC,
        RigControlSpec::DOC,
    ]
}
