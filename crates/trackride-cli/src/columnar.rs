//! Columnar output (`--format parquet`): Apache Parquet files through the
//! Arrow crates, readable by pyarrow, pandas and polars without options.
//!
//! - Numbers are float64 columns (nullable where a table has blanks), text
//!   is UTF-8; a column is named as the CSV header names it, without the
//!   unit (`accel_hull_cg`, not `accel_hull_cg [m/s^2]`).
//! - The units and the run's settings travel in the schema's key-value
//!   metadata: `trackride:units` (a JSON object, column → unit),
//!   `trackride:settings` (JSON) and `trackride:tool`.
//! - LZ4 compression (`LZ4_RAW`, pure Rust); float columns are written
//!   byte-stream-split (the bytes of each value spread over four streams,
//!   so the compressor sees the slowly varying sign, exponent and leading
//!   mantissa bytes together), which shrinks smooth signals several times
//!   more than plain encoding does.
//! - A streamed file ([`ParquetRows`]) is written one row group at a time,
//!   each at most [`ROW_GROUP_BYTES`] of values, so memory stays bounded
//!   whatever the run's length.

use std::collections::HashMap;
use std::io::Write;
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, FieldRef, Schema, SchemaRef};
use clap::ValueEnum;
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_writer::{
    ArrowColumnChunk, ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves,
};
use parquet::basic::{Compression, Encoding};
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::ColumnPath;

/// Output format of the data files (`--format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Comma-separated text, a header line with units.
    #[default]
    Csv,
    /// Apache Parquet: float64 columns, units and settings in the schema
    /// metadata, LZ4-compressed.
    Parquet,
}

impl Format {
    /// The file extension: `csv` or `parquet`.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }
}

/// Values per row group of a streamed file (8 B each): 16 MiB.
pub const ROW_GROUP_BYTES: usize = 16 << 20;

/// Schema metadata key of the column units (a JSON object).
pub const UNITS_KEY: &str = "trackride:units";

/// Schema metadata key of the run's settings (JSON).
pub const SETTINGS_KEY: &str = "trackride:settings";

/// Schema metadata key of the writing tool and version.
pub const TOOL_KEY: &str = "trackride:tool";

/// The schema metadata: units of `names` (in order), the settings JSON and
/// the tool.
fn metadata(names: &[String], units: &[String], settings_json: &str) -> HashMap<String, String> {
    let units: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(units)
        .map(|(n, u)| (n.clone(), serde_json::Value::String(u.clone())))
        .collect();
    HashMap::from([
        (
            UNITS_KEY.to_string(),
            serde_json::Value::Object(units).to_string(),
        ),
        (SETTINGS_KEY.to_string(), settings_json.to_string()),
        (
            TOOL_KEY.to_string(),
            format!("trackride {}", env!("CARGO_PKG_VERSION")),
        ),
    ])
}

/// Writer settings: LZ4 (the raw block format, `LZ4_RAW`), no dictionary, the float columns `floats`
/// byte-stream-split, `rows` rows a group.
fn properties<'a>(rows: usize, floats: impl Iterator<Item = &'a String>) -> WriterProperties {
    let mut b = WriterProperties::builder()
        .set_writer_version(WriterVersion::PARQUET_1_0)
        .set_compression(Compression::LZ4_RAW)
        .set_dictionary_enabled(false)
        .set_max_row_group_size(rows.max(1))
        .set_created_by(format!("trackride {}", env!("CARGO_PKG_VERSION")));
    for name in floats {
        b = b.set_column_encoding(ColumnPath::from(name.as_str()), Encoding::BYTE_STREAM_SPLIT);
    }
    b.build()
}

/// A Parquet file of float64 columns written row group by row group, the
/// columns of each group encoded and compressed in parallel (one thread per
/// core, each a contiguous share of the columns), then appended in order:
/// the file is the same whatever the number of threads.
pub struct ParquetRows<W: Write + Send> {
    writer: SerializedFileWriter<W>,
    factory: ArrowRowGroupWriterFactory,
    schema: SchemaRef,
    /// Rows buffered for the next row group, column after column.
    columns: Vec<Vec<f64>>,
    rows_per_group: usize,
    /// Encoding threads.
    threads: usize,
}

impl<W: Write + Send> ParquetRows<W> {
    /// A file of the columns `names` (with `units`), `settings_json` in
    /// the metadata, into `out`.
    ///
    /// # Errors
    /// When the header cannot be written.
    pub fn new(out: W, names: &[String], units: &[String], settings_json: &str) -> Result<Self> {
        let fields: Vec<Field> = names
            .iter()
            .map(|n| Field::new(n, DataType::Float64, false))
            .collect();
        let schema =
            Arc::new(Schema::new(fields).with_metadata(metadata(names, units, settings_json)));
        let rows_per_group = (ROW_GROUP_BYTES / (8 * names.len().max(1))).max(1024);
        let props = properties(rows_per_group, names.iter());
        // The high-level writer sets up the file (the Arrow schema with its
        // metadata in the footer, as pyarrow reads it back); its low-level
        // parts then take the row groups column by column.
        let (writer, factory) = ArrowWriter::try_new(out, schema.clone(), Some(props))
            .and_then(ArrowWriter::into_serialized_writer)
            .context("cannot start the Parquet file")?;
        let threads = std::thread::available_parallelism()
            .map_or(1, usize::from)
            .min(names.len().max(1));
        Ok(Self {
            writer,
            factory,
            schema,
            columns: vec![Vec::with_capacity(rows_per_group); names.len()],
            rows_per_group,
            threads,
        })
    }

    /// Append rows: `columns[c]` holds column `c`'s values, all of one length.
    ///
    /// # Errors
    /// When a row group cannot be written.
    pub fn push(&mut self, columns: &[&[f64]]) -> Result<()> {
        let len = columns.first().map_or(0, |c| c.len());
        let mut done = 0;
        while done < len {
            let room = self.rows_per_group - self.columns[0].len();
            let take = room.min(len - done);
            for (buf, col) in self.columns.iter_mut().zip(columns) {
                buf.extend_from_slice(&col[done..done + take]);
            }
            done += take;
            if self.columns[0].len() == self.rows_per_group {
                self.write_group()?;
            }
        }
        Ok(())
    }

    /// Write the buffered rows as one row group.
    fn write_group(&mut self) -> Result<()> {
        if self.columns.first().is_none_or(Vec::is_empty) {
            return Ok(());
        }
        let writers = self
            .factory
            .create_column_writers(self.writer.flushed_row_groups().len())?;
        let mut work: Vec<(ArrowColumnWriter, FieldRef, Vec<f64>)> = writers
            .into_iter()
            .zip(self.schema.fields().iter().cloned())
            .zip(self.columns.iter_mut())
            .map(|((w, f), c)| (w, f, std::mem::take(c)))
            .collect();
        // Contiguous shares, so that the chunks come back in column order.
        let share = work.len().div_ceil(self.threads.max(1)).max(1);
        let mut parts = Vec::with_capacity(self.threads);
        while !work.is_empty() {
            let rest = work.split_off(share.min(work.len()));
            parts.push(std::mem::replace(&mut work, rest));
        }
        let chunks: Vec<ArrowColumnChunk> = std::thread::scope(|scope| {
            let handles: Vec<_> = parts
                .into_iter()
                .map(|part| scope.spawn(move || encode_columns(part)))
                .collect();
            let mut chunks = Vec::with_capacity(self.schema.fields().len());
            for h in handles {
                let part = h
                    .join()
                    .map_err(|_| anyhow::anyhow!("a Parquet encoding thread panicked"))??;
                chunks.extend(part);
            }
            anyhow::Ok(chunks)
        })?;
        let mut group = self.writer.next_row_group()?;
        for c in chunks {
            c.append_to_row_group(&mut group)?;
        }
        group.close()?;
        for c in &mut self.columns {
            c.reserve(self.rows_per_group);
        }
        Ok(())
    }

    /// Write the last row group and the footer; the output back.
    ///
    /// # Errors
    /// When they cannot be written.
    pub fn finish(mut self) -> Result<W> {
        self.write_group()?;
        Ok(self.writer.into_inner()?)
    }
}

/// Encode and compress each `(writer, field, values)` of `part` into its
/// column chunk, in order.
fn encode_columns(
    part: Vec<(ArrowColumnWriter, FieldRef, Vec<f64>)>,
) -> Result<Vec<ArrowColumnChunk>> {
    let mut out = Vec::with_capacity(part.len());
    for (mut writer, field, values) in part {
        let array: ArrayRef = Arc::new(Float64Array::from(values));
        for leaf in compute_leaves(&field, &array)? {
            writer.write(&leaf)?;
        }
        out.push(writer.close()?);
    }
    Ok(out)
}

/// A column of a small table ([`table_bytes`]).
pub enum Column {
    /// Numbers, `None` where the table is blank.
    Numbers(Vec<Option<f64>>),
    /// Text, `None` where the table is blank.
    Text(Vec<Option<String>>),
}

/// A whole table as Parquet bytes: `columns` named `names` with `units`
/// (empty for none), `settings_json` in the metadata, one row group.
///
/// # Errors
/// When the columns are of unequal length.
pub fn table_bytes(
    names: &[String],
    units: &[String],
    columns: Vec<Column>,
    settings_json: &str,
) -> Result<Vec<u8>> {
    let mut fields = Vec::with_capacity(columns.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(columns.len());
    let mut floats = Vec::new();
    for (name, col) in names.iter().zip(columns) {
        match col {
            Column::Numbers(v) => {
                floats.push(name.clone());
                fields.push(Field::new(name, DataType::Float64, true));
                arrays.push(Arc::new(Float64Array::from(v)));
            }
            Column::Text(v) => {
                fields.push(Field::new(name, DataType::Utf8, true));
                arrays.push(Arc::new(StringArray::from(v)));
            }
        }
    }
    let rows = arrays.first().map_or(0, |a| a.len());
    let schema = Arc::new(Schema::new(fields).with_metadata(metadata(names, units, settings_json)));
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let props = properties(rows, floats.iter());
    let mut writer = ArrowWriter::try_new(Vec::new(), schema, Some(props))?;
    writer.write(&batch)?;
    Ok(writer.into_inner()?)
}

/// A CSV table (a header line, then rows) as Parquet bytes: each column
/// float64 when every non-empty cell is a number, else text; an empty cell
/// is null. Header cells `name [unit]` give the column name and its unit.
/// The CSV stays the one definition of the table; this only retypes it.
///
/// # Errors
/// When the CSV does not parse (ragged rows).
pub fn csv_to_parquet(csv: &[u8], settings_json: &str) -> Result<Vec<u8>> {
    let mut r = csv::ReaderBuilder::new().has_headers(true).from_reader(csv);
    let header: Vec<(String, String)> = r
        .headers()
        .context("table header")?
        .iter()
        .map(name_and_unit)
        .collect();
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); header.len()];
    for rec in r.records() {
        let rec = rec.context("table row")?;
        for (col, cell) in cells.iter_mut().zip(rec.iter()) {
            col.push(cell.to_string());
        }
    }
    let columns = cells
        .into_iter()
        .map(|col| {
            let numbers: Option<Vec<Option<f64>>> = col
                .iter()
                .map(|c| {
                    if c.is_empty() {
                        Some(None)
                    } else {
                        c.parse::<f64>().ok().map(Some)
                    }
                })
                .collect();
            match numbers {
                Some(v) => Column::Numbers(v),
                None => Column::Text(
                    col.into_iter()
                        .map(|c| (!c.is_empty()).then_some(c))
                        .collect(),
                ),
            }
        })
        .collect();
    let (names, units): (Vec<String>, Vec<String>) = header.into_iter().unzip();
    table_bytes(&names, &units, columns, settings_json)
}

/// Split a CSV header `name [unit]` into its name and unit (`""` when it
/// has none).
pub fn name_and_unit(header: &str) -> (String, String) {
    match header.strip_suffix(']').and_then(|h| h.rsplit_once(" [")) {
        Some((name, unit)) => (name.to_string(), unit.to_string()),
        None => (header.to_string(), String::new()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::Array;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    /// `bytes` as a file to read (the readers take a file or `bytes::Bytes`).
    fn file(bytes: &[u8], tag: &str) -> std::fs::File {
        let p = std::env::temp_dir().join(format!(
            "trackride-columnar-{tag}-{}.parquet",
            std::process::id()
        ));
        std::fs::write(&p, bytes).unwrap();
        let f = std::fs::File::open(&p).unwrap();
        std::fs::remove_file(&p).unwrap();
        f
    }

    /// Every column of a file as f64, by name.
    type Columns = Vec<(String, Vec<f64>)>;

    /// Read a file back: its schema metadata and every column as f64.
    fn read(bytes: &[u8]) -> (HashMap<String, String>, Columns) {
        let b = ParquetRecordBatchReaderBuilder::try_new(file(bytes, "read")).unwrap();
        let meta = b.schema().metadata().clone();
        let names: Vec<String> = b
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        let mut cols: Vec<(String, Vec<f64>)> =
            names.iter().map(|n| (n.clone(), Vec::new())).collect();
        for batch in b.build().unwrap() {
            let batch = batch.unwrap();
            for (c, col) in cols.iter_mut().enumerate() {
                let a = batch
                    .column(c)
                    .as_any()
                    .downcast_ref::<Float64Array>()
                    .unwrap();
                col.1.extend(a.values().iter());
            }
        }
        (meta, cols)
    }

    #[test]
    fn streamed_rows_read_back_exactly_across_row_groups() {
        let names = vec!["time".to_string(), "x".to_string()];
        let units = vec!["s".to_string(), "m".to_string()];
        let mut w = ParquetRows::new(Vec::new(), &names, &units, "{\"dt_s\":0.001}").unwrap();
        w.rows_per_group = 1000;
        let n = 2_345;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<f64> = t.iter().map(|t| (7.0 * t).sin() * 1e-3 + 1e-300).collect();
        for k in (0..n).step_by(128) {
            let e = (k + 128).min(n);
            w.push(&[&t[k..e], &x[k..e]]).unwrap();
        }
        let bytes = w.finish().unwrap();
        let b = ParquetRecordBatchReaderBuilder::try_new(file(&bytes, "groups")).unwrap();
        assert_eq!(b.metadata().num_row_groups(), 3);
        let (m, cols) = read(&bytes);
        assert_eq!(cols[0], ("time".to_string(), t));
        assert_eq!(cols[1], ("x".to_string(), x));
        assert_eq!(m[UNITS_KEY], r#"{"time":"s","x":"m"}"#);
        assert_eq!(m[SETTINGS_KEY], r#"{"dt_s":0.001}"#);
    }

    #[test]
    fn any_number_of_encoding_threads_writes_the_same_file() {
        let names: Vec<String> = (0..7).map(|c| format!("c{c}")).collect();
        let units = vec!["m".to_string(); names.len()];
        let n = 3_001;
        let cols: Vec<Vec<f64>> = (0..names.len())
            .map(|c| {
                (0..n)
                    .map(|k| ((k * (c + 1)) as f64 * 1e-3).sin())
                    .collect()
            })
            .collect();
        let write = |threads: usize| {
            let mut w = ParquetRows::new(Vec::new(), &names, &units, "{}").unwrap();
            w.rows_per_group = 1000;
            w.threads = threads;
            for k in (0..n).step_by(128) {
                let e = (k + 128).min(n);
                let rows: Vec<&[f64]> = cols.iter().map(|c| &c[k..e]).collect();
                w.push(&rows).unwrap();
            }
            w.finish().unwrap()
        };
        let one = write(1);
        for threads in [2, 3, 7, 16] {
            assert!(write(threads) == one, "{threads} threads");
        }
        let (_, back) = read(&one);
        for (c, (name, v)) in back.into_iter().enumerate() {
            assert_eq!((name, v), (names[c].clone(), cols[c].clone()));
        }
    }

    #[test]
    fn a_table_keeps_text_numbers_and_blanks() {
        let names = vec!["name".to_string(), "value".to_string()];
        let bytes = table_bytes(
            &names,
            &[String::new(), "N".to_string()],
            vec![
                Column::Text(vec![Some("a".into()), None]),
                Column::Numbers(vec![Some(1.5), None]),
            ],
            "{}",
        )
        .unwrap();
        let b = ParquetRecordBatchReaderBuilder::try_new(file(&bytes, "table")).unwrap();
        let batch = b.build().unwrap().next().unwrap().unwrap();
        let v = batch
            .column(1)
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap();
        assert_eq!(v.value(0), 1.5);
        assert!(v.is_null(1));
        let s = batch
            .column(0)
            .as_any()
            .downcast_ref::<StringArray>()
            .unwrap();
        assert_eq!(s.value(0), "a");
        assert!(s.is_null(1));
    }

    #[test]
    fn a_csv_table_is_retyped_column_by_column() {
        let csv = b"name,value [N],note\na,1.5,\nb,,\"x, y\"\n";
        let bytes = csv_to_parquet(csv, "{}").unwrap();
        let b = ParquetRecordBatchReaderBuilder::try_new(file(&bytes, "csv")).unwrap();
        let meta = b.schema().metadata().clone();
        assert_eq!(meta[UNITS_KEY], r#"{"name":"","note":"","value":"N"}"#);
        let batch = b.build().unwrap().next().unwrap().unwrap();
        let names: Vec<&str> = batch
            .schema_ref()
            .fields()
            .iter()
            .map(|f| f.name().as_str())
            .collect();
        assert_eq!(names, ["name", "value", "note"]);
        let v = batch
            .column(1)
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap();
        assert_eq!((v.value(0), v.is_null(1)), (1.5, true));
        let n = batch
            .column(2)
            .as_any()
            .downcast_ref::<StringArray>()
            .unwrap();
        assert_eq!((n.is_null(0), n.value(1)), (true, "x, y"));
    }

    #[test]
    fn headers_split_into_name_and_unit() {
        assert_eq!(
            name_and_unit("accel_hull_cg [m/s^2]"),
            ("accel_hull_cg".into(), "m/s^2".into())
        );
        assert_eq!(
            name_and_unit("psd [(m/s^2)^2/Hz]"),
            ("psd".into(), "(m/s^2)^2/Hz".into())
        );
        assert_eq!(name_and_unit("station"), ("station".into(), String::new()));
    }
}
