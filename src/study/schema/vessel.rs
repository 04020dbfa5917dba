//! The study's vessel (`[vessel]`): how it moves in the sea. Absent, or `kind =
//! "wave-following"`, the vessel follows the waves (the report's section 1.5: the heave at the
//! crane base is the wave elevation; roll and pitch from `[sea]`).

use crate::params;
use crate::study::params::Acts;
use crate::study::params::Check::*;
use serde::{Deserialize, Serialize};

/// How the vessel responds to the sea.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum VesselKind {
    /// The heave is the wave elevation (the report's assumption).
    WaveFollowing,
    /// RAOs read from `file`.
    RaoTable,
    /// Closed-form RAOs of a hull from its main dimensions (Jensen, Mansour & Olsen 2004).
    Hull,
}

/// How an RAO file is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RaoFileFormat {
    /// heavecomp's CSV (docs/vessel.md).
    Csv,
    /// WAMIT's numbered motion output `.4` (rotations non-dimensional by `wamit_length_m`),
    /// written `wamit-4` as the docs spell it (`wamit4` is read too).
    #[serde(rename = "wamit-4", alias = "wamit4")]
    Wamit4,
}

params! {
    /// The vessel and how it moves in the sea (docs/vessel.md). Its RAOs are given at a
    /// reference point with x to the bow, y to port and z up; the crane base sits at
    /// `crane_base_m` from it. Every wave component of the sea's realisation moves the vessel by
    /// its RAO, so heave, roll and pitch are coherent with each other and with the waves.
    pub struct VesselSpec / RawVessel ("vessel") {
        /// `wave-following` (the report's: heave = wave), `rao-table` (`file`) or `hull` (main
        /// dimensions).
        kind: VesselKind ["-"];
        /// The direction the waves travel to, from the vessel's x axis towards y: 180 head
        /// seas, 90 waves travelling to port (beam seas from starboard), 0 following seas.
        wave_heading_deg: f64 ["deg"] = 180.0, check Range(-360.0, 360.0), acts Acts::Is("kind", &["rao-table", "hull"]);
        /// Short-crested seas: each wave component travels at its own direction, drawn about
        /// the heading from the cos-2s spreading of DNV-RP-C205 (3.5.8.4), D ∝ cos^{2s}(θ/2)
        /// (wind sea s ≈ 4–9, swell s ≥ 13); unset: long-crested, every component at the heading.
        spreading_s: Option<f64> ["-"] = None, check Range(1.0, 100.0), acts Acts::All(&[Acts::Is("kind", &["rao-table", "hull"]), Acts::Is("/sea.kind", &["jonswap", "pierson-moskowitz"])]);
        /// The crane base [x, y, z] from the RAO reference point in the vessel's axes.
        crane_base_m: Vec<f64> ["m"] = vec![0.0, 0.0, 0.0], check Range(-500.0, 500.0), acts Acts::Is("kind", &["rao-table", "hull"]);
        /// `rao-table`: the RAO file, relative to the study file.
        file: Option<String> ["path"] = None, acts Acts::Is("kind", &["rao-table"]);
        /// `rao-table`: `csv` (heavecomp's) or `wamit-4` (WAMIT's `.4`; `wamit4` is read too).
        format: RaoFileFormat ["-"] = RaoFileFormat::Csv, acts Acts::Is("kind", &["rao-table"]);
        /// `rao-table`, `wamit-4`: WAMIT's length scale ULEN, by which rotations are made
        /// non-dimensional.
        wamit_length_m: f64 ["m"] = 1.0, check AboveUpTo(0.0, 1e4), acts Acts::All(&[Acts::Is("kind", &["rao-table"]), Acts::Is("format", &["wamit-4", "wamit4"])]);
        /// `hull`: length between perpendiculars.
        length_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 500.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: beam.
        beam_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 100.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: draft.
        draft_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 50.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: depth of the hull, keel to deck (the draft must be less).
        depth_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 60.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: block coefficient C_B.
        block_coefficient: Option<f64> ["-"] = None, check AboveUpTo(0.0, 1.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: transverse metacentric height GM (an unstable hull, GM ≤ 0, is refused).
        gm_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 50.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: roll natural period; or give `roll_radius_of_gyration_m`.
        roll_period_s: Option<f64> ["s"] = None, check Range(2.0, 60.0), acts Acts::Is("kind", &["hull"]);
        /// `hull`: roll radius of gyration with the added inertia, r₄ (T₄ = 2π r₄/√(g GM)).
        roll_radius_of_gyration_m: Option<f64> ["m"] = None, check AboveUpTo(0.0, 100.0), acts Acts::All(&[Acts::Is("kind", &["hull"]), Acts::Unset("roll_period_s")]);
        /// `hull`: roll damping ratio ζ₄, of critical, radiation and viscous together (a ship
        /// with bilge keels: 0.05–0.1).
        roll_damping_ratio: Option<f64> ["-"] = None, check Range(0.0, 0.99), acts Acts::Is("kind", &["hull"]);
    }
}
