//! The machinery of the scenario schema: field metadata, value checking, and the `section!`
//! macro that declares a section once — its Rust struct, defaults, units, allowed values and
//! documentation all come from that one declaration (one source of truth).

use serde_json::{Map, Value};
use std::fmt;

/// A wrong scenario: which key, and what is wrong with it, in one line.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// Dotted key, e.g. `rail.mass_per_length`.
    pub key: String,
    /// The whole one-line message, naming the key, the value, its unit and what is allowed.
    pub message: String,
}

impl ScenarioError {
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }

    /// `key = value unit: allowed` — the standard form for a value that is not allowed.
    pub fn value(key: &str, value: &str, unit: &str, allowed: &str) -> Self {
        let unit = if unit.is_empty() || unit == "-" {
            String::new()
        } else {
            format!(" {unit}")
        };
        Self::new(key, format!("{key} = {value}{unit}: {allowed}"))
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ScenarioError {}

/// What values a field may take. Every number must also be finite.
#[derive(Clone, Copy, Debug)]
pub enum Allowed {
    /// Strictly positive.
    Positive,
    /// Zero or positive.
    NonNegative,
    /// Any finite number.
    Finite,
    /// Inside a closed interval.
    Range(f64, f64),
    /// Inside a half-open interval `[lo, hi)`.
    RangeOpen(f64, f64),
    /// An integer in a closed interval.
    Count(usize, usize),
    /// One of these words.
    Choice(&'static [&'static str]),
    /// `true` or `false`.
    Flag,
    /// Any text (file path, label).
    Text,
}

impl Allowed {
    /// The rule in words, as printed in error messages and in the TOML comments.
    pub fn describe(&self) -> String {
        match *self {
            Allowed::Positive => "must be > 0".into(),
            Allowed::NonNegative => "must be >= 0".into(),
            Allowed::Finite => "must be a finite number".into(),
            Allowed::Range(lo, hi) => format!("must be between {lo} and {hi}"),
            Allowed::RangeOpen(lo, hi) => format!("must be >= {lo} and < {hi}"),
            Allowed::Count(lo, hi) => format!("must be an integer from {lo} to {hi}"),
            Allowed::Choice(c) => format!("must be one of {}", quoted_list(c)),
            Allowed::Flag => "must be true or false".into(),
            Allowed::Text => "must be a text string".into(),
        }
    }

    fn admits(&self, x: f64) -> bool {
        x.is_finite()
            && match *self {
                Allowed::Positive => x > 0.0,
                Allowed::NonNegative => x >= 0.0,
                Allowed::Range(lo, hi) => (lo..=hi).contains(&x),
                Allowed::RangeOpen(lo, hi) => x >= lo && x < hi,
                _ => true,
            }
    }
}

/// A number as users write it: plain for ordinary magnitudes, `7.8e7` / `1e-7` otherwise.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A number with six significant digits and no trailing zeros, as C's and Python's `%g`.
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let sci = format!("{x:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap();
    let exp: i32 = exp.parse().unwrap();
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (-4..6).contains(&exp) {
        trim(format!("{x:.*}", (5 - exp) as usize))
    } else {
        let m = trim(mantissa.to_string());
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{m}e{sign}{:02}", exp.abs())
    }
}

fn quoted_list(c: &[&str]) -> String {
    c.iter()
        .map(|s| format!("\"{s}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The type of a field's value, as declared in the schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Number,
    Integer,
    Boolean,
    Text,
}

impl Kind {
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Number => "number",
            Kind::Integer => "integer",
            Kind::Boolean => "boolean",
            Kind::Text => "string",
        }
    }
}

/// Everything the schema knows of one field; exported to Python for the printed TOML and the
/// parameter table of `docs/model.md`.
#[derive(Clone, Debug)]
pub struct FieldMeta {
    pub name: &'static str,
    pub kind: Kind,
    pub unit: &'static str,
    pub allowed: Allowed,
    /// The paper's symbol (LaTeX-free), e.g. `K_rz`.
    pub symbol: &'static str,
    pub doc: &'static str,
    pub default: Value,
}

impl FieldMeta {
    pub fn to_json(&self) -> Value {
        serde_json::json!({
            "name": self.name,
            "kind": self.kind.name(),
            "unit": self.unit,
            "allowed": self.allowed.describe(),
            "symbol": self.symbol,
            "doc": self.doc.trim(),
            "default": self.default,
        })
    }
}

/// A Rust type that a scenario field can have.
pub trait FieldValue: Sized {
    const KIND: Kind;
    fn from_json(key: &str, v: &Value, meta: &FieldMeta) -> Result<Self, ScenarioError>;
    fn to_json(&self) -> Value;
}

fn shown(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        other => other.to_string(),
    }
}

fn wrong_type(key: &str, v: &Value, meta: &FieldMeta) -> ScenarioError {
    let unit = if meta.unit.is_empty() || meta.unit == "-" {
        String::new()
    } else {
        format!(" in {}", meta.unit)
    };
    ScenarioError::new(
        key,
        format!(
            "{key} = {}: wrong type, expected {} {}{unit} ({})",
            shown(v),
            if meta.kind.name().starts_with(['a', 'e', 'i', 'o', 'u']) {
                "an"
            } else {
                "a"
            },
            meta.kind.name(),
            meta.allowed.describe()
        ),
    )
}

impl FieldValue for f64 {
    const KIND: Kind = Kind::Number;
    fn from_json(key: &str, v: &Value, meta: &FieldMeta) -> Result<Self, ScenarioError> {
        // Python turns TOML's nan/inf into the strings below, since JSON has no such numbers.
        let x = match v {
            Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
            Value::String(s) if s == "nan" || s == "inf" || s == "-inf" => {
                return Err(ScenarioError::value(
                    key,
                    s,
                    meta.unit,
                    &meta.allowed.describe(),
                ));
            }
            _ => return Err(wrong_type(key, v, meta)),
        };
        if meta.allowed.admits(x) {
            Ok(x)
        } else {
            Err(ScenarioError::value(
                key,
                &fmt_num(x),
                meta.unit,
                &meta.allowed.describe(),
            ))
        }
    }
    fn to_json(&self) -> Value {
        serde_json::json!(*self)
    }
}

impl FieldValue for usize {
    const KIND: Kind = Kind::Integer;
    fn from_json(key: &str, v: &Value, meta: &FieldMeta) -> Result<Self, ScenarioError> {
        let n = match v {
            Value::Number(n) if n.is_i64() || n.is_u64() => n.as_i64().unwrap_or(i64::MAX),
            _ => return Err(wrong_type(key, v, meta)),
        };
        if let Allowed::Count(lo, hi) = meta.allowed {
            if n < lo as i64 || n > hi as i64 {
                return Err(ScenarioError::value(
                    key,
                    &n.to_string(),
                    meta.unit,
                    &meta.allowed.describe(),
                ));
            }
        }
        if n < 0 {
            return Err(ScenarioError::value(
                key,
                &n.to_string(),
                meta.unit,
                "must be >= 0",
            ));
        }
        Ok(n as usize)
    }
    fn to_json(&self) -> Value {
        serde_json::json!(*self)
    }
}

impl FieldValue for bool {
    const KIND: Kind = Kind::Boolean;
    fn from_json(key: &str, v: &Value, meta: &FieldMeta) -> Result<Self, ScenarioError> {
        v.as_bool().ok_or_else(|| wrong_type(key, v, meta))
    }
    fn to_json(&self) -> Value {
        serde_json::json!(*self)
    }
}

impl FieldValue for String {
    const KIND: Kind = Kind::Text;
    fn from_json(key: &str, v: &Value, meta: &FieldMeta) -> Result<Self, ScenarioError> {
        let s = v.as_str().ok_or_else(|| wrong_type(key, v, meta))?;
        if let Allowed::Choice(c) = meta.allowed {
            if !c.contains(&s) {
                return Err(ScenarioError::value(
                    key,
                    &format!("\"{s}\""),
                    meta.unit,
                    &meta.allowed.describe(),
                ));
            }
        }
        Ok(s.to_string())
    }
    fn to_json(&self) -> Value {
        serde_json::json!(self)
    }
}

/// The closest of `candidates` to `word` (Levenshtein distance at most 3), to suggest for a typo.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (levenshtein(word, c), c))
        .filter(|(d, c)| *d <= 3.min(c.len() / 2 + 1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb {
                prev
            } else {
                1 + prev.min(row[j]).min(row[j + 1])
            };
            prev = cur;
        }
    }
    row[b.len()]
}

/// Rejects keys of `map` that are not in `allowed`, with a suggestion for a likely typo.
pub fn reject_unknown(
    prefix: &str,
    map: &Map<String, Value>,
    allowed: &[&'static str],
) -> Result<(), ScenarioError> {
    for k in map.keys() {
        if !allowed.contains(&k.as_str()) {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            let hint = match closest(k, allowed.iter().copied()) {
                Some(c) => format!("did you mean \"{c}\"?"),
                None => format!("allowed here: {}", allowed.join(", ")),
            };
            return Err(ScenarioError::new(
                &key,
                format!("{key}: unknown key ({hint})"),
            ));
        }
    }
    Ok(())
}

/// Declares one section of the scenario: a struct whose fields carry type, default, unit,
/// allowed values, the paper's symbol and a doc line.
macro_rules! section {
    (
        $(#[doc = $sdoc:literal])*
        $Name:ident, $key:literal {
            $(
                $(#[doc = $fdoc:literal])+
                $field:ident : $ty:ty = $default:expr, $unit:literal, $allowed:expr, $symbol:literal;
            )*
        }
    ) => {
        $(#[doc = $sdoc])*
        #[derive(Clone, Debug, PartialEq)]
        pub struct $Name {
            $( $(#[doc = $fdoc])+ #[doc = concat!("Unit: ", $unit, ".")] pub $field: $ty, )*
        }

        impl Default for $Name {
            fn default() -> Self {
                Self { $( $field: $default, )* }
            }
        }

        impl $Name {
            /// The section's key in the TOML file.
            pub const KEY: &'static str = $key;
            /// The section's description.
            pub const DOC: &'static str = concat!($($sdoc),*);
            /// The names of its fields.
            pub const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];

            /// Metadata of every field, in declaration order.
            pub fn fields() -> Vec<$crate::scenario::schema::FieldMeta> {
                let d = Self::default();
                vec![$(
                    $crate::scenario::schema::FieldMeta {
                        name: stringify!($field),
                        kind: <$ty as $crate::scenario::schema::FieldValue>::KIND,
                        unit: $unit,
                        allowed: $allowed,
                        symbol: $symbol,
                        doc: concat!($($fdoc),+),
                        default: $crate::scenario::schema::FieldValue::to_json(&d.$field),
                    },
                )*]
            }

            /// Reads the section from a JSON object holding every field.
            pub fn from_json(
                map: &serde_json::Map<String, serde_json::Value>,
            ) -> Result<Self, $crate::scenario::schema::ScenarioError> {
                use $crate::scenario::schema::{FieldValue, ScenarioError};
                $crate::scenario::schema::reject_unknown($key, map, Self::FIELDS)?;
                let metas = Self::fields();
                let mut it = metas.iter();
                Ok(Self {
                    $( $field: {
                        let meta = it.next().expect("field metadata in declaration order");
                        let key = concat!($key, ".", stringify!($field));
                        let v = map.get(stringify!($field)).ok_or_else(|| {
                            ScenarioError::new(key, format!(
                                "{key}: missing value ({} {}; {}); add it, or start the file with preset = \"jin2006\" to take the preset's",
                                meta.kind.name(), meta.unit, meta.allowed.describe()))
                        })?;
                        <$ty as FieldValue>::from_json(key, v, meta)?
                    }, )*
                })
            }

            /// The section as a JSON object.
            pub fn to_json(&self) -> serde_json::Value {
                let mut m = serde_json::Map::new();
                $( m.insert(
                    stringify!($field).to_string(),
                    $crate::scenario::schema::FieldValue::to_json(&self.$field),
                ); )*
                serde_json::Value::Object(m)
            }
        }
    };
}

pub(crate) use section;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_read_as_python_g() {
        // the reference strings are Python's f"{x:g}"
        for (x, want) in [
            (98.9 + 1.2, "100.1"),
            (0.000123456789, "0.000123457"),
            (1234567.0, "1.23457e+06"),
            (999999.5, "1e+06"),
            (1e-5, "1e-05"),
            (-5.0, "-5"),
            (10.56, "10.56"),
            (8.4, "8.4"),
            (123456.0, "123456"),
            (0.0, "0"),
        ] {
            assert_eq!(fmt_g(x), want, "{x}");
        }
    }
}
