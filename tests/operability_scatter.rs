//! The site's scatter table from ten years of hourly buoy sea states
//! (`studies/data/sea_states_hourly_A.csv`): cell counts against a count made here with its own
//! parsing and binning, and bad records refused with file and line.

mod common;
use heavecomp::sea::scatter::{Bins, PeriodKind, ScatterTable, SeaStateRecord};
use std::collections::HashMap;

fn record_path() -> std::path::PathBuf {
    common::root().join("studies/data/sea_states_hourly_A.csv")
}

/// 0.5 m Hs bins to 8 m, 1 s Tz bins from 2 to 14 s.
fn bins() -> Bins {
    Bins::new((0..=16).map(|k| 0.5 * k as f64).collect(), (2..=14).map(|k| k as f64).collect()).unwrap()
}

#[test]
fn cell_counts_match_an_independent_count() {
    let rec = SeaStateRecord::read(&record_path()).unwrap();
    assert_eq!(rec.period, PeriodKind::Tz);
    assert_eq!(rec.len(), 82_805);
    let table = ScatterTable::from_record(&rec, bins());
    // the test's own count: split the lines, floor-divide by the bin widths
    let text = std::fs::read_to_string(record_path()).unwrap();
    let mut own: HashMap<(i64, i64), u64> = HashMap::new();
    let mut outside = 0u64;
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (hs, tz): (f64, f64) = (f[1].parse().unwrap(), f[2].parse().unwrap());
        let (i, j) = ((hs / 0.5).floor() as i64, (tz - 2.0).floor() as i64);
        if (0..16).contains(&i) && (0..12).contains(&j) {
            *own.entry((i, j)).or_default() += 1;
        } else {
            outside += 1;
        }
    }
    for ((i, j), c) in table.occupied() {
        assert_eq!(own.remove(&(i as i64, j as i64)), Some(c), "cell ({i}, {j})");
    }
    assert!(own.is_empty(), "cells the table missed: {own:?}");
    assert_eq!(table.outside, outside);
    assert_eq!(table.total() + table.outside, 82_805);
    // operability is the occurrence-weighted sum over the passing cells: Hs below 2 m
    let below2: u64 = table.counts[..4].iter().flatten().sum();
    assert_eq!(table.operability(|i, _| i < 4), below2 as f64 / table.total() as f64);
    // and never rises as the limit tightens
    let ops: Vec<f64> = (0..=16).rev().map(|k| table.operability(|i, _| i < k)).collect();
    assert!(ops.windows(2).all(|w| w[1] <= w[0]));
}

fn refused(name: &str, text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(format!("{name}.csv"));
    std::fs::write(&file, text).unwrap();
    let e = SeaStateRecord::read(&file).unwrap_err().to_string();
    assert!(e.contains(&format!("{name}.csv")), "{name}: {e}");
    for x in expect {
        assert!(e.contains(x), "{name}: `{x}` not in {e}");
    }
}

#[test]
fn bad_records_are_refused_with_file_and_line() {
    let head = "time_utc,hs_m,tz_s\n";
    refused("no_period", "time_utc,hs_m\n1996-01-01T00:00Z,0.3\n", &[":1:", "`tz_s` or `tp_s`", "time_utc, hs_m"]);
    refused(
        "nan_hs",
        &format!("{head}1996-01-01T00:00Z,0.3,4.7\n1996-01-01T01:00Z,NaN,4.6\n"),
        &[":3:", "hs_m", "NaN"],
    );
    refused("negative_hs", &format!("{head}1996-01-01T00:00Z,-0.1,4.7\n"), &[":2:", "≥ 0"]);
    refused("text_period", &format!("{head}1996-01-01T00:00Z,0.3,calm\n"), &[":2:", "`tz_s` = `calm`"]);
    refused("zero_period", &format!("{head}1996-01-01T00:00Z,0.3,0\n"), &[":2:", "> 0"]);
    refused("both_periods", "hs_m,tz_s,tp_s\n0.3,4.7,6.0\n", &["both"]);
    refused("empty", head, &["no rows"]);
}

#[test]
fn weather_windows_of_the_real_record() {
    let path = record_path();
    let rec = SeaStateRecord::read(&path).unwrap();
    let hours = heavecomp::sea::scatter::hours(&rec, &path).unwrap();
    // 1996-01-01T00:00Z is hour 227 904 since 1970; the record has gaps
    assert_eq!(hours[0], 227_904);
    let span = (hours[hours.len() - 1] - hours[0] + 1) as usize;
    assert!(span > hours.len(), "no gaps in {span} h?");
    let pass: Vec<bool> = rec.hs_m.iter().map(|&h| h < 2.0).collect();
    let share = pass.iter().filter(|&&p| p).count() as f64 / pass.len() as f64;
    // every workable hour is in a spell of at least one hour
    let w1 = heavecomp::operability::windows(&hours, &pass, 1.0);
    assert!((w1.fraction_in_windows - share).abs() < 1e-12);
    // longer spells: never more of the time, never a shorter wait
    let ws: Vec<_> =
        [1.0, 6.0, 12.0, 24.0, 72.0].iter().map(|&d| heavecomp::operability::windows(&hours, &pass, d)).collect();
    for w in ws.windows(2) {
        assert!(w[1].fraction_in_windows <= w[0].fraction_in_windows && w[1].mean_wait_h >= w[0].mean_wait_h);
    }
    assert!(ws[4].fraction_in_windows < ws[0].fraction_in_windows && ws[4].mean_wait_h > 0.0);
}

#[test]
fn bad_times_are_refused_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, expect) in [
        ("late", "time_utc,hs_m,tz_s\n1996-01-01T01:00Z,0.3,4.7\n1996-01-01T00:00Z,0.3,4.7\n", ":3:"),
        ("garbled", "time_utc,hs_m,tz_s\n1996-01-01T00:00Z,0.3,4.7\nyesterday,0.3,4.7\n", ":3:"),
        ("off_the_hour", "time_utc,hs_m,tz_s\n1996-01-01T00:30Z,0.3,4.7\n", ":2:"),
    ] {
        let file = dir.path().join(format!("{name}.csv"));
        std::fs::write(&file, text).unwrap();
        let rec = SeaStateRecord::read(&file).unwrap();
        let e = heavecomp::sea::scatter::hours(&rec, &file).unwrap_err().to_string();
        assert!(e.contains(&format!("{name}.csv{expect}")), "{name}: {e}");
    }
}
