//! The text form of a summary: a short readable page, everything else in `--json`.
//! Numbers take three significant figures and the unit their key ends with (`_m`, `_s`,
//! `_nm_per_kg`); a map of like records becomes a table; long lists are counted, not
//! printed.

use serde_json::{Map, Value};

/// Unit suffixes of summary keys, longest first, and how they read.
const UNITS: [(&str, &str); 20] = [
    ("_nm_per_kg", "N m/kg"),
    ("_n_per_kg", "N/kg"),
    ("_per_min", "/min"),
    ("_percent", "%"),
    ("_mps", "m/s"),
    ("_rad", "rad"),
    ("_deg", "°"),
    ("_nm", "N m"),
    ("_ns", "N s"),
    ("_mm", "mm"),
    ("_kg", "kg"),
    ("_bw", "body weights"),
    ("_hz", "Hz"),
    ("_j", "J"),
    ("_w", "W"),
    ("_m", "m"),
    ("_s", "s"),
    ("_n", "N"),
    ("_x", "×"),
    ("_rel", "(relative)"),
];

/// Lists longer than this are counted, not printed.
const SHORT_LIST: usize = 6;

/// `key` without its unit suffix, and the unit.
fn split_unit(key: &str) -> (&str, Option<&'static str>) {
    for (suffix, unit) in UNITS {
        if let Some(stem) = key.strip_suffix(suffix)
            && !stem.is_empty()
        {
            return (stem, Some(unit));
        }
    }
    (key, None)
}

/// Three significant figures; integers as they are; exponent form when tiny or huge.
pub fn number(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e9 {
        return format!("{x:.0}");
    }
    let magnitude = x.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return format!("{x:.2e}");
    }
    let decimals = (2.0 - magnitude).max(0.0) as usize;
    format!("{x:.decimals$}")
}

fn scalar(v: &Value) -> Option<String> {
    match v {
        Value::Number(n) => n.as_f64().map(number),
        Value::Bool(b) => Some(b.to_string()),
        Value::String(s) => Some(s.clone()),
        Value::Null => Some("none".into()),
        _ => None,
    }
}

fn list(items: &[Value]) -> String {
    if items.len() > SHORT_LIST {
        return format!("({} values, see --json)", items.len());
    }
    let parts: Vec<String> = items.iter().map(|v| scalar(v).unwrap_or_else(|| compact(v))).collect();
    format!("[{}]", parts.join(", "))
}

fn compact(v: &Value) -> String {
    match v {
        Value::Array(a) => list(a),
        Value::Object(m) if m.values().all(|x| scalar(x).is_some()) && m.len() <= SHORT_LIST => {
            m.iter().map(|(k, x)| format!("{} {}", label(k), scalar(x).unwrap_or_default())).collect::<Vec<_>>().join(", ")
        }
        Value::Object(m) => format!("({} entries, see --json)", m.len()),
        other => scalar(other).unwrap_or_default(),
    }
}

fn label(key: &str) -> String {
    match split_unit(key) {
        (stem, Some(unit)) => format!("{} ({unit})", stem.replace('_', " ")),
        (stem, None) => stem.replace('_', " "),
    }
}

/// A map whose values are all records of scalars as a table, if it is one.
fn table(key: &str, m: &Map<String, Value>) -> Option<String> {
    let rows: Vec<(&String, &Map<String, Value>)> = m.iter().filter_map(|(k, v)| v.as_object().map(|o| (k, o))).collect();
    if rows.len() != m.len() || rows.is_empty() {
        return None;
    }
    let mut columns: Vec<&String> = Vec::new();
    for (_, r) in &rows {
        for (c, v) in r.iter() {
            if scalar(v).is_some() && !columns.contains(&c) {
                columns.push(c);
            }
        }
    }
    if columns.is_empty() || columns.len() > 10 {
        return None;
    }
    let heads: Vec<String> = columns.iter().map(|c| label(c)).collect();
    let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0).max(4);
    let mut out = format!("{}:\n  {:width$}", label(key), "");
    for h in &heads {
        out += &format!("  {h:>12}");
    }
    out.push('\n');
    for (name, r) in rows {
        out += &format!("  {name:width$}");
        for c in &columns {
            out += &format!("  {:>12}", r.get(*c).and_then(scalar).unwrap_or_else(|| "-".into()));
        }
        out.push('\n');
    }
    Some(out)
}

/// The summary `value` (an object) as text; `skip` keys are left out.
pub fn render(value: &Value, skip: &[&str]) -> String {
    let Value::Object(map) = value else { return compact(value) + "\n" };
    let mut lines = String::new();
    let mut tables = String::new();
    for (k, v) in map {
        if skip.contains(&k.as_str()) {
            continue;
        }
        match v {
            Value::Object(m) => match table(k, m) {
                Some(t) => tables += &t,
                None => lines += &format!("{}: {}\n", label(k), compact(v)),
            },
            Value::Array(a) => lines += &format!("{}: {}\n", label(k), list(a)),
            other => lines += &format!("{}: {}\n", label(k), scalar(other).unwrap_or_default()),
        }
    }
    lines + &tables
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_figures_units_and_tables() {
        assert_eq!(number(0.0027634), "0.00276");
        assert_eq!(number(1234.5678), "1235");
        assert_eq!(number(12.345), "12.3");
        assert_eq!(number(3.0), "3");
        assert_eq!(number(6.0715e-6), "6.07e-6");
        let v = serde_json::json!({
            "max_com_tracking_error_m": 0.0027634,
            "fell": false,
            "touchdowns": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
            "joint_torques": { "hip": { "p95_nm_per_kg": 1.4617, "median_nm": 26.03 }, "knee": { "p95_nm_per_kg": 2.04, "median_nm": 51.2 } },
            "scenario": { "command": "walk" }
        });
        let text = render(&v, &["scenario"]);
        assert!(text.contains("max com tracking error (m): 0.00276"), "{text}");
        assert!(text.contains("fell: false") && text.contains("touchdowns: (7 values, see --json)"), "{text}");
        assert!(text.contains("joint torques:") && text.contains("p95 (N m/kg)") && text.contains("1.46"), "{text}");
        assert!(!text.contains("command"), "{text}");
    }
}
