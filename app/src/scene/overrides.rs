//! Scene keys set by dotted path on the scene's own TOML text, its layout and comments kept, so
//! that the loader checks the result and points at the same lines: the command line's `--set`,
//! sweep points and the viewer's sliders all go through here.

use super::error::FieldError;
use toml_edit::{DocumentMut, InlineTable, Item, Table, Value};

/// One scene key and its new value.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Dotted key, for example `controller.kp` or `arm.link1.mass`.
    pub key: String,
    value: NewValue,
}

#[derive(Clone, Debug, PartialEq)]
enum NewValue {
    Typed(toml::Value),
    /// As typed on a command line: a TOML value, or else a string.
    Text(String),
}

impl Override {
    /// `key` set to `value`; a number takes the type of the number it replaces (an integer
    /// stays an integer where the value is whole, a float a float).
    pub fn new(key: impl Into<String>, value: impl Into<toml::Value>) -> Self {
        Override {
            key: key.into(),
            value: NewValue::Typed(value.into()),
        }
    }

    /// `key` set to `text` read as a TOML value (`2`, `0.5`, `true`, `"pi/4"`, `[1, 2]`), or as a
    /// string where it is none (`pi/4`) or where the value it replaces is a string.
    pub fn text(key: impl Into<String>, text: impl Into<String>) -> Self {
        Override {
            key: key.into(),
            value: NewValue::Text(text.into()),
        }
    }
}

impl std::fmt::Display for Override {
    /// `key=value`, as [`Override`]'s `FromStr` reads it.
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match &self.value {
            NewValue::Typed(v) => write!(f, "{}={v}", self.key),
            NewValue::Text(t) => write!(f, "{}={t}", self.key),
        }
    }
}

impl std::str::FromStr for Override {
    type Err = String;

    /// `key=value`, the value as for [`Override::text`].
    fn from_str(s: &str) -> Result<Self, String> {
        match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok(Override::text(k.trim(), v.trim())),
            _ => Err(format!(
                "expected `key=value`, got `{}`",
                crate::limits::shown(s)
            )),
        }
    }
}

/// The value at a dotted key, if the document has one there.
pub(crate) fn get(doc: &DocumentMut, key: &str) -> Option<toml::Value> {
    let mut item = doc.as_item();
    for part in key.split('.') {
        item = item.as_table_like()?.get(part)?;
    }
    match item {
        Item::Value(v) => to_toml(v),
        Item::Table(t) => to_toml(&Value::InlineTable(t.clone().into_inline_table())),
        _ => None,
    }
}

fn to_toml(v: &Value) -> Option<toml::Value> {
    let mut v = v.clone();
    v.decor_mut().clear();
    v.to_string().parse().ok()
}

fn to_edit(v: &toml::Value) -> Value {
    v.to_string()
        .parse()
        .expect("a TOML value's text reads back as one")
}

/// The value [`set`] writes for `o` in `doc`: `o`'s, typed as the value it replaces.
pub(crate) fn written(doc: &DocumentMut, o: &Override) -> toml::Value {
    let mut item = Some(doc.as_item());
    for part in o.key.split('.') {
        item = item.and_then(Item::as_table_like).and_then(|t| t.get(part));
    }
    typed(item.and_then(Item::as_value), &o.value)
}

/// Sets `o.key` in `doc`, creating tables on the way. Whether the document still makes a
/// scene is for the loader to say.
pub(crate) fn set(doc: &mut DocumentMut, o: &Override) -> Result<(), FieldError> {
    let mut parts: Vec<&str> = o.key.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    if last.is_empty() || parts.iter().any(|p| p.is_empty()) {
        return Err(FieldError::new(
            &o.key,
            "expected a dotted key like `arm.link1.mass`",
        ));
    }
    let not_table = |n: usize| {
        FieldError::new(
            parts[..n].join("."),
            format!("is a value, not a table, so `{}` cannot be set", o.key),
        )
    };
    let mut item = doc.as_item_mut();
    for (i, part) in parts.iter().enumerate() {
        // An inline table's subtables are inline too.
        let inline = matches!(item, Item::Value(Value::InlineTable(_)));
        let table = item.as_table_like_mut().ok_or_else(|| not_table(i))?;
        item = table.entry(part).or_insert(if inline {
            Item::Value(Value::InlineTable(InlineTable::new()))
        } else {
            Item::Table(Table::new())
        });
    }
    let table = item
        .as_table_like_mut()
        .ok_or_else(|| not_table(parts.len()))?;
    let old = table.get(last).and_then(Item::as_value);
    let mut value = to_edit(&typed(old, &o.value));
    if let Some(old) = old {
        *value.decor_mut() = old.decor().clone();
    }
    match table.get_mut(last) {
        Some(Item::Value(v)) => *v = value,
        _ => {
            table.insert(last, Item::Value(value));
        }
    }
    Ok(())
}

/// The value to write where `old` is.
fn typed(old: Option<&Value>, new: &NewValue) -> toml::Value {
    let value = match new {
        NewValue::Typed(v) => v.clone(),
        NewValue::Text(text) => match (old, text.parse::<toml::Value>()) {
            (Some(Value::String(_)), Ok(v)) if !v.is_str() => toml::Value::String(text.clone()),
            (_, Ok(v)) => v,
            (_, Err(_)) => toml::Value::String(text.clone()),
        },
    };
    match (old, value) {
        (Some(Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (Some(Value::Integer(_)), toml::Value::Float(f))
            if f.fract() == 0.0 && f.abs() < 9.007_199_254_740_992e15 =>
        {
            toml::Value::Integer(f as i64)
        }
        (_, v) => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edit(text: &str, o: Override) -> String {
        let mut doc: DocumentMut = text.parse().unwrap();
        set(&mut doc, &o).unwrap();
        doc.to_string()
    }

    #[test]
    fn values_keep_their_type_and_their_line() {
        let text = "a = 1 # count\n[b]\nx = 2.5\nangle = \"pi/4\"\nc = { d = 1.0 }\n";
        assert_eq!(
            edit(text, Override::new("a", 3.0)),
            text.replace("a = 1 ", "a = 3 ")
        );
        assert_eq!(
            edit(text, Override::new("b.x", 2)),
            text.replace("2.5", "2.0")
        );
        assert_eq!(
            edit(text, Override::text("b.angle", "pi/3")),
            text.replace("pi/4", "pi/3")
        );
        assert_eq!(
            edit(text, Override::text("b.angle", "0.5")),
            text.replace("\"pi/4\"", "\"0.5\"")
        );
        assert_eq!(
            edit(text, Override::new("b.c.d", 2.0)),
            text.replace("d = 1.0", "d = 2.0")
        );
        let added = edit(text, Override::text("b.c.e", "7"));
        assert!(
            added.contains("c = { d = 1.0") && added.contains("e = 7 }"),
            "{added}"
        );
        let created = edit(text, Override::text("e.f", "pi/2"));
        assert!(created.ends_with("[e]\nf = \"pi/2\"\n"), "{created}");
    }

    #[test]
    fn a_value_is_not_a_table() {
        let mut doc: DocumentMut = "a = 1\n".parse().unwrap();
        let e = set(&mut doc, &Override::new("a.b", 1)).unwrap_err();
        assert_eq!(e.key, "a");
        assert!("=3".parse::<Override>().is_err());
        let o: Override = "controller.kp = 5".parse().unwrap();
        assert_eq!(o, Override::text("controller.kp", "5"));
        assert_eq!(o.to_string(), "controller.kp=5");
        assert_eq!(Override::new("seed", 3).to_string(), "seed=3");
    }

    #[test]
    fn get_reads_what_is_there() {
        let doc: DocumentMut = "a = 1\n[b]\nx = \"pi\" # c\n".parse().unwrap();
        assert_eq!(get(&doc, "a"), Some(toml::Value::Integer(1)));
        assert_eq!(get(&doc, "b.x"), Some(toml::Value::String("pi".into())));
        assert_eq!(get(&doc, "b.y"), None);
    }
}
