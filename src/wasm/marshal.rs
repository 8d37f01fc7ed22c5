//! Values between Rust and JavaScript: serde both ways, plain objects with
//! typed-array fields, and the core's structured errors as JS `Error`s.
//!
//! Every entry point of the wasm surface returns `Result<_, JsValue>`; the
//! error is a JS `Error` whose `message` is the core's text and whose
//! properties are the error's parts — `kind`, `field`, `value`, `file`,
//! `line`, `column`, `columnName` — so the page marks the control named by
//! `field` instead of reading the message.

use crate::error::{Error, ErrorKind};
use js_sys::{Array, Float64Array, Object, Reflect};
use nalgebra::Vector3;
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::{JsCast, JsValue};

/// A JS error carrying the parts of the core's `e`.
pub(crate) fn js_error(e: &Error) -> JsValue {
    let err = js_sys::Error::new(&e.to_string());
    let set = |k: &str, v: JsValue| {
        let _ = Reflect::set(&err, &k.into(), &v);
    };
    let kind = serde_json::to_value(e.kind)
        .ok()
        .and_then(|v| v.as_str().map(String::from));
    set("kind", kind.map_or(JsValue::NULL, |k| k.into()));
    let text = |v: &Option<String>| v.as_deref().map_or(JsValue::NULL, JsValue::from_str);
    let number = |v: Option<usize>| v.map_or(JsValue::NULL, |n| JsValue::from_f64(n as f64));
    set("reason", JsValue::from_str(&e.message));
    set("field", text(&e.field));
    set("value", text(&e.value));
    set("file", text(&e.file));
    set("line", number(e.line));
    set("column", number(e.column));
    set("columnName", text(&e.column_name));
    err.into()
}

/// A JS error for a fault of the JS side's use of this surface (a run range
/// outside the part, a malformed partial result).
pub(crate) fn usage(message: impl Into<String>) -> JsValue {
    js_error(&Error::scenario(message))
}

/// Maps a core result into a JS one.
pub(crate) trait OrJs<T> {
    /// The value, or the error as a JS `Error` with its parts.
    fn js(self) -> Result<T, JsValue>;
}

impl<T> OrJs<T> for crate::Result<T> {
    fn js(self) -> Result<T, JsValue> {
        self.map_err(|e| js_error(&e))
    }
}

/// A serde value as a plain JS value (objects, arrays, numbers).
pub(crate) fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| usage(e.to_string()))
}

/// A JS value read as `T`; an error names the field path it is about and
/// says `what` was being read. `undefined`/`null` read as `{}` when
/// `empty_is_default`.
pub(crate) fn from_js<T: DeserializeOwned>(
    v: JsValue,
    what: &str,
    empty_is_default: bool,
) -> Result<T, JsValue> {
    let v = if empty_is_default && (v.is_undefined() || v.is_null()) {
        Object::new().into()
    } else {
        v
    };
    let de = serde_wasm_bindgen::Deserializer::from(v);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        // serde_wasm_bindgen's messages read "Error: …"; the kind says it already.
        let inner = e.inner().to_string();
        let inner = inner.strip_prefix("Error: ").unwrap_or(&inner);
        let mut err = Error::scenario(format!("{what}: {inner}"));
        if path != "." {
            err.field = Some(path);
        }
        js_error(&err)
    })
}

/// A JSON string read as `T` (the core's parser: errors carry the field path).
pub(crate) fn from_json<T: DeserializeOwned>(text: &str, what: &str) -> Result<T, JsValue> {
    crate::error::parse_json(text, ErrorKind::InvalidScenario)
        .map_err(|e: Error| e.context(what))
        .js()
}

/// A plain JS object built field by field.
pub(crate) struct Obj(Object);

impl Obj {
    /// An empty object.
    pub(crate) fn new() -> Self {
        Obj(Object::new())
    }

    /// Sets `key` to `v`.
    pub(crate) fn set(self, key: &str, v: impl Into<JsValue>) -> Result<Self, JsValue> {
        Reflect::set(&self.0, &key.into(), &v.into())?;
        Ok(self)
    }

    /// Sets `key` to a number.
    pub(crate) fn num(self, key: &str, v: f64) -> Result<Self, JsValue> {
        self.set(key, JsValue::from_f64(v))
    }

    /// Sets `key` to a Float64Array copy of `v`.
    pub(crate) fn f64s(self, key: &str, v: &[f64]) -> Result<Self, JsValue> {
        self.set(key, Float64Array::from(v))
    }

    /// The object.
    pub(crate) fn done(self) -> JsValue {
        self.0.into()
    }
}

/// Field `key` of `obj`.
pub(crate) fn get(obj: &JsValue, key: &str, what: &str) -> Result<JsValue, JsValue> {
    let v = Reflect::get(obj, &key.into())?;
    if v.is_undefined() {
        return Err(usage(format!("{what} lacks `{key}`")));
    }
    Ok(v)
}

/// Field `key` of `obj`, a number.
pub(crate) fn get_num(obj: &JsValue, key: &str, what: &str) -> Result<f64, JsValue> {
    get(obj, key, what)?
        .as_f64()
        .ok_or_else(|| usage(format!("{what}: `{key}` must be a number")))
}

/// Field `key` of `obj`, a Float64Array, copied.
pub(crate) fn get_f64s(obj: &JsValue, key: &str, what: &str) -> Result<Vec<f64>, JsValue> {
    let a = get(obj, key, what)?;
    if !a.is_instance_of::<Float64Array>() {
        return Err(usage(format!("{what}: `{key}` must be a Float64Array")));
    }
    Ok(Float64Array::from(a).to_vec())
}

/// ω_k, rad/s.
pub(crate) type Samples = Vec<Vector3<f64>>;

/// `value` with a Float64Array at `path` (a recording's samples: x, y, z
/// per sample, rad/s) replaced by `[]`, and those samples; `value` itself
/// and None when `path` leads to no Float64Array. The objects along the
/// path are copied (shallow), so the caller's value keeps its array.
///
/// The page holds a recording this way: a structured clone of one buffer
/// is a copy, of 900,000 small arrays 0.4 s, and serde takes 0.2 s more to
/// read those back.
pub(crate) fn take_samples(
    value: JsValue,
    path: &[&str],
) -> Result<(JsValue, Option<Samples>), JsValue> {
    let mut chain = vec![value];
    for key in path {
        let obj = chain.last().expect("the chain starts with the value");
        let next = if obj.is_object() {
            Reflect::get(obj, &(*key).into())?
        } else {
            JsValue::UNDEFINED
        };
        chain.push(next);
    }
    let flat = chain.pop().expect("the chain holds the value");
    if !flat.is_instance_of::<Float64Array>() {
        return Ok((chain.swap_remove(0), None));
    }
    let samples = samples_from_flat(&Float64Array::from(flat), &path.join("."))?;
    let mut v: JsValue = Array::new().into();
    for (obj, key) in chain.iter().zip(path).rev() {
        let copy: JsValue = if Array::is_array(obj) {
            Array::from(obj).into()
        } else {
            Object::assign(&Object::new(), obj.unchecked_ref()).into()
        };
        Reflect::set(&copy, &(*key).into(), &v)?;
        v = copy;
    }
    Ok((v, Some(samples)))
}

/// The samples of `flat` (x, y, z per sample); an error at `field` when its
/// length is no whole number of samples.
fn samples_from_flat(flat: &Float64Array, field: &str) -> Result<Samples, JsValue> {
    let len = flat.length() as usize;
    if !len.is_multiple_of(3) {
        let mut e = Error::signal(format!(
            "`{field}` as a Float64Array holds x, y, z per sample: {len} values are not a \
             whole number of samples"
        ));
        e.field = Some(field.into());
        return Err(js_error(&e));
    }
    let mut out = Vec::with_capacity(len / 3);
    let mut buf = [0.0; 3 * 1024];
    for a in (0..len).step_by(buf.len()) {
        let b = (a + buf.len()).min(len);
        let chunk = &mut buf[..b - a];
        flat.subarray(a as u32, b as u32).copy_to(chunk);
        out.extend(chunk.chunks_exact(3).map(Vector3::from_column_slice));
    }
    Ok(out)
}

/// `samples` as one Float64Array (x, y, z per sample).
pub(crate) fn flat_samples(samples: &[Vector3<f64>]) -> Float64Array {
    let out = Float64Array::new_with_length(3 * samples.len() as u32);
    let mut buf = Vec::with_capacity(3 * 1024);
    for (i, chunk) in samples.chunks(1024).enumerate() {
        buf.clear();
        buf.extend(chunk.iter().flat_map(|w| w.iter().copied()));
        out.set(&Float64Array::from(&buf[..]), (3 * 1024 * i) as u32);
    }
    out
}
