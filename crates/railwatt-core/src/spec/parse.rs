//! JSON documents into spec structs, with every problem in railwatt's words: the field's path, what
//! is wrong with it and, for a misspelt key or choice, the closest valid one.

use super::path::{get_path_mut, join, remove_path, set_path, split_last_key};
use super::tagged;
use crate::error::{Error, Result, SpecIssue};
use serde::de::DeserializeOwned;
use serde_json::{json, Value};

/// Parses JSON text into a spec struct; the first problem is reported with the path of the field
/// and the document it belongs to. [`parse_all`] finds every one.
pub fn from_json<T: DeserializeOwned>(doc: &str, json: &str) -> Result<T> {
    // the plain parse is the quick one; only a failed one is parsed again for the field's path
    serde_json::from_str(json).or_else(|_| {
        let value: Value = serde_json::from_str(json).map_err(|e| Error::spec(doc, "", format!("not valid JSON: {}", strip_position(&e.to_string()))))?;
        from_value(doc, &value)
    })
}

/// As [`from_json`], from a parsed JSON value.
pub fn from_value<T: DeserializeOwned>(doc: &str, value: &Value) -> Result<T> {
    T::deserialize(value).map_err(|e| match first_issue::<T>(doc, value) {
        Some((issue, _)) => Error::Spec(vec![issue]),
        None => Error::spec(doc, "", e.to_string()),
    })
}

/// A document parsed with every structural problem found (unknown keys, wrong types, missing
/// fields), not only the first: each problem is set aside (an unknown key removed, a wrong or
/// missing value replaced by a stand-in) and the document parsed again. `value` is the document
/// with its stand-ins, so that the values that were given can still be checked; `stand_ins` are
/// the paths whose values were not given, whose checks mean nothing.
pub struct Parsed<T> {
    pub value: Option<T>,
    pub issues: Vec<SpecIssue>,
    pub stand_ins: Vec<String>,
    /// The document with other stand-ins, to tell the checks about given values from those about
    /// stand-ins (see [`Parsed::value_issues`]).
    other: Option<T>,
}

impl<T> Parsed<T> {
    /// The problems of the values that were given: `check` run on the document, without those at
    /// a stand-in's path and those that change with the stand-ins (a check relating a given value
    /// to a missing one).
    pub fn value_issues(&self, doc: &str, check: impl Fn(&T, &mut crate::error::Issues)) -> Vec<SpecIssue> {
        let run = |t: &T| {
            let mut is = crate::error::Issues::new(doc);
            check(t, &mut is);
            is.list
        };
        let Some(t) = &self.value else { return Vec::new() };
        let found = run(t);
        if self.stand_ins.is_empty() {
            return found;
        }
        let other = self.other.as_ref().map(run).unwrap_or_default();
        found.into_iter().filter(|i| other.contains(i) && !self.stand_ins.iter().any(|s| super::path::is_within(&i.path, s))).collect()
    }
}

/// Parses `value` as a `T`, collecting every structural problem (see [`Parsed`]).
pub fn parse_all<T: DeserializeOwned>(doc: &str, value: &Value) -> Parsed<T> {
    if let Ok(t) = T::deserialize(value) {
        return Parsed { value: Some(t), issues: Vec::new(), stand_ins: Vec::new(), other: None };
    }
    let mut v = value.clone();
    let mut issues: Vec<SpecIssue> = Vec::new();
    let mut stand_ins: Vec<String> = Vec::new();
    // each round sets one problem aside; a document has far fewer than this
    for _ in 0..200 {
        let Some((issue, raw)) = first_issue::<T>(doc, &v) else {
            let value = T::deserialize(&v).ok();
            // the same stand-ins, with other numbers
            let mut w = v.clone();
            for s in &stand_ins {
                if let Some(n) = get_path_mut(&mut w, s.as_str()).filter(|n| n.is_number()) {
                    *n = match n.as_u64() {
                        Some(u) => json!(u * 1000 + 7),
                        None => json!(n.as_f64().unwrap_or(1.0) * 1000.0 + 7.0),
                    };
                }
            }
            let other = T::deserialize(&w).ok();
            return Parsed { value, issues, stand_ins, other };
        };
        if issues.iter().any(|i| i.path == issue.path && i.message == issue.message) {
            break; // no progress: the rest would repeat it
        }
        let fixed = set_aside::<T>(&mut v, &issue.path, &raw);
        // a problem inside a stand-in follows from it: set it aside without a word
        if !stand_ins.iter().any(|s: &String| super::path::is_within(&issue.path, s)) {
            issues.push(issue.clone());
        }
        match fixed {
            Some(SetAside::StandIn) => stand_ins.push(issue.path),
            Some(SetAside::Removed) => {}
            None => break,
        }
    }
    Parsed { value: None, issues, stand_ins, other: None }
}

enum SetAside {
    Removed,
    StandIn,
}

/// Values tried in place of a wrong or missing one, until the document parses past it.
fn stand_ins() -> [Value; 8] {
    [json!(1.0), json!(1), json!(false), json!(""), json!([]), json!({}), json!("auto"), Value::Null]
}

fn set_aside<T: DeserializeOwned>(v: &mut Value, path: &str, raw: &str) -> Option<SetAside> {
    if raw.starts_with("unknown field") {
        return remove_path(v, path).then_some(SetAside::Removed);
    }
    // a wrong value, or a missing one (`path` then names the missing field): the first stand-in
    // that moves the parse past this field (a mapping may only move it into the field)
    let original = get_path_mut(v, path).map(|n| n.clone());
    // an unknown choice: the choices serde names come first
    let choices = raw.strip_prefix("unknown variant `").and_then(|r| r.split_once('`')).map(|(_, tail)| backticked(tail)).unwrap_or_default();
    for candidate in choices.into_iter().take(1).map(Value::from).chain(stand_ins()) {
        if set_path(v, path, candidate).is_err() {
            break;
        }
        match first_issue::<T>("", v) {
            Some((i, _)) if i.path == path => {}
            _ => return Some(SetAside::StandIn),
        }
    }
    // no stand-in fits: leave the field out if it may be left out, else take out the whole entry
    // if it sits in a mapping (a component of an unknown kind, say)
    remove_path(v, path);
    match first_issue::<T>("", v) {
        Some((i, m)) if i.path == path && m.starts_with("missing field") => {}
        _ if original.is_some() => return Some(SetAside::StandIn),
        _ => {}
    }
    if let Some(o) = original {
        let _ = set_path(v, path, o);
    }
    let (parent, _) = split_last_key(path)?;
    (!parent.is_empty() && remove_path(v, parent)).then_some(SetAside::Removed)
}

/// The first problem of a document as an issue in railwatt's words, and serde's message.
fn first_issue<T: DeserializeOwned>(doc: &str, value: &Value) -> Option<(SpecIssue, String)> {
    let e = serde_path_to_error::deserialize::<_, T>(value).err()?;
    let path = e.path().to_string();
    let mut path = if path == "." { String::new() } else { path };
    let mut raw = strip_position(&e.inner().to_string()).to_string();
    if let Some((inner, m)) = tagged::split(&raw) {
        path = join(&path, inner);
        raw = m.to_string();
    }
    let (path, message) = words(&path, &raw);
    Some((SpecIssue::new(doc, path, message), raw))
}

/// serde_json appends " at line L column C", which refers to the JSON text we were handed, not to
/// the user's file: drop it.
fn strip_position(msg: &str) -> &str {
    match msg.rfind(" at line ") {
        Some(i) => &msg[..i],
        None => msg,
    }
}

/// serde's message as railwatt says it, with the path it belongs to (a missing field's own path).
fn words(path: &str, raw: &str) -> (String, String) {
    if let Some(rest) = raw.strip_prefix("missing field `") {
        let (field, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let tail = tail.trim();
        let extra = if tail.is_empty() { String::new() } else { format!(" {tail}") };
        return (join(path, field), format!("required field '{field}' is missing{extra}"));
    }
    if let Some(rest) = raw.strip_prefix("unknown field `") {
        let (key, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let known = backticked(tail);
        let at = if path.ends_with(key) { path.to_string() } else { join(path, key) };
        return (at, format!("unknown key '{key}'{}", hint(key, &known)));
    }
    if let Some(rest) = raw.strip_prefix("unknown variant `") {
        let (given, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let known = backticked(tail);
        let m = format!("'{given}' is not one of: {}{}", known.join(", "), hint(given, &known).replace(" (did", "; did").replace("?)", "?"));
        return (path.to_string(), m);
    }
    if let Some(rest) = raw.strip_prefix("invalid type: ") {
        if let Some((found, expected)) = rest.split_once(", expected ") {
            return (path.to_string(), wrong_type(found, expected));
        }
    }
    if raw.starts_with("data did not match any variant of untagged enum") {
        return (path.to_string(), "not a valid value here".to_string());
    }
    (path.to_string(), raw.to_string())
}

fn wrong_type(found: &str, expected: &str) -> String {
    let shown = match found.split_once(' ') {
        Some(("string", s)) => format!("'{}'", s.trim_matches('"')),
        Some(("integer" | "boolean", s)) | Some(("floating", s)) => s.trim_start_matches("point ").trim_matches('`').to_string(),
        _ => match found {
            "sequence" => "a list".to_string(),
            "map" => "a mapping".to_string(),
            "null" | "unit value" => "an empty value".to_string(),
            other => other.to_string(),
        },
    };
    match expected {
        "f64" | "f32" => format!("{shown} is not a number"),
        "usize" | "u64" | "u32" | "u8" | "i64" | "i32" => format!("{shown} is not a whole number"),
        "a boolean" => format!("{shown} is not true or false"),
        "a string" => format!("expected text, found {shown}"),
        "a sequence" => format!("expected a list, found {shown}"),
        e if e.starts_with("struct") || e.starts_with("a map") => format!("expected a mapping of fields, found {shown}"),
        e if e.starts_with("a tuple") => format!("expected a list of {}, found {shown}", e.trim_start_matches("a tuple of size ")),
        e => format!("expected {e}, found {shown}"),
    }
}

/// The names between backticks in serde's list of expected names.
fn backticked(s: &str) -> Vec<String> {
    s.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// " (did you mean 'x'?)" for the closest known name, or the known names when none is close.
pub(crate) fn hint(given: &str, known: &[String]) -> String {
    match closest(given, known) {
        Some(k) => format!(" (did you mean '{k}'?)"),
        None if known.is_empty() => String::new(),
        None => format!(" (known: {})", known.join(", ")),
    }
}

/// The known name closest to `given`, if it is close enough to be a typo of it.
pub fn closest<'a>(given: &str, known: &'a [String]) -> Option<&'a str> {
    let g = given.to_lowercase();
    known
        .iter()
        .map(|k| (edit_distance(&g, &k.to_lowercase()), k))
        .filter(|(d, k)| *d <= (k.len().max(given.len()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k.as_str())
}

/// Levenshtein distance with adjacent transpositions counted as one edit.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)] // only parsed
    struct Inner {
        ratio: f64,
        #[serde(default)]
        on: bool,
    }
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)] // only parsed
    struct Doc {
        mass_t: f64,
        length_m: f64,
        gearbox: Inner,
        #[serde(default)]
        list: Vec<Inner>,
    }

    #[test]
    fn every_structural_problem_is_found_in_one_parse() {
        let v = json!({"mas_t": 3, "gearbox": {"ratio": "abc", "on": "yes"}, "list": [{"ratio": 1}, {"ratio": 2, "x": 1}]});
        let p = parse_all::<Doc>("train", &v);
        let got: Vec<String> = p.issues.iter().map(|i| i.to_string()).collect();
        assert_eq!(
            got,
            [
                "train: gearbox.on: 'yes' is not true or false",
                "train: gearbox.ratio: 'abc' is not a number",
                "train: list[1].x: unknown key 'x' (known: ratio, on)",
                "train: mas_t: unknown key 'mas_t' (did you mean 'mass_t'?)",
                "train: mass_t: required field 'mass_t' is missing",
                "train: length_m: required field 'length_m' is missing",
            ],
            "{got:#?}"
        );
        assert!(p.value.is_some());
        assert_eq!(p.stand_ins, ["gearbox.on", "gearbox.ratio", "mass_t", "length_m"]);
    }

    #[test]
    fn a_valid_document_has_no_issue_and_closest_names_typos_only() {
        let p = parse_all::<Doc>("train", &json!({"mass_t": 3, "length_m": 2, "gearbox": {"ratio": 1}}));
        assert!(p.issues.is_empty() && p.value.is_some());
        let known = ["mass_t".to_string(), "length_m".to_string()];
        assert_eq!(closest("mass_T", &known), Some("mass_t"));
        assert_eq!(closest("msas_t", &known), Some("mass_t"));
        assert_eq!(closest("colour", &known), None);
    }
}
