//! The heights aerostat computes from pressure, checked against a sounding's own: for each
//! Wyoming or SPC file given, every height but the surface's is removed, the heights are
//! computed from pressure, temperature and dew point (the hypsometric equation,
//! `aerostat::measured::hypsometry`), and compared with the file's at the mandatory levels
//! below 11 km.
//!
//!     cargo run --release --example hypsometry_check -- FILE...

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        return Err("give one or more Wyoming or SPC sounding files".into());
    }
    println!(
        "{:<40} {:>8} {:>10} {:>10} {:>8}",
        "file", "p hPa", "file gpm", "computed", "diff m"
    );
    let mut worst: f64 = 0.0;
    for f in &files {
        let text = String::from_utf8_lossy(&std::fs::read(f)?).into_owned();
        let name = std::path::Path::new(f)
            .file_name()
            .map_or(f.clone(), |n| n.to_string_lossy().into_owned());
        for c in aerostat::measured::wind_file::heights_from_surface_check(&text, &name)? {
            let d = c.computed_m - c.file_m;
            worst = worst.max(d.abs());
            println!(
                "{:<40} {:>8.0} {:>10.1} {:>10.1} {:>8.1}",
                name,
                c.pressure_pa / 100.0,
                c.file_m,
                c.computed_m,
                d
            );
        }
    }
    println!("largest difference: {worst:.1} m");
    Ok(())
}
