//! `--set PATH=VALUE` overrides, applied to the deck text before it is parsed, so an override
//! is validated exactly like a value written in the deck.

use super::DeckError;
use toml_edit::{DocumentMut, Item, Table, Value};

/// Apply `PATH=VALUE` overrides to deck text; returns the new text. VALUE is parsed as a TOML
/// value (`1.5`, `true`, `[1, 2]`, `"text"`); if it does not parse, it is taken as a string.
pub fn apply(text: &str, overrides: &[String]) -> Result<String, DeckError> {
    if overrides.is_empty() {
        return Ok(text.to_owned());
    }
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| DeckError::Override {
        text: overrides.join(" "),
        reason: format!("the deck is not valid TOML: {}", e.message()),
    })?;
    for ov in overrides {
        let err = |reason: String| DeckError::Override { text: ov.clone(), reason };
        let (path, value) = ov.split_once('=').ok_or_else(|| err("expected PATH=VALUE".into()))?;
        let keys: Vec<&str> = path.trim().split('.').map(str::trim).collect();
        if keys.iter().any(|k| k.is_empty()) {
            return Err(err(format!("empty component in path `{path}`")));
        }
        let value = parse_value(value.trim());
        let (last, parents) = keys.split_last().expect("split yields at least one component");
        let mut table: &mut Table = doc.as_table_mut();
        for (i, k) in parents.iter().enumerate() {
            let entry = table.entry(k).or_insert_with(|| {
                let mut t = Table::new();
                t.set_implicit(true);
                Item::Table(t)
            });
            if let Some(inline) = entry.as_inline_table().cloned() {
                *entry = Item::Table(inline.into_table());
            }
            table = entry
                .as_table_mut()
                .ok_or_else(|| err(format!("`{}` is a value, not a table", keys[..=i].join("."))))?;
        }
        table.insert(last, Item::Value(value));
    }
    Ok(doc.to_string())
}

/// The number written at dotted `path` in deck text (tables and inline tables), if any.
pub fn read_number(text: &str, path: &str) -> Option<f64> {
    let doc: DocumentMut = text.parse().ok()?;
    let mut item: &Item = doc.as_item();
    for k in path.split('.').map(str::trim) {
        item = item.get(k)?;
    }
    match item.as_value()? {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

fn parse_value(s: &str) -> Value {
    s.parse::<Value>().unwrap_or_else(|_| Value::from(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_existing_and_new_keys() {
        let t = "[phase.20]\nprint_interval_s = 10\n";
        let out = apply(t, &["phase.20.print_interval_s=1".into(), "phase.30.drag=true".into()]).unwrap();
        let v: toml::Table = out.parse().unwrap();
        assert_eq!(v["phase"]["20"]["print_interval_s"].as_integer(), Some(1));
        assert_eq!(v["phase"]["30"]["drag"].as_bool(), Some(true));
    }

    #[test]
    fn inline_tables_become_addressable() {
        let t = "[vehicle.s]\ninitial = { pad = { lat_deg = 1.0, lon_deg = 2.0, azimuth_deg = 90.0 } }\n";
        let out = apply(t, &["vehicle.s.initial.pad.lat_deg=28.5".into()]).unwrap();
        let v: toml::Table = out.parse().unwrap();
        assert_eq!(v["vehicle"]["s"]["initial"]["pad"]["lat_deg"].as_float(), Some(28.5));
    }

    #[test]
    fn reads_numbers_in_tables_and_inline_tables() {
        let t = "[phase.20]\nstep_s = 10\nsteering = { law = \"x\", pitch_deg = 12.5 }\n";
        assert_eq!(read_number(t, "phase.20.step_s"), Some(10.0));
        assert_eq!(read_number(t, "phase.20.steering.pitch_deg"), Some(12.5));
        assert_eq!(read_number(t, "phase.20.steering.law"), None);
        assert_eq!(read_number(t, "phase.30.step_s"), None);
    }

    #[test]
    fn rejects_malformed() {
        assert!(apply("a = 1", &["novalue".into()]).is_err());
        assert!(apply("a = 1", &["a.b=2".into()]).is_err());
        assert!(apply("a = 1", &["x..y=2".into()]).is_err());
    }
}
