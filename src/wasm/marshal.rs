//! Values between Rust and JavaScript: serde both ways, plain objects with
//! typed-array fields, and the core's structured errors as JS `Error`s.
//!
//! Every entry point of the wasm surface returns `Result<_, JsValue>`; the
//! error is a JS `Error` whose `message` is the core's text and whose
//! properties are the error's parts — `kind`, `field`, `value`, `file`,
//! `line`, `column`, `columnName` — so the page marks the control named by
//! `field` instead of reading the message.

use crate::error::{Error, ErrorKind};
use js_sys::{Float64Array, Object, Reflect};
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
