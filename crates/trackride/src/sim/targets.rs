//! The instruction sets the hot kernels are compiled for, written once.
//!
//! `multiversioned!` wraps a function in `multiversion`'s attribute with
//! this crate's target list: the function is compiled for each instruction
//! set and the best one the machine has is chosen at run time (a plain
//! build for every other machine).

/// Compile the wrapped `fn` for AVX-512, AVX2 with FMA and NEON, dispatched
/// at run time.
macro_rules! multiversioned {
    ($(#[$attr:meta])* $vis:vis fn $($rest:tt)*) => {
        $(#[$attr])*
        #[multiversion::multiversion(targets(
            "x86_64+avx512f+avx2+fma",
            "x86_64+avx2+fma",
            "aarch64+neon"
        ))]
        $vis fn $($rest)*
    };
}

pub(crate) use multiversioned;
