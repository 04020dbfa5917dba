//! `[vessel]`: the keys its kind reads (and no others), its RAO file or hull, and what it needs of
//! the sea: waves to respond to, no invented roll and pitch beside its own, a heading inside its
//! table, and a warning where the sea lies outside what its RAOs describe.

use crate::constants::GRAVITY_M_S2 as G;
use crate::study::model::VesselDef;
use crate::study::params::{KeyError, number, optional, warn};
use crate::study::schema::*;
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
    let spec = optional(raw, "vessel", errs)?;
    if spec.crane_base_m.len() != 3 {
        errs.push(KeyError::value(
            "vessel.crane_base_m",
            format!("{} values; give [x, y, z]", spec.crane_base_m.len()),
        ));
    }
    // keys the kind does not read: their `acts` declarations (study/checks/acts.rs)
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
    check_crane_base(&spec, errs);
    Some(VesselDef { spec, raos })
}

/// How far beyond the hull's half length and half beam a crane base may sit (its pedestal and
/// a deck overhang), as a fraction of them; and how high above the deck, m.
const CRANE_BASE_OVERHANG: f64 = 0.1;
const CRANE_PEDESTAL_M: f64 = 30.0;

/// The largest vessels a crane works from (a 400 m hull, 70 m beam): a crane base further from
/// the RAO reference point than this, m, is warned of on a `rao-table` vessel, whose size the
/// table does not give.
const LARGEST_VESSEL_M: (f64, f64) = (200.0, 35.0);

/// The crane base on the vessel: on a `hull`, within its length, beam and height (the waterline
/// is z = 0, the keel at −draft, the deck at depth − draft); on a `rao-table`, within the largest
/// vessel's half length and half beam (a warning: the table does not give the hull's size).
fn check_crane_base(spec: &VesselSpec, errs: &mut Vec<KeyError>) {
    let [x, y, z] = spec.crane_base_m[..] else { return };
    match spec.kind {
        VesselKind::Hull => {
            let (Some(l), Some(b), Some(t), Some(d)) = (spec.length_m, spec.beam_m, spec.draft_m, spec.depth_m) else {
                return;
            };
            let (xl, yl) = (0.5 * l * (1.0 + CRANE_BASE_OVERHANG), 0.5 * b * (1.0 + CRANE_BASE_OVERHANG));
            let (zl, zh) = (-t, d - t + CRANE_PEDESTAL_M);
            if x.abs() > xl || y.abs() > yl || z < zl || z > zh {
                errs.push(KeyError::new(
                    "vessel.crane_base_m",
                    format!(
                        "[{x}, {y}, {z}] m lies off the {l} × {b} m hull: a crane base sits within x ±{xl:.1} m, y ±{yl:.1} m (half the length and beam and {:.0} % more) and z {zl} … {zh} m (keel to {CRANE_PEDESTAL_M} m above the deck, the waterline at 0)",
                        100.0 * CRANE_BASE_OVERHANG
                    ),
                ));
            }
        }
        VesselKind::RaoTable if x.abs() > LARGEST_VESSEL_M.0 || y.abs() > LARGEST_VESSEL_M.1 => warn(
            "vessel.crane_base_m",
            &format!(
                "[{x}, {y}, {z}] m from the RAO reference point lies beyond the half length and beam of the largest crane vessels ({} × {} m): check it is in metres and in the table's axes (x to the bow, y to port)",
                2.0 * LARGEST_VESSEL_M.0,
                2.0 * LARGEST_VESSEL_M.1
            ),
        ),
        _ => {}
    }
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
    if let Err(e) = check_physics(&t, spec, sea) {
        errs.push(e);
        return None;
    }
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
        let hs = t.headings_deg();
        // headings of a table written in radians span at most 2π "degrees"
        let radians = hs.len() > 2 && hs[hs.len() - 1] <= TAU + 1e-6 && hs[hs.len() - 1] > 1.0;
        let hint =
            if radians { "; are the table's headings in radians? The `heading_deg` column wants degrees" } else { "" };
        let m = format!(
            "{h}° lies outside the table's headings, {}: heavecomp does not extrapolate{hint}",
            heading_range(&t)
        );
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

/// The periods between which the waves of a sea carry their energy, s: wind seas from about
/// 2 s, swell to 25–30 s (DNV-RP-C205 2.3 and its scatter diagrams).
const WAVE_PERIODS_S: (f64, f64) = (3.0, 25.0);

/// The longest period from which a table is held to its long-wave limits, s: a wave of 15 s is
/// 350 m long, three times a 100 m vessel.
const LONG_WAVE_PERIOD_S: f64 = 15.0;

/// How far (a factor either way) a table's longest period may lie from its long-wave limits:
/// (heave, rotations), for a refusal and for a warning. A unit slip is a factor 57.3 (rad for
/// deg), 100 (cm) or ULEN (WAMIT); resonance near the longest period gives a factor of two.
const LONG_WAVE_REFUSED: (f64, f64) = (2.0, 3.0);
const LONG_WAVE_WARNED: (f64, f64) = (1.25, 2.0);

/// The share of a sea's variance outside the table's periods said in a warning, above it.
const VARIANCE_OUTSIDE_SAID: f64 = 0.01;

/// The median of `xs` (not empty).
fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// A table against the physics any table obeys: periods where waves have them, and at its
/// longest period the long-wave limits (heave → 1 m/m, pitch and roll → the wave slope),
/// within a factor that tells a unit slip from a resonance; the share of the sea's variance
/// outside its periods said when it is not small. Err: the refusal, at its key.
fn check_physics(t: &crate::vessel::rao::RaoTable, spec: &VesselSpec, sea: Option<&Sea>) -> Result<(), KeyError> {
    let periods = t.periods_s();
    let (t_lo, t_hi) = (periods[0], periods[periods.len() - 1]);
    if t_hi < WAVE_PERIODS_S.0 || t_lo > WAVE_PERIODS_S.1 {
        return Err(KeyError::value(
            "vessel.file",
            format!(
                "the table's periods run from {} to {} s, where a sea has no waves (they carry their energy between about {} and {} s): are they frequencies? As rad/s they would be periods of {:.3} … {:.3} s, as Hz {:.3} … {:.3} s; the `period_s` column wants seconds",
                number(t_lo),
                number(t_hi),
                WAVE_PERIODS_S.0,
                WAVE_PERIODS_S.1,
                TAU / t_hi,
                TAU / t_lo,
                1.0 / t_hi,
                1.0 / t_lo
            ),
        ));
    }
    let wamit = spec.format == RaoFileFormat::Wamit4;
    if t_hi >= LONG_WAVE_PERIOD_S {
        let rows = t.long_wave_ratios();
        for dof in [Dof::Heave, Dof::Pitch, Dof::Roll] {
            let of: Vec<_> = rows.iter().filter(|r| r.dof == dof).collect();
            if of.is_empty() {
                continue;
            }
            let ratio = median(of.iter().map(|r| r.ratio()).collect());
            let (refused, warned) = if dof.is_rotation() {
                (LONG_WAVE_REFUSED.1, LONG_WAVE_WARNED.1)
            } else {
                (LONG_WAVE_REFUSED.0, LONG_WAVE_WARNED.0)
            };
            let off = ratio.max(1.0 / ratio);
            if off <= warned {
                continue;
            }
            let (unit, scale) = if dof.is_rotation() { ("deg/m", 180.0 / std::f64::consts::PI) } else { ("m/m", 1.0) };
            // the heading where the limit is largest (head or beam seas) states the figures
            let w = of.iter().max_by(|a, b| a.limit.total_cmp(&b.limit)).expect("not empty");
            let figures = format!(
                "{} at the table's longest period, {} s, is {:.4} {unit} at {}°: {:.3} times its long-wave limit, {} {:.4} {unit} (over the headings: {:.3} times)",
                dof.name(),
                number(t_hi),
                w.amplitude * scale,
                w.heading_deg,
                w.ratio(),
                if dof.is_rotation() { "the wave slope" } else { "the wave's" },
                w.limit * scale,
                ratio
            );
            if off <= refused {
                warn("vessel.file", &format!("{figures}: check the table's units and reference point"));
                continue;
            }
            let hint = unit_hint(dof, ratio, wamit, spec.wamit_length_m);
            return Err(KeyError::value("vessel.file", format!("{figures}: {hint}")));
        }
    }
    // the sea's variance at periods longer than the table's (the shorter ones: the warning on
    // the table's shortest period in `table`, which weighs them by the vessel's motion there)
    if let Some((sp, band_lo, band_hi)) = sea.and_then(crate::study::build::sea_spectrum) {
        let w_lo = TAU / t_hi;
        let total = sp.moment0_m2(band_lo, band_hi);
        let below = if w_lo > band_lo { sp.moment0_m2(band_lo, w_lo.min(band_hi)) } else { 0.0 };
        let share = if total > 0.0 { below / total } else { 0.0 };
        if share > VARIANCE_OUTSIDE_SAID {
            warn(
                "vessel.file",
                &format!(
                    "{:.1} % of the sea's wave variance lies at periods longer than the table's longest, {} s, where its RAOs are taken at their long-wave limit{}; extend the table to longer periods",
                    100.0 * share,
                    number(t_hi),
                    if t_hi < LONG_WAVE_PERIOD_S {
                        format!(" (a table ending below {LONG_WAVE_PERIOD_S} s is not checked against that limit)")
                    } else {
                        String::new()
                    }
                ),
            );
        }
    }
    Ok(())
}

/// What a table far off its long-wave limit most likely holds, by the factor it is off.
fn unit_hint(dof: Dof, ratio: f64, wamit: bool, ulen_m: f64) -> String {
    let near = |x: f64, target: f64| (x / target).ln().abs() < 0.25_f64.ln_1p();
    if dof.is_rotation() {
        if wamit && ratio > 1.0 {
            return format!(
                "WAMIT's rotations are |ξ|·ULEN/A, read with `wamit_length_m` = {} m: they fit a ULEN of about {:.0} m (its `.gdf` file's)",
                number(ulen_m),
                ulen_m * ratio
            );
        }
        if near(ratio, std::f64::consts::PI / 180.0) {
            return "the rotations look like rad/m: heavecomp's CSV gives them in deg/m".into();
        }
        return "check the rotations' unit (deg/m in heavecomp's CSV) and the heading convention (where the waves go, 180° head seas)".into();
    }
    for (factor, unit) in [(100.0, "cm"), (1000.0, "mm"), (1.0 / 0.3048, "ft")] {
        if near(ratio, factor) {
            return format!("heave looks like {unit} per metre of wave: the table gives translations in m/m");
        }
    }
    "check the heave's unit (m/m) and that the table is the vessel's motion, not a force or a relative motion".into()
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
        // both given: refused by the radius's declaration (study/checks/acts.rs)
        (Some(_), Some(_), _) => None,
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
pub fn check_operations(cases: &[crate::study::model::Case], vessel: Option<&VesselDef>, errs: &mut Vec<KeyError>) {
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
