//! The robot file's firmware profiles. A profile names every field, or
//! names a `base` profile and only the fields it changes:
//!
//! ```ron
//! profiles: {
//!     "fast": (search_accel: 4370, search_speed: 400, /* … every field */),
//!     "sprint": (base: "fast", fast_sprint_speed: 1950, dropout_guard: 0.05),
//! },
//! ```
//!
//! A profile is read as its base's fields with its own written over them
//! (bases may have bases); what is read is the whole profile, so reports,
//! sweeps (`robot.profiles.sprint.FIELD`) and the written-out robot see
//! every field, and a sweep that sets a base's field leaves the profiles
//! built on it as the file wrote them.

use std::collections::BTreeMap;
use std::ops::Deref;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::robot::FirmwareParams;

/// The key that names a profile's base.
const BASE: &str = "base";

/// The robot file's profiles, by name, each whole (its base's fields
/// resolved).
#[derive(Clone, Debug, PartialEq)]
pub struct Profiles(BTreeMap<String, FirmwareParams>);

impl Deref for Profiles {
    type Target = BTreeMap<String, FirmwareParams>;

    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl<'a> IntoIterator for &'a Profiles {
    type Item = (&'a String, &'a FirmwareParams);
    type IntoIter = std::collections::btree_map::Iter<'a, String, FirmwareParams>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl Serialize for Profiles {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Profiles {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Profiles, D::Error> {
        let written = BTreeMap::<String, ron::Value>::deserialize(d)?;
        resolve(&written).map_err(serde::de::Error::custom)
    }
}

/// Each profile with its base's fields under its own, read as a
/// [`FirmwareParams`]; an error begins "profile `NAME`:" (the robot
/// reader finds that profile's line by it).
fn resolve(written: &BTreeMap<String, ron::Value>) -> Result<Profiles, String> {
    // A base that is not a profile is named at the profile that names it,
    // not at one built on that profile.
    for (name, profile) in written {
        if let ron::Value::Map(map) = profile
            && let Some(ron::Value::String(base)) = map.get(&ron::Value::String(BASE.into()))
            && !written.contains_key(base)
        {
            let names: Vec<&str> = written.keys().map(String::as_str).collect();
            return Err(format!(
                "profile `{name}`: its base `{base}` is not a profile here (expected one of {})",
                names.join(", ")
            ));
        }
    }
    // Bases before the profiles built on them: an error in a base's own
    // fields is named at the base.
    let mut names: Vec<&String> = written.keys().collect();
    names.sort_by_key(|name| bases_of(written, name));
    names
        .into_iter()
        .map(|name| {
            let fields = fields_of(written, name, 0)?;
            Ok((name.clone(), parse(name, &fields)?))
        })
        .collect::<Result<BTreeMap<_, _>, String>>()
        .map(Profiles)
}

/// How many bases profile `name` is built on (at most as many as there
/// are profiles, where bases lead back).
fn bases_of(written: &BTreeMap<String, ron::Value>, name: &str) -> usize {
    let key = ron::Value::String(BASE.into());
    let mut at = name;
    let mut n = 0;
    while n < written.len() {
        match written.get(at) {
            Some(ron::Value::Map(map)) => match map.get(&key) {
                Some(ron::Value::String(base)) => {
                    at = base;
                    n += 1;
                }
                _ => break,
            },
            _ => break,
        }
    }
    n
}

/// The fields of profile `name`, its bases' first, as (field, RON text);
/// `depth` bases deep.
fn fields_of(
    written: &BTreeMap<String, ron::Value>,
    name: &str,
    depth: usize,
) -> Result<BTreeMap<String, String>, String> {
    let err = |what: String| format!("profile `{name}`: {what}");
    let ron::Value::Map(map) = &written[name] else {
        return Err(err("expected a profile's fields in parentheses".into()));
    };
    let mut fields = BTreeMap::new();
    for (key, value) in map.iter() {
        let ron::Value::String(key) = key else {
            return Err(err(format!("expected a field name, got {key:?}")));
        };
        if key == BASE {
            let ron::Value::String(base) = value else {
                return Err(err("expected `base` to name a profile, as a string".into()));
            };
            if depth >= written.len() {
                return Err(err(format!(
                    "its bases lead back to it (`{base}` …): expected a chain of bases that ends"
                )));
            }
            let mut all = fields_of(written, base, depth + 1).map_err(|e| {
                if depth == 0 {
                    err(format!("in its base: {e}"))
                } else {
                    e
                }
            })?;
            all.append(&mut fields);
            fields = all;
        } else {
            fields.insert(
                key.clone(),
                text(value).map_err(|e| err(format!("`{key}`: {e}")))?,
            );
        }
    }
    Ok(fields)
}

/// A field's value as RON text (a value read from JSON's `null`, an
/// absent optional field, is `None`).
fn text(value: &ron::Value) -> Result<String, String> {
    match value {
        ron::Value::Unit => Ok("None".into()),
        v => ron::to_string(v).map_err(|e| e.to_string()),
    }
}

/// Profile `name`'s resolved fields read as a [`FirmwareParams`], as the
/// robot reader reads RON (an optional field may be written bare).
fn parse(name: &str, fields: &BTreeMap<String, String>) -> Result<FirmwareParams, String> {
    let body: Vec<String> = fields.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(&format!("({})", body.join(", ")))
        .map_err(|e| format!("profile `{name}`: {}", e.code))
}
