//! The memory a run's samples live in when they go to numpy: one buffer for
//! every channel, on huge pages, and the last one Python let go of kept for
//! the next run of the same size.
//!
//! A 60 s run at 1 kHz with every channel makes 45 MB of samples. Memory a
//! process touches for the first time costs a page fault per page and the
//! kernel's zeroing: with 4 KiB pages that was a third of the run's time
//! from Python, and the Rust API avoids it in sweeps by reusing buffers
//! (`Simulator::run_into`). Here the arrays belong to the caller, so the
//! buffer is reused only once no array of it is alive (a sweep that keeps
//! only its metrics, or drops each run before the next).

use std::sync::Mutex;

use numpy::PyArray2;
use numpy::ndarray::ArrayView2;
use pyo3::prelude::*;

/// Largest buffer kept for reuse, bytes: a run's output memory, not a long
/// run's gigabytes, may outlive the run unseen.
const MAX_SPARE_BYTES: usize = 256 << 20;

/// The buffer of the last dropped run, kept for the next run of its size.
static SPARE: Mutex<Option<Vec<f64>>> = Mutex::new(None);

/// A buffer of `len` finite values for a run to overwrite in full: the
/// spare one when it has exactly this length (its old samples are
/// overwritten), else fresh zeroed memory advised to use huge pages.
pub fn take(len: usize) -> Vec<f64> {
    let spare = SPARE
        .lock()
        .ok()
        .and_then(|mut s| s.take_if(|v| v.len() == len));
    spare.unwrap_or_else(|| {
        // Zeroed memory this large comes from the allocator as untouched
        // pages, so the advice is given before the first touch.
        let mut v = vec![0.0; len];
        advise_huge_pages(&mut v);
        v
    })
}

/// Keep `buf` for the next [`take`] of its length (replacing an older
/// spare), unless it is larger than [`MAX_SPARE_BYTES`].
fn give_back(buf: Vec<f64>) {
    if std::mem::size_of_val(buf.as_slice()) <= MAX_SPARE_BYTES
        && let Ok(mut s) = SPARE.lock()
    {
        *s = Some(buf);
    }
}

/// The Python object owning a run's sample buffer: the base of the
/// `(channels, n)` array whose rows are the channels. Dropped when the last
/// array of it is, and then returns the buffer to [`give_back`].
#[pyclass(frozen, module = "trackride._trackride")]
pub struct Samples {
    data: Vec<f64>,
}

impl Drop for Samples {
    fn drop(&mut self) {
        give_back(std::mem::take(&mut self.data));
    }
}

/// A run's samples `data` (`shape = (channels, samples)`, row-major) as a
/// 2-D numpy array that keeps them alive through a [`Samples`] base,
/// without copying; the buffer returns to [`give_back`] when the last view
/// of it goes.
///
/// # Errors
/// When `data` does not hold `channels × samples` values, or Python cannot
/// make the object.
pub fn samples_array(
    py: Python<'_>,
    data: Vec<f64>,
    shape: (usize, usize),
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let owner = Bound::new(py, Samples { data })?;
    let view = ArrayView2::from_shape(shape, owner.get().data.as_slice())
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    // SAFETY: the array's memory is `owner.data`, which `owner` (a frozen
    // object: `data` is never changed or moved out while it lives) keeps
    // alive as the array's base; the heap buffer does not move when the
    // object does.
    Ok(unsafe { PyArray2::borrow_from_array(&view, owner.clone().into_any()) })
}

/// Ask the kernel to back `buf` with transparent huge pages (Linux
/// `madvise(MADV_HUGEPAGE)`, what numpy does for its own large arrays):
/// one page fault per 2 MiB instead of per 4 KiB. Advice only: a kernel
/// that declines, or a buffer under 4 MiB, changes nothing.
fn advise_huge_pages(buf: &mut [f64]) {
    #[cfg(target_os = "linux")]
    {
        const MIN_BYTES: usize = 4 << 20;
        // SAFETY: sysconf has no preconditions.
        let page = usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }).unwrap_or(4096);
        let start = buf.as_mut_ptr() as usize;
        let end = start + std::mem::size_of_val(buf);
        let (a, b) = (start.next_multiple_of(page), end / page * page);
        if b > a && b - a >= MIN_BYTES {
            // SAFETY: [a, b) lies inside `buf`, which the caller owns; the
            // advice does not change its contents. Its result is ignored on
            // purpose (advice).
            unsafe {
                libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = buf;
}
