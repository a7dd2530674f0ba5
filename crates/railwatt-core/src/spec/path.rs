//! Field paths into documents (`vehicle.mass_t`, `rows[3].speed_limit_kmh`): the one setter that
//! `--set`, scenario fields and sweep axes all go through.

use serde_json::Value;

/// Sets `path` (keys separated by dots, list elements as `[i]`) in a JSON document. A missing or
/// null key on the way becomes an empty mapping; the last key may be new.
pub fn set_path(doc: &mut Value, path: &str, value: Value) -> std::result::Result<(), String> {
    let tokens = tokens(path)?;
    let Some((last, head)) = tokens.split_last() else {
        return Err("an empty path".into());
    };
    let mut node = doc;
    for t in head {
        node = match t {
            Token::Index(j) => match node {
                Value::Array(a) if *j < a.len() => &mut a[*j],
                _ => return Err(format!("no element [{j}] here")),
            },
            Token::Key(k) => match node {
                Value::Object(m) => {
                    let child = m.entry(k.clone()).or_insert(Value::Null);
                    if child.is_null() {
                        *child = Value::Object(Default::default());
                    }
                    child
                }
                _ => return Err(format!("'{k}' is not a field here")),
            },
        };
    }
    match (last, node) {
        (Token::Index(j), Value::Array(a)) if *j < a.len() => a[*j] = value,
        (Token::Index(j), _) => return Err(format!("no element [{j}] here")),
        (Token::Key(k), Value::Object(m)) => {
            m.insert(k.clone(), value);
        }
        (Token::Key(k), _) => return Err(format!("'{k}' is not a field here")),
    }
    Ok(())
}

/// The node at `path`, if there is one.
pub fn get_path_mut<'a>(doc: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    let mut node = doc;
    for t in tokens(path).ok()? {
        node = match (t, node) {
            (Token::Index(j), Value::Array(a)) => a.get_mut(j)?,
            (Token::Key(k), Value::Object(m)) => m.get_mut(&k)?,
            _ => return None,
        };
    }
    Some(node)
}

/// Removes the field at `path` from its mapping; false when it is not a field of a mapping.
pub fn remove_path(doc: &mut Value, path: &str) -> bool {
    let Some((parent, key)) = split_last_key(path) else { return false };
    let node = if parent.is_empty() { Some(doc) } else { get_path_mut(doc, parent) };
    match node {
        Some(Value::Object(m)) => m.remove(key).is_some(),
        _ => false,
    }
}

/// `a.b[2].c` -> (`a.b[2]`, `c`); None when the path does not end with a key.
pub fn split_last_key(path: &str) -> Option<(&str, &str)> {
    if path.ends_with(']') || path.is_empty() {
        return None;
    }
    Some(match path.rfind(['.', ']']) {
        Some(i) if path.as_bytes()[i] == b'.' => (&path[..i], &path[i + 1..]),
        Some(i) => (&path[..=i], &path[i + 1..]),
        None => ("", path),
    })
}

/// `a` joined to `b` as a path (`a.b`, or `b` alone, or `a[3]` when `b` is an index).
pub fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ if b.starts_with('[') => format!("{a}{b}"),
        _ => format!("{a}.{b}"),
    }
}

/// Whether `path` is `prefix` or a field below it.
pub fn is_within(path: &str, prefix: &str) -> bool {
    prefix.is_empty() || path == prefix || (path.len() > prefix.len() && path.starts_with(prefix) && matches!(path.as_bytes()[prefix.len()], b'.' | b'['))
}

enum Token {
    Key(String),
    Index(usize),
}

fn tokens(path: &str) -> std::result::Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('.') {
            rest = r;
        } else if let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').ok_or_else(|| format!("'[' without ']' in '{path}'"))?;
            let j = r[..end].parse::<usize>().map_err(|_| format!("'[{}]' is not a list index", &r[..end]))?;
            out.push(Token::Index(j));
            rest = &r[end + 1..];
        } else {
            let end = rest.find(['.', '[', ']']).unwrap_or(rest.len());
            if end == 0 {
                return Err(format!("']' without '[' in '{path}'"));
            }
            out.push(Token::Key(rest[..end].to_string()));
            rest = &rest[end..];
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn set_path_sets_keys_and_elements() {
        let mut d = json!({"vehicle": {"mass_t": 122}, "rows": [{"v": 1}, {"v": 2}], "none": null});
        set_path(&mut d, "vehicle.mass_t", json!(140)).unwrap();
        set_path(&mut d, "rows[1].v", json!(5)).unwrap();
        set_path(&mut d, "new.deep.key", json!("x")).unwrap();
        set_path(&mut d, "none.k", json!(1)).unwrap();
        assert_eq!(d, json!({"vehicle": {"mass_t": 140}, "rows": [{"v": 1}, {"v": 5}], "new": {"deep": {"key": "x"}}, "none": {"k": 1}}));
    }

    #[test]
    fn set_path_names_what_is_wrong() {
        let mut d = json!({"rows": [{"v": 1}], "x": 3});
        assert_eq!(set_path(&mut d, "rows[4].v", json!(0)).unwrap_err(), "no element [4] here");
        assert_eq!(set_path(&mut d, "x.y", json!(0)).unwrap_err(), "'y' is not a field here");
        assert_eq!(set_path(&mut d, "rows.v", json!(0)).unwrap_err(), "'v' is not a field here");
        assert!(set_path(&mut d, "rows[a]", json!(0)).unwrap_err().contains("not a list index"));
        assert!(set_path(&mut d, "rows[0", json!(0)).unwrap_err().contains("without ']'"));
        assert!(set_path(&mut d, "", json!(0)).is_err());
    }
}

#[cfg(test)]
mod more_tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn paths_split_join_and_contain() {
        assert_eq!(split_last_key("a.b[2].c"), Some(("a.b[2]", "c")));
        assert_eq!(split_last_key("c"), Some(("", "c")));
        assert_eq!(split_last_key("a[2]"), None);
        assert_eq!(join("a", "[1]"), "a[1]");
        assert_eq!(join("", "x"), "x");
        assert!(is_within("vehicle.mass_t", "vehicle") && is_within("rows[3].v", "rows") && !is_within("vehicles", "vehicle"));
        let mut d = json!({"a": {"b": [1, {"c": 2}]}});
        assert_eq!(get_path_mut(&mut d, "a.b[1].c"), Some(&mut json!(2)));
        assert!(remove_path(&mut d, "a.b[1].c") && !remove_path(&mut d, "a.b[0]"));
        assert_eq!(d, json!({"a": {"b": [1, {}]}}));
    }
}
