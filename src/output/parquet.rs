//! `timeseries.parquet`: the time series in Apache Parquet, written with the Arrow project's
//! `parquet` crate (its column writer; no Arrow arrays in between). The columns are the CSV's,
//! by the same names, each a required DOUBLE holding exactly the value the CSV holds (the CSV's
//! 10-digit rounding, read back), so that a reader gets the CSV's numbers to the bit. Each
//! column's unit is in the file's key-value metadata (`heavecomp.units`: a JSON object from
//! column name to unit), which Arrow readers show as the schema's metadata. The rows are
//! streamed in row groups of [`ROW_GROUP_ROWS`]: a 24 h run needs no more memory than a short one.

use super::{WriteError, push_number_bytes, write_atomic_with};
use parquet::basic::{Compression, Encoding, Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// Rows in one row group (8 MB of values at the widest time series).
pub const ROW_GROUP_ROWS: usize = 1 << 15;

/// The key of the units in the file's key-value metadata.
pub const UNITS_KEY: &str = "heavecomp.units";

/// The unit of a time-series column, from the suffix its name carries (`time_s`: s,
/// `p1_bar`: bar, `drum_speed_rad_s`: rad/s); "-" for a ratio.
pub fn unit_of(column: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 16] = [
        ("_rad_s", "rad/s"),
        ("_m_s2", "m/s²"),
        ("_m_s", "m/s"),
        ("_m3", "m³"),
        ("_rad", "rad"),
        ("_kn", "kN"),
        ("_knm", "kN·m"),
        ("_bar", "bar"),
        ("_lpm", "L/min"),
        ("_kw", "kW"),
        ("_kwh", "kWh"),
        ("_l", "L"),
        ("_k", "K"),
        ("_v", "V"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    SUFFIXES.iter().find(|(s, _)| column.ends_with(s)).map_or("-", |(_, u)| u)
}

/// The value the CSV holds for `v`: its 10-digit rounding, read back.
fn as_in_csv(v: f64, text: &mut Vec<u8>) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    text.clear();
    push_number_bytes(text, v);
    std::str::from_utf8(text).ok().and_then(|t| t.parse().ok()).unwrap_or(v)
}

/// Writes the Parquet file of `columns` and `rows` to `path` atomically (a temporary name,
/// renamed when complete; nothing under `path` on any failure).
pub fn write_parquet(path: &Path, columns: &[&str], rows: &crate::system::Rows) -> Result<(), WriteError> {
    write_atomic_with(path, |out| {
        let other = std::io::Error::other;
        let fields = columns
            .iter()
            .map(|c| {
                Type::primitive_type_builder(c, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(other)?;
        let schema = Arc::new(Type::group_type_builder("timeseries").with_fields(fields).build().map_err(other)?);
        let units: serde_json::Map<String, serde_json::Value> =
            columns.iter().map(|c| (c.to_string(), unit_of(c).into())).collect();
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::BYTE_STREAM_SPLIT)
            .set_key_value_metadata(Some(vec![KeyValue::new(
                UNITS_KEY.into(),
                serde_json::Value::Object(units).to_string(),
            )]))
            .build();
        let mut writer = SerializedFileWriter::new(&mut *out, schema, Arc::new(props)).map_err(other)?;
        let mut group: Vec<Vec<f64>> = vec![Vec::with_capacity(ROW_GROUP_ROWS); columns.len()];
        let mut failed = None;
        let mut text = Vec::with_capacity(32);
        let flush = |group: &mut Vec<Vec<f64>>, writer: &mut SerializedFileWriter<_>| -> parquet::errors::Result<()> {
            if group.first().is_none_or(Vec::is_empty) {
                return Ok(());
            }
            let mut rg = writer.next_row_group()?;
            for col in group.iter_mut() {
                let mut cw = rg.next_column()?.expect("a writer for every column of the schema");
                cw.typed::<DoubleType>().write_batch(col, None, None)?;
                cw.close()?;
                col.clear();
            }
            rg.close()?;
            Ok(())
        };
        rows.for_each_row(|row| {
            if failed.is_some() {
                return;
            }
            for (col, v) in group.iter_mut().zip(row) {
                col.push(as_in_csv(*v, &mut text));
            }
            if group.first().is_some_and(|c| c.len() == ROW_GROUP_ROWS)
                && let Err(e) = flush(&mut group, &mut writer)
            {
                failed = Some(e);
            }
        })?;
        if let Some(e) = failed {
            return Err(other(e));
        }
        flush(&mut group, &mut writer).map_err(other)?;
        writer.close().map_err(other)?;
        out.flush()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    #[test]
    fn units_come_from_the_names() {
        for (c, u) in [
            ("time_s", "s"),
            ("tip_error_m", "m"),
            ("piston_velocity_m_s", "m/s"),
            ("drum_speed_rad_s", "rad/s"),
            ("drum_angle_rad", "rad"),
            ("p1_bar", "bar"),
            ("q1_lpm", "L/min"),
            ("cable_tension_kn", "kN"),
            ("valve_command_v", "V"),
            ("pump_power_kw", "kW"),
            ("gas_temperature_k", "K"),
            ("bank_oil_volume_l", "L"),
            ("displacement_fraction", "-"),
        ] {
            assert_eq!(unit_of(c), u, "{c}");
        }
    }

    #[test]
    fn the_file_holds_the_csv_values_across_row_groups() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let n = ROW_GROUP_ROWS + 123;
        let values = (0..n).flat_map(|k| [k as f64 * 0.1, (k as f64 * 0.37).sin() * 1e-3 + 1.0 / 3.0]).collect();
        let rows = crate::system::Rows::in_memory(2, values);
        write_parquet(&path, &["time_s", "p1_bar"], &rows).unwrap();
        let r = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let meta = r.metadata().file_metadata();
        assert_eq!(meta.num_rows() as usize, n);
        assert_eq!(r.metadata().num_row_groups(), 2);
        let kv = meta.key_value_metadata().unwrap();
        let units = kv.iter().find(|k| k.key == UNITS_KEY).and_then(|k| k.value.clone()).unwrap();
        assert_eq!(units, r#"{"p1_bar":"bar","time_s":"s"}"#);
        let mut text = Vec::new();
        for (k, row) in r.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            for (i, (_, f)) in row.get_column_iter().enumerate() {
                let Field::Double(v) = f else { panic!("{f:?}") };
                let x = if i == 0 { k as f64 * 0.1 } else { (k as f64 * 0.37).sin() * 1e-3 + 1.0 / 3.0 };
                text.clear();
                push_number_bytes(&mut text, x);
                let csv: f64 = std::str::from_utf8(&text).unwrap().parse().unwrap();
                assert_eq!(v.to_bits(), csv.to_bits(), "row {k} column {i}");
            }
        }
        // nothing else left in the folder
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
