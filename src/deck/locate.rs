//! Finding where a parameter path is written in the deck text, for error messages.

use super::Location;
use toml_edit::{ImDocument, Item};

/// Location of the key (or nearest enclosing table) named by `path` in `text`, if found.
pub fn locate(text: &str, path: &[&str]) -> Option<Location> {
    let doc = ImDocument::parse(text.to_owned()).ok()?;
    let mut table = doc.as_table() as &dyn toml_edit::TableLike;
    let mut best: Option<std::ops::Range<usize>> = None;
    for (i, key) in path.iter().enumerate() {
        let (k, item) = table.get_key_value(key)?;
        best = k.span().or_else(|| item.span()).or(best);
        if i + 1 == path.len() {
            break;
        }
        match item {
            Item::Table(t) => table = t,
            Item::Value(toml_edit::Value::InlineTable(t)) => table = t,
            Item::Value(toml_edit::Value::Array(a)) => {
                let idx: usize = path.get(i + 1)?.parse().ok()?;
                let v = a.get(idx)?;
                best = v.span().or(best);
                break;
            }
            _ => break,
        }
    }
    best.map(|r| Location::of_offset(text, r.start))
}
