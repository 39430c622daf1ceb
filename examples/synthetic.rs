//! Write examples/profiles/synthetic_class_c.csv: 2 km of an ISO 8608 class C road at 0.1 m,
//! two wheel paths (independent random phases), elevations in mm.
//!
//!     cargo run --example synthetic

use ridespec::spectral::synthetic::iso_profile;
use std::io::Write;

fn main() -> std::io::Result<()> {
    let (n, dx, gd_n0) = (20_000, 0.1, 256e-6);
    let left = iso_profile(n, dx, gd_n0, 2.0, 2026);
    let right = iso_profile(n, dx, gd_n0, 2.0, 2027);
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/profiles/synthetic_class_c.csv"
    );
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        out,
        "# synthetic ISO 8608 class C road: G_d(n0) = 256e-6 m^3, w = 2; elevations in mm"
    )?;
    writeln!(out, "station_m,left_mm,right_mm")?;
    for i in 0..n {
        writeln!(
            out,
            "{:.1},{:.4},{:.4}",
            i as f64 * dx,
            left[i] * 1e3,
            right[i] * 1e3
        )?;
    }
    out.flush()
}
