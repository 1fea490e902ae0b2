//! Where things are written in an operator's YAML file, kept at parse time.
//!
//! serde-saphyr's `Spanned<T>` gives the place of a value. An error about a mapping entry is
//! shown at its key (`mass_kg:`, not the number after it), and an entry left out is shown at
//! its parent's key, so a mapping is read as [`Keyed<T>`]: the value, where the mapping
//! starts, and where each of its keys is written. Nothing is re-read afterwards to find a
//! line.

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, DeserializeSeed, Deserializer, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
pub use serde_saphyr::Location;
use serde_saphyr::Spanned;
use std::borrow::Cow;
use std::fmt;
use std::ops::{Deref, DerefMut};

/// A mapping as written: its value, the place of the mapping and of each key written in it.
/// Read by serde-saphyr (its keys are read as `Spanned`); described, compared and written
/// as the value itself (the schema, equality and serialization see only the value: where a
/// value is written does not change what it is). Built in code rather than parsed, every
/// place is unknown ([`Location::UNKNOWN`], line 0).
#[derive(Debug, Clone)]
pub struct Keyed<T> {
    inner: T,
    /// Where the mapping starts: its first key, or its `{`.
    pub at: Location,
    /// Each key written, in file order, with the place of the key.
    keys: Vec<(String, Location)>,
}

impl<T> Keyed<T> {
    /// The value, without its places.
    pub fn into_inner(self) -> T {
        self.inner
    }

    /// The place of `key` when it is written in this mapping.
    pub fn key(&self, key: &str) -> Option<Location> {
        self.keys.iter().find(|(k, _)| k == key).map(|(_, at)| *at)
    }

    /// The place of `key`, else `parent` (the place of this mapping's own key): where an
    /// error about `key` is shown, written or left at its default.
    pub fn key_or(&self, key: &str, parent: Location) -> Location {
        self.key(key).unwrap_or(parent)
    }
}

impl<'de, T: Deserialize<'de>> Keyed<T> {
    /// `T` from the entries of a mapping a hand-written visitor was given, each key's place
    /// noted (the mapping's own place is not known there).
    pub fn from_map<A: MapAccess<'de>>(map: A) -> Result<Keyed<T>, A::Error> {
        let KeysOf(value, keys) = keys_of(map)?;
        Ok(Keyed {
            inner: value,
            at: Location::UNKNOWN,
            keys,
        })
    }
}

impl<T> From<T> for Keyed<T> {
    fn from(value: T) -> Keyed<T> {
        Keyed {
            inner: value,
            at: Location::UNKNOWN,
            keys: Vec::new(),
        }
    }
}

impl<T: Default> Default for Keyed<T> {
    fn default() -> Keyed<T> {
        Keyed::from(T::default())
    }
}

impl<T> Deref for Keyed<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.inner
    }
}

impl<T> DerefMut for Keyed<T> {
    fn deref_mut(&mut self) -> &mut T {
        &mut self.inner
    }
}

impl<'a, T> IntoIterator for &'a Keyed<T>
where
    &'a T: IntoIterator,
{
    type Item = <&'a T as IntoIterator>::Item;
    type IntoIter = <&'a T as IntoIterator>::IntoIter;
    fn into_iter(self) -> Self::IntoIter {
        (&self.inner).into_iter()
    }
}

impl<T: PartialEq> PartialEq for Keyed<T> {
    fn eq(&self, other: &Self) -> bool {
        self.inner == other.inner
    }
}

impl<T: Serialize> Serialize for Keyed<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.inner.serialize(s)
    }
}

impl<T: JsonSchema> JsonSchema for Keyed<T> {
    fn inline_schema() -> bool {
        T::inline_schema()
    }
    fn schema_name() -> Cow<'static, str> {
        T::schema_name()
    }
    fn schema_id() -> Cow<'static, str> {
        T::schema_id()
    }
    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        T::json_schema(g)
    }
}

/// `T` read from a mapping whose keys are read as `Spanned<String>` on the way (their places
/// noted) and handed on as plain strings; the values go to `T` untouched, so their own
/// spans are kept too.
struct KeysOf<T>(T, Vec<(String, Location)>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for KeysOf<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = KeysOf<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<KeysOf<T>, A::Error> {
                keys_of(map)
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

fn keys_of<'de, T: Deserialize<'de>, A: MapAccess<'de>>(map: A) -> Result<KeysOf<T>, A::Error> {
    let mut noted = Noting {
        map,
        keys: Vec::new(),
    };
    let value = T::deserialize(de::value::MapAccessDeserializer::new(&mut noted))?;
    Ok(KeysOf(value, noted.keys))
}

/// A mapping's entries, each key's place noted as it is read.
struct Noting<A> {
    map: A,
    keys: Vec<(String, Location)>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for &mut Noting<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let Some(key) = self.map.next_key::<Spanned<String>>()? else {
            return Ok(None);
        };
        let name = key.value.clone();
        self.keys.push((key.value, key.referenced));
        let d: de::value::StringDeserializer<A::Error> = name.into_deserializer();
        seed.deserialize(d).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }

    fn size_hint(&self) -> Option<usize> {
        self.map.size_hint()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Keyed<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = Spanned::<KeysOf<T>>::deserialize(d)?;
        let KeysOf(value, keys) = s.value;
        Ok(Keyed {
            inner: value,
            at: s.referenced,
            keys,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Map, Value};

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)] // read to check where its keys are
    struct Slot {
        plugin: String,
        #[serde(default)]
        params: Keyed<Map<String, Value>>,
        #[serde(default)]
        depth_m: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Doc {
        a: Keyed<Slot>,
        list: Vec<Keyed<Slot>>,
    }

    fn at(l: Option<Location>) -> (u64, u64) {
        l.map_or((0, 0), |l| (l.line(), l.column()))
    }

    #[test]
    fn keys_mappings_and_items_keep_their_places() {
        let y = "a:\n  plugin: x\n  params: {k: 1, m: 2}\nlist:\n  - plugin: z\n    params:\n      kp: [1, 2]\n  - { plugin: q }\n";
        let d: Keyed<Doc> = serde_saphyr::from_str(y).unwrap();
        assert_eq!(at(d.key("a")), (1, 1));
        assert_eq!(at(d.key("list")), (4, 1));
        assert_eq!(at(Some(d.a.at)), (2, 3));
        assert_eq!(at(d.a.key("params")), (3, 3));
        assert_eq!(at(d.a.params.key("m")), (3, 18));
        assert_eq!(d.a.params["m"], 2);
        assert_eq!(at(Some(d.list[0].at)), (5, 5));
        assert_eq!(at(d.list[0].params.key("kp")), (7, 7));
        assert_eq!(at(Some(d.list[1].at)), (8, 5));
        assert_eq!(d.list[1].key("params"), None);
        // left out: at the parent's key
        let parent = d.a.key("params").unwrap();
        assert_eq!(at(Some(d.a.params.key_or("absent", parent))), (3, 3));
    }

    #[test]
    fn an_unknown_key_is_still_refused_at_the_key() {
        let e = serde_saphyr::from_str::<Keyed<Doc>>("a:\n  plugin: x\n  depht_m: 3\nlist: []\n")
            .unwrap_err();
        let l = e.location().unwrap();
        assert_eq!((l.line(), l.column()), (3, 3), "{e}");
        assert!(e.to_string().contains("unknown field `depht_m`"), "{e}");
    }
}
