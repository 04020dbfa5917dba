//! `[vessel]`: the keys its kind reads (and no others), its RAO file or hull, and what it needs of
//! the sea: waves to respond to, no invented roll and pitch beside its own, a heading inside its
//! table, and a warning where the sea lies outside what its RAOs describe.

use super::model::VesselDef;
use super::params::{KeyError, optional, warn};
use super::schema::*;
use crate::constants::GRAVITY_M_S2 as G;
use crate::vessel::hull::Hull;
use crate::vessel::rao::{Dof, Raos};
use crate::vessel::rao_file::{self, RaoFormat};
use crate::vessel::response::VesselRaos;
use std::f64::consts::TAU;
use std::path::Path;

/// The shortest wave, as a multiple of the hull length, for which the closed-form hull is
/// within about 20 % of the boundary-element table of the default vessel (docs/vessel.md).
pub const HULL_VALID_WAVELENGTH_OVER_LENGTH: f64 = 1.5;

/// An RAO amplitude at the table's shortest period above which waves shorter than the table's
/// would still move the vessel noticeably (m/m, or deg/m for rotations).
const SHORT_WAVE_AMPLITUDE: f64 = 0.05;

/// Resolves and checks `[vessel]`; `None` when absent, wave-following or wrong.
pub fn resolve(path: &Path, raw: &Option<RawVessel>, sea: Option<&Sea>, errs: &mut Vec<KeyError>) -> Option<VesselDef> {
    let r = raw.as_ref()?;
    let spec = optional(raw, "vessel", errs)?;
    if spec.crane_base_m.len() != 3 {
        errs.push(KeyError::value(
            "vessel.crane_base_m",
            format!("{} values; give [x, y, z]", spec.crane_base_m.len()),
        ));
    }
    // keys the kind does not read are mistakes, not silently ignored
    let table_keys =
        [("file", r.file.is_some()), ("format", r.format.is_some()), ("wamit_length_m", r.wamit_length_m.is_some())];
    let hull_keys = [
        ("length_m", r.length_m.is_some()),
        ("beam_m", r.beam_m.is_some()),
        ("draft_m", r.draft_m.is_some()),
        ("depth_m", r.depth_m.is_some()),
        ("block_coefficient", r.block_coefficient.is_some()),
        ("gm_m", r.gm_m.is_some()),
        ("roll_period_s", r.roll_period_s.is_some()),
        ("roll_radius_of_gyration_m", r.roll_radius_of_gyration_m.is_some()),
        ("roll_damping_ratio", r.roll_damping_ratio.is_some()),
    ];
    let placement = [("wave_heading_deg", r.wave_heading_deg.is_some()), ("crane_base_m", r.crane_base_m.is_some())];
    let (kind, not_read): (&str, Vec<(&str, bool)>) = match spec.kind {
        VesselKind::WaveFollowing => {
            ("wave-following", table_keys.iter().chain(&hull_keys).chain(&placement).copied().collect())
        }
        VesselKind::RaoTable => ("rao-table", hull_keys.to_vec()),
        VesselKind::Hull => ("hull", table_keys.to_vec()),
    };
    for (k, _) in not_read.iter().filter(|(_, set)| *set) {
        errs.push(KeyError::new(
            format!("vessel.{k}"),
            format!("a `{kind}` vessel does not read it; remove it or change `kind`"),
        ));
    }
    if spec.kind == VesselKind::WaveFollowing {
        return None;
    }
    if let Some(sea) = sea {
        if sea.kind == SeaKind::MruFile {
            errs.push(KeyError::new(
                "vessel.kind",
                "an `mru-file` sea is the vessel's measured motion: a vessel with RAOs needs a sea of waves (jonswap, pierson-moskowitz, regular)",
            ));
        }
        for (k, v) in [
            ("roll_significant_amplitude_deg", sea.roll_significant_amplitude_deg),
            ("pitch_significant_amplitude_deg", sea.pitch_significant_amplitude_deg),
        ] {
            if v > 0.0 {
                errs.push(KeyError::new(
                    format!("sea.{k}"),
                    "the vessel's RAOs give its roll and pitch from the waves: remove this invented spectrum",
                ));
            }
        }
    }
    let raos = match spec.kind {
        VesselKind::RaoTable => VesselRaos::Table(std::sync::Arc::new(table(path, &spec, sea, errs)?)),
        VesselKind::Hull => VesselRaos::Hull(hull(&spec, sea, errs)?),
        VesselKind::WaveFollowing => unreachable!("returned above"),
    };
    Some(VesselDef { spec, raos })
}

/// "0° … 180°": the first and last heading of a table.
fn heading_range(t: &crate::vessel::rao::RaoTable) -> String {
    let hs = t.headings_deg();
    format!("{}° … {}°", hs[0], hs[hs.len() - 1])
}

/// The highest wave frequency of the sea's realisation, rad/s, and its peak period, s.
fn sea_band(sea: Option<&Sea>) -> Option<(f64, f64)> {
    let sea = sea?;
    match sea.kind {
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => {
            let (_, _, hi) = crate::study::build::sea_spectrum(sea)?;
            Some((hi, sea.tp_s?))
        }
        SeaKind::Regular => sea.period_s.map(|t| (TAU / t, t)),
        SeaKind::MruFile | SeaKind::Calm => None,
    }
}

fn table(
    path: &Path,
    spec: &VesselSpec,
    sea: Option<&Sea>,
    errs: &mut Vec<KeyError>,
) -> Option<crate::vessel::rao::RaoTable> {
    let Some(file) = &spec.file else {
        errs.push(KeyError::value("vessel.file", "missing value: a `rao-table` vessel reads its RAOs from a file"));
        return None;
    };
    let format = match spec.format {
        RaoFileFormat::Csv => RaoFormat::Csv,
        RaoFileFormat::Wamit4 => RaoFormat::Wamit { ulen_m: spec.wamit_length_m },
    };
    let full = path.parent().unwrap_or(Path::new(".")).join(file);
    let t = rao_file::read(&full, format).map_err(|e| errs.push(KeyError::value("vessel.file", e.to_string()))).ok()?;
    let h = spec.wave_heading_deg;
    let refuse = |key: &str, message: String, errs: &mut Vec<KeyError>| {
        errs.push(KeyError::value(key, message));
        None
    };
    if spec.spreading_s.is_some() && !t.is_full_circle() {
        let m = format!(
            "a spread sea comes from every direction: the table's headings ({}) must go round the whole circle, evenly from 0°",
            heading_range(&t)
        );
        return refuse("vessel.spreading_s", m, errs);
    }
    if !t.covers_heading(h) {
        let m =
            format!("{h}° lies outside the table's headings, {}: heavecomp does not extrapolate", heading_range(&t));
        return refuse("vessel.wave_heading_deg", m, errs);
    }
    // waves shorter than the table's shortest period are taken not to move the vessel
    let periods = t.periods_s();
    let w_top = TAU / periods[0];
    if let Some((hi, _)) = sea_band(sea)
        && hi > w_top
    {
        let big: Vec<String> = [Dof::Heave, Dof::Roll, Dof::Pitch]
            .into_iter()
            .filter_map(|d| {
                let a = t.rao(d, w_top, h).norm() * if d.is_rotation() { 180.0 / std::f64::consts::PI } else { 1.0 };
                (a > SHORT_WAVE_AMPLITUDE).then(|| format!("{} {a:.3}", d.name()))
            })
            .collect();
        if !big.is_empty() {
            warn(
                "vessel.file",
                &format!(
                    "the sea reaches periods of {:.2} s, shorter than the table's shortest, {} s, where the vessel still moves ({}; m/m, deg/m): those waves are taken not to move it; extend the table to shorter periods",
                    TAU / hi,
                    periods[0],
                    big.join(", ")
                ),
            );
        }
    }
    Some(t)
}

fn hull(spec: &VesselSpec, sea: Option<&Sea>, errs: &mut Vec<KeyError>) -> Option<Hull> {
    let need = |v: Option<f64>, k: &str, errs: &mut Vec<KeyError>| {
        if v.is_none() {
            errs.push(KeyError::value(format!("vessel.{k}"), "missing value: a `hull` vessel needs it"));
        }
        v
    };
    let l = need(spec.length_m, "length_m", errs);
    let b = need(spec.beam_m, "beam_m", errs);
    let t = need(spec.draft_m, "draft_m", errs);
    let d = need(spec.depth_m, "depth_m", errs);
    let cb = need(spec.block_coefficient, "block_coefficient", errs);
    let gm = need(spec.gm_m, "gm_m", errs);
    let zeta = need(spec.roll_damping_ratio, "roll_damping_ratio", errs);
    let roll_period = match (spec.roll_period_s, spec.roll_radius_of_gyration_m, gm) {
        (Some(p), None, _) => Some(p),
        (None, Some(r), Some(gm)) => Some(TAU * r / (G * gm).sqrt()),
        (None, Some(_), None) => None,
        (Some(_), Some(_), _) => {
            errs.push(KeyError::value(
                "vessel.roll_radius_of_gyration_m",
                "the roll is given twice: `roll_period_s` or `roll_radius_of_gyration_m`, not both",
            ));
            None
        }
        (None, None, _) => {
            errs.push(KeyError::value(
                "vessel.roll_period_s",
                "missing value: give `roll_period_s` or `roll_radius_of_gyration_m`",
            ));
            None
        }
    };
    if let (Some(t), Some(d)) = (t, d)
        && t >= d
    {
        errs.push(KeyError::new(
            "vessel.draft_m",
            format!(
                "{t} m is not less than the depth of the hull, {d} m (vessel.depth_m): the deck would be under water"
            ),
        ));
        return None;
    }
    let hull = Hull {
        length_m: l?,
        beam_m: b?,
        draft_m: t?,
        block_coefficient: cb?,
        roll_period_s: roll_period?,
        roll_damping_ratio: zeta?,
    };
    // the closed form describes long waves only
    let t_valid = (TAU * HULL_VALID_WAVELENGTH_OVER_LENGTH * hull.length_m / G).sqrt();
    if let Some((_, tp)) = sea_band(sea)
        && tp < t_valid
    {
        warn(
            "vessel",
            &format!(
                "the sea's peak period {tp} s is below {t_valid:.1} s, where waves grow shorter than {HULL_VALID_WAVELENGTH_OVER_LENGTH} × the {} m hull: there the closed-form RAOs are 20 % and more off a boundary-element solution (docs/vessel.md); give the vessel's `rao-table`",
                hull.length_m
            ),
        );
    }
    Some(hull)
}

/// A heading list (`[scatter]` or `[operability]` `wave_headings_deg`, at `key`): only for a vessel
/// with RAOs, each inside its table, none twice.
pub fn check_headings(key: &str, headings: Option<&Vec<f64>>, vessel: Option<&VesselDef>, errs: &mut Vec<KeyError>) {
    let Some(headings) = headings else { return };
    if headings.is_empty() {
        errs.push(KeyError::value(key, "is empty: give at least one heading, or leave it out"));
    }
    for (i, h) in headings.iter().enumerate() {
        if headings[..i].contains(h) {
            errs.push(KeyError::value(format!("{key}[{i}]"), format!("{h}° is given twice")));
        }
    }
    let Some(v) = vessel else {
        errs.push(KeyError::new(key, "needs a `[vessel]` with RAOs (`rao-table` or `hull`): a vessel that follows the waves meets them at no heading"));
        return;
    };
    if let VesselRaos::Table(t) = &v.raos {
        for (i, &h) in headings.iter().enumerate() {
            if !t.covers_heading(h) {
                errs.push(KeyError::value(
                    format!("{key}[{i}]"),
                    format!("{h}° lies outside the table's headings, {}", heading_range(t)),
                ));
            }
        }
    }
}

/// A lowering's `wave_direction_deg` on a vessel with RAOs: the vessel's heading sets it.
pub fn check_operations(cases: &[super::model::Case], vessel: Option<&VesselDef>, errs: &mut Vec<KeyError>) {
    let Some(v) = vessel else { return };
    for (i, c) in cases.iter().enumerate() {
        if let Some(op) = &c.operation
            && op.spec.wave_direction_deg != 0.0
            && op.spec.wave_direction_deg != v.spec.wave_heading_deg
        {
            errs.push(KeyError::new(
                format!("case[{i}]({}).operation.wave_direction_deg", c.spec.name),
                format!(
                    "{}° against the vessel's heading of {}°: on a vessel with RAOs the waves travel at `vessel.wave_heading_deg` (or the headings of `[scatter]`); remove it",
                    op.spec.wave_direction_deg, v.spec.wave_heading_deg
                ),
            ));
        }
    }
}
