//! The peak-allocation counter shared by the benchmarks that report peak
//! memory (`import`, `long_signal`): a global allocator that passes every
//! call on to the system allocator and keeps the bytes live now and their
//! peak. Each bench binary includes it with `mod peak;` and installs it:
//!
//! ```text
//! #[global_allocator]
//! static A: peak::Counting = peak::Counting;
//! let (bytes, out) = peak::peak_of(|| work()); // peak bytes above those live before
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The counting allocator (install it as the binary's `#[global_allocator]`).
pub struct Counting;
static NOW: AtomicUsize = AtomicUsize::new(0); // bytes live
static PEAK: AtomicUsize = AtomicUsize::new(0); // most bytes live since the last reset

// SAFETY: every call is passed on unchanged to the system allocator; the
// counters are atomics and never touch the memory handed out.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let n = NOW.fetch_add(l.size(), Ordering::Relaxed) + l.size();
        PEAK.fetch_max(n, Ordering::Relaxed);
        // SAFETY: the caller's contract for `alloc` is the system allocator's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        NOW.fetch_sub(l.size(), Ordering::Relaxed);
        // SAFETY: `p` came from `System.alloc` with this layout (above).
        unsafe { System.dealloc(p, l) }
    }
}

/// The peak bytes live while `f` runs, above those live before it, and what
/// `f` returned.
pub fn peak_of<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let base = NOW.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let out = f();
    (PEAK.load(Ordering::Relaxed) - base, out)
}
