//! Recordings read in a worker: the file's bytes through the core's
//! importer (`signal::import::import_bytes`, as `gyrodrift inspect` and
//! `simulate --csv` read files natively), with the recording's typical
//! stride (`signal::gait::typical_stride`) for the page's import panel;
//! and the columns of a file that does not import yet, so the panel can
//! offer them.

use super::marshal::{flat_samples, from_js, to_js, Obj, OrJs};
use crate::signal::gait::{typical_stride, StrideOptions};
use crate::signal::import::{file_columns, import_bytes_telling, ImportOptions};
use js_sys::Function;
use wasm_bindgen::prelude::*;

/// Imports a CSV/TSV recording from the file's bytes; `options` are
/// `ImportOptions` (`units`, `fs`, `gyro_cols`, `time_col`, `sensor`,
/// `segment`, `accelerometer`) or null. Returns `{report, fs (Hz), omega,
/// vertical, vertical_from}` with ω as a Float64Array of x, y, z per
/// sample, rad/s; `vertical` the world's up in the sensor frame at the
/// first sample (`[x, y, z]`, unit length) from the accelerometer's first
/// still second, carried back, when `accelerometer` is asked and a second
/// is still, else null; `vertical_from` says where it came from or why there is none
/// (`report.accelerometer` has the figures); with `strides` also
/// `strides`: the typical stride's `{report, strides: [[start, end)
/// samples]}`, or `{error}` (a message) when the recording has no steady
/// strides. Errors carry the line, column and the option (`field`) that
/// would fix them. `progress(fraction)`, when given, is told the fraction
/// of the bytes whose rows are read, and 1 when they are
/// (`import_bytes_telling`): the typical stride, if asked, comes next.
#[wasm_bindgen(js_name = importCsv)]
pub fn import_csv(
    bytes: &[u8],
    options: JsValue,
    strides: bool,
    progress: Option<Function>,
) -> Result<JsValue, JsValue> {
    let opts: ImportOptions = from_js(options, "invalid import options", true)?;
    let tell = |f: f64| {
        if let Some(p) = &progress {
            let _ = p.call1(&JsValue::NULL, &JsValue::from_f64(f));
        }
    };
    let im = import_bytes_telling(bytes, &opts, &tell).js()?;
    let acc = im.report.accelerometer.as_ref();
    let vertical = acc.and_then(|a| a.vertical);
    let vertical_from = acc.map(|a| a.describe());
    let out = Obj::new()
        .set("report", to_js(&im.report)?)?
        .num("fs", im.signal.fs())?
        .set("omega", flat_samples(im.signal.samples()))?
        .set("vertical", to_js(&vertical)?)?
        .set("vertical_from", to_js(&vertical_from)?)?;
    if !strides {
        return Ok(out.done());
    }
    let found = match typical_stride(&im.signal, &StrideOptions::default()) {
        Ok(t) => Obj::new()
            .set("report", to_js(&t.report)?)?
            .set("strides", to_js(&t.strides)?)?,
        Err(e) => Obj::new().set("error", e.to_string())?,
    };
    Ok(out.set("strides", found.done())?.done())
}

/// The columns of a recording as the importer sees them, before it
/// imports: `{columns, sensors (those with gyro x, y, z columns),
/// blank_columns (1-based)}`.
#[wasm_bindgen(js_name = csvColumns)]
pub fn csv_columns(bytes: &[u8]) -> Result<JsValue, JsValue> {
    to_js(&file_columns(bytes).js()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use js_sys::Float64Array;
    use wasm_bindgen_test::*;

    /// `progress` is told the fraction of the bytes read every 65,536
    /// rows, increasing, then 1 when the rows are read; the import is the
    /// one without it.
    #[wasm_bindgen_test]
    fn import_progress_through_wasm() {
        use std::{cell::RefCell, rc::Rc};
        use wasm_bindgen::JsCast;
        let mut text = String::from("time_s,gx,gy,gz\n");
        for k in 0..150_000 {
            text += &format!("{},0.1,0,-0.2\n", k as f64 / 100.0);
        }
        let told = Rc::new(RefCell::new(Vec::new()));
        let sink = told.clone();
        let f = Closure::<dyn FnMut(f64)>::new(move |x: f64| sink.borrow_mut().push(x));
        let with = import_csv(
            text.as_bytes(),
            JsValue::NULL,
            false,
            Some(f.as_ref().unchecked_ref::<Function>().clone()),
        )
        .unwrap();
        let told = told.borrow().clone();
        assert_eq!(told.len(), 2 + 1, "{told:?}");
        assert!(
            told.windows(2).all(|w| w[0] < w[1]) && told[2] == 1.0,
            "{told:?}"
        );
        // rows of 16–19 bytes: 65,536 of 150,000 rows are a little less of the bytes
        assert!((told[0] - 65_536.0 / 150_000.0).abs() < 0.05, "{told:?}");
        let without = import_csv(text.as_bytes(), JsValue::NULL, false, None).unwrap();
        let omega = |r: &JsValue| {
            Float64Array::from(js_sys::Reflect::get(r, &"omega".into()).unwrap()).to_vec()
        };
        assert_eq!(omega(&with), omega(&without));
    }

    /// A CSV read through the wasm surface: rate from the time column, °/s
    /// from the header converted to rad/s; a bad cell is an error naming
    /// its line and column, as text and as the error's properties.
    #[wasm_bindgen_test]
    fn csv_import_through_wasm() {
        let mut text = String::from("time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n");
        for k in 0..20 {
            text += &format!("{:.2},{},0,-90\n", k as f64 / 50.0, k);
        }
        let r = import_csv(text.as_bytes(), JsValue::NULL, true, None).unwrap();
        let fs = js_sys::Reflect::get(&r, &"fs".into())
            .unwrap()
            .as_f64()
            .unwrap();
        assert_eq!(fs, 50.0);
        let w = Float64Array::from(js_sys::Reflect::get(&r, &"omega".into()).unwrap()).to_vec();
        assert_eq!(w.len(), 60);
        assert!(
            (w[3 * 7] - 7f64.to_radians()).abs() < 1e-15
                && (w[3 * 7 + 2] + std::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        let bad = text.replacen("3,0,-90", "3,x,-90", 1);
        let e = import_csv(bad.as_bytes(), JsValue::NULL, false, None)
            .err()
            .unwrap();
        let prop = |k: &str| js_sys::Reflect::get(&e, &k.into()).unwrap().as_f64();
        assert_eq!((prop("line"), prop("column")), (Some(5.0), Some(3.0)));
        let msg = js_sys::Error::from(e).message().as_string().unwrap();
        assert!(msg.contains("line 5") && msg.contains("column 3"), "{msg}");
        // no steady strides in a ramp: said, not thrown
        let strides = js_sys::Reflect::get(&r, &"strides".into()).unwrap();
        let why = js_sys::Reflect::get(&strides, &"error".into()).unwrap();
        assert!(why.as_string().unwrap().contains("walking"), "{why:?}");
    }

    /// A file of two sensors without a rate: the columns and the sensors
    /// that have gyro columns, for the page to ask which.
    #[wasm_bindgen_test]
    fn columns_of_a_file_that_needs_answers() {
        let text =
            "left,,,right,,\ngyro_x,gyro_y,gyro_z,gyro_x,gyro_y,gyro_z\n1,2,3,4,5,6\n1,2,3,4,5,6\n";
        let c = csv_columns(text.as_bytes()).unwrap();
        let sensors: Vec<String> =
            serde_wasm_bindgen::from_value(js_sys::Reflect::get(&c, &"sensors".into()).unwrap())
                .unwrap();
        assert_eq!(sensors, ["left", "right"]);
        let e = import_csv(text.as_bytes(), JsValue::NULL, false, None)
            .err()
            .unwrap();
        let field = js_sys::Reflect::get(&e, &"field".into()).unwrap();
        assert_eq!(field.as_string().as_deref(), Some("sensor"));
    }
}
