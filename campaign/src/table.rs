//! The results table: one row per run record, sorted by index, as `results.csv` and
//! `results.parquet`.
//!
//! Columns, in this order: `index`, `seed`, each parameter (the campaign's order), `outcome`,
//! `exit`, each metric (sorted by name: `sim_time_s`, `ticks` and the summary's `metrics`), and
//! `wall_time_s` last, so that a comparison of two tables can drop the one column that
//! depends on the machine. A parameter's column is a number when every record's value is
//! one, text when every value is a string, else each value's JSON text.

use crate::record::RunRecord;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::Arc;

pub const CSV: &str = "results.csv";
pub const PARQUET: &str = "results.parquet";

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Unsigned(Vec<u64>),
    Number(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

/// The table, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<(String, Column)>,
}

fn param_column(records: &[&RunRecord], name: &str) -> Column {
    let values: Vec<Option<&Value>> = records.iter().map(|r| r.params.get(name)).collect();
    if values.iter().flatten().all(|v| v.is_number()) {
        Column::Number(values.iter().map(|v| v.and_then(Value::as_f64)).collect())
    } else if values.iter().flatten().all(|v| v.is_string()) {
        Column::Text(
            values
                .iter()
                .map(|v| v.and_then(Value::as_str).map(String::from))
                .collect(),
        )
    } else {
        Column::Text(values.iter().map(|v| v.map(Value::to_string)).collect())
    }
}

impl Table {
    /// The table of `records` (sorted by index) with the parameters `parameters`.
    pub fn new(parameters: &[String], records: &BTreeMap<u64, RunRecord>) -> Result<Table, String> {
        let rows: Vec<&RunRecord> = records.values().collect();
        let metric_names: BTreeSet<&str> = rows
            .iter()
            .flat_map(|r| r.metrics.keys().map(String::as_str))
            .collect();
        for p in parameters {
            if metric_names.contains(p.as_str()) {
                return Err(format!(
                    "parameter `{p}` has the name of a metric column; rename the variation"
                ));
            }
        }
        let mut columns = vec![
            (
                "index".to_string(),
                Column::Unsigned(rows.iter().map(|r| r.index).collect()),
            ),
            (
                "seed".to_string(),
                Column::Unsigned(rows.iter().map(|r| r.seed).collect()),
            ),
        ];
        for p in parameters {
            columns.push((p.clone(), param_column(&rows, p)));
        }
        columns.push((
            "outcome".into(),
            Column::Text(rows.iter().map(|r| Some(r.outcome.clone())).collect()),
        ));
        columns.push((
            "exit".into(),
            Column::Text(rows.iter().map(|r| r.exit.clone()).collect()),
        ));
        for m in metric_names {
            columns.push((
                m.to_string(),
                Column::Number(
                    rows.iter()
                        .map(|r| r.metrics.get(m).copied().flatten())
                        .collect(),
                ),
            ));
        }
        columns.push((
            "wall_time_s".into(),
            Column::Number(rows.iter().map(|r| Some(r.wall_time_s)).collect()),
        ));
        Ok(Table { columns })
    }

    pub fn rows(&self) -> usize {
        match self.columns.first() {
            Some((_, Column::Unsigned(v))) => v.len(),
            _ => 0,
        }
    }

    /// The CSV text: a header, then one line per run; numbers in Rust's shortest round-trip
    /// form, an absent value empty.
    pub fn csv(&self) -> Result<Vec<u8>, String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.columns.iter().map(|(n, _)| n.as_str()))
            .map_err(|e| e.to_string())?;
        for i in 0..self.rows() {
            let row: Vec<String> = self
                .columns
                .iter()
                .map(|(_, c)| match c {
                    Column::Unsigned(v) => v[i].to_string(),
                    Column::Number(v) => v[i].map(|x| format!("{x}")).unwrap_or_default(),
                    Column::Text(v) => v[i].clone().unwrap_or_default(),
                })
                .collect();
            w.write_record(&row).map_err(|e| e.to_string())?;
        }
        w.into_inner().map_err(|e| e.to_string())
    }

    /// The table as one Arrow record batch: `UInt64` for index and seed, `Float64` for
    /// numbers, `Utf8` for text; absent values are nulls.
    pub fn batch(&self) -> Result<RecordBatch, String> {
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for (name, c) in &self.columns {
            let (t, a): (DataType, ArrayRef) = match c {
                Column::Unsigned(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v.clone()))),
                Column::Number(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
                Column::Text(v) => (DataType::Utf8, Arc::new(StringArray::from(v.clone()))),
            };
            fields.push(Field::new(name, t, !matches!(c, Column::Unsigned(_))));
            arrays.push(a);
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| e.to_string())
    }

    /// The Parquet file's bytes (Arrow writer, one row group, no compression).
    pub fn parquet(&self) -> Result<Vec<u8>, String> {
        let batch = self.batch()?;
        let mut buf = Vec::new();
        let mut w = parquet::arrow::ArrowWriter::try_new(&mut buf, batch.schema(), None)
            .map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map_err(|e| e.to_string())?;
        Ok(buf)
    }

    /// Writes `results.csv` and `results.parquet` into `out`, each atomically.
    pub fn write(&self, out: &Path) -> Result<(), String> {
        let csv = self.csv()?;
        let pq = self.parquet()?;
        crate::record::write_atomic(&out.join(CSV), &csv)
            .map_err(|e| format!("{}: {e}", out.join(CSV).display()))?;
        crate::record::write_atomic(&out.join(PARQUET), &pq)
            .map_err(|e| format!("{}: {e}", out.join(PARQUET).display()))
    }
}
