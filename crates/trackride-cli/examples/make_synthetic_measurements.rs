//! Regenerates the SYNTHETIC example measurement set
//! `examples/measured-bmp2-synthetic/` (manifest.toml and CSV files; the
//! README.md beside them is written by hand) from a trackride simulation
//! with a known lag, gain errors, noise and a 200 Hz sample rate
//! (`trackride::measured::synthetic::SyntheticSpec::example`).
//!
//! ```sh
//! cargo run --release -p trackride-cli --example make_synthetic_measurements [-- OUT_DIR]
//! ```

use std::path::PathBuf;

use trackride::Vehicle;
use trackride::measured::synthetic::{self, SyntheticSpec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/measured-bmp2-synthetic"),
        PathBuf::from,
    );
    std::fs::create_dir_all(&dir)?;
    let files = synthetic::make(&Vehicle::bmp2(), "bmp2", &SyntheticSpec::example())?;
    for (name, text) in files {
        // Write beside, then rename: never half a file.
        let tmp = dir.join(format!(".{name}.tmp"));
        std::fs::write(&tmp, &text)?;
        std::fs::rename(&tmp, dir.join(&name))?;
        println!("wrote {} ({} bytes)", dir.join(&name).display(), text.len());
    }
    Ok(())
}
