//! The WebAssembly surface used by the browser pages (wasm32 only).
//!
//! The page's workers drive the same core as the CLI, so the numbers are
//! bit-identical to `gyrodrift simulate --breakdown --json` and `gyrodrift
//! study NAME --json`. One file per concern:
//!
//! | file | what the page calls |
//! |---|---|
//! | [`simulation`] | `Breakdown` (`plan`, `preview`, `simulation`, `summarize`, `estimate`), `Simulation`, `plan`, `benchRunSteps` |
//! | [`study`] | `Study` (info, run, reduce) |
//! | [`spec`] | `convertSpec`, `checkSpec`, `analyzeAllan`, `presets`, `convertQuantity` |
//! | [`answer`] | `headline`, `crossings`, `cost`, `checkTypical` (on the main thread) |
//! | [`import`] | `importCsv` |
//! | [`require`] | `require` (the inverse search, a device's advice) |
//! | [`meta`] | `meta`: the core's facts (kinds, units, spec fields, gait models, presets, studies) |
//! | `marshal` | values and errors between Rust and JavaScript |
//!
//! Every entry point returns `Result<_, JsValue>`: bad input becomes a JS
//! `Error` with the core's message and its parts as properties (`kind`,
//! `field`, `line`, `column`, …). A Rust panic traps the instance; its
//! message is kept ([`take_panic_message`]) and logged by
//! `console_error_panic_hook`, so the worker can report it and be replaced.
//!
//! ```ignore
//! // JavaScript (in a worker), after `await init()`:
//! const breakdown = new gd.Breakdown(scenario);      // once per scenario (a recording read once)
//! const plan = breakdown.plan();                     // {parts: [{kind, name, runs, noise, key}], samples, fs, …}
//! const sim = breakdown.simulation(0);
//! const part = sim.simulate(0, 100, done => postMessage({done}));
//! const summary = breakdown.summarize(0, [part]);    // degrees, as the CLI's JSON
//! ```

mod answer;
mod import;
mod marshal;
mod meta;
mod require;
mod simulation;
mod spec;
mod study;

use std::sync::Mutex;
use wasm_bindgen::prelude::*;

static PANIC_MESSAGE: Mutex<Option<String>> = Mutex::new(None);

/// Installs the panic hook (called once when the module is instantiated).
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut m) = PANIC_MESSAGE.lock() {
            *m = Some(info.to_string());
        }
        console_error_panic_hook::hook(info);
    }));
}

/// The message of the last Rust panic, if any (cleared by reading it). A
/// panic leaves the instance unusable: the caller reports this message and
/// starts a fresh worker.
#[wasm_bindgen(js_name = takePanicMessage)]
pub fn take_panic_message() -> Option<String> {
    PANIC_MESSAGE.lock().ok().and_then(|mut m| m.take())
}

/// Panics on purpose with `message`: lets tests check that a panic reaches
/// JavaScript as an error with its message and the pool survives it.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic(message: &str) {
    panic!("{message}");
}

/// The crate version (shown in the page footer).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
