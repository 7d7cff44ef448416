//! Random inverse-design targets for `aerostat batch`:
//! `cargo run --release --example targets -- N [SEED] > targets.csv`.
//!
//! Half the rows are (X, H) pairs of real designs (a random D in [2.63, 10] m and a random
//! fraction of its L_max, run through the model), so an exact answer exists; a quarter are
//! random (X, H) in [0, 8000]² m, mostly out of reach; the rest give D or L with one target.
//! Deterministic for a seed (a 64-bit LCG; no dependency).

use aerostat::{ascent, Config, Method, Model};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(Ok(200), |s| s.parse())?;
    let mut rng = Lcg(args.get(2).map_or(Ok(7), |s| s.parse())?);
    println!("id,drift_m,altitude_m,diameter_m,tether_length_m");
    for k in 0..n {
        let d = 2.7 + 7.2 * rng.next();
        match k % 4 {
            0 | 1 => {
                let mut c = Config::default();
                c.balloon.diameter_m = d;
                let m = Model::new(&c)?;
                let r = ascent::reach(&m, Method::Continuous, None)?;
                let l = (0.05 + 0.9 * rng.next()) * r.top.max_length_m;
                let s = ascent::at_length(&m, &r, l, 0.0, 0.0)?.0;
                println!("r{k},{:.3},{:.3},,", s.drift_m, s.altitude_m);
            }
            2 => println!(
                "r{k},{:.1},{:.1},,",
                8000.0 * rng.next(),
                8000.0 * rng.next()
            ),
            _ if rng.next() < 0.5 => println!("r{k},,{:.1},{d:.3},", 200.0 + 5000.0 * rng.next()),
            _ => println!(
                "r{k},{:.1},,,{:.1}",
                50.0 + 2000.0 * rng.next(),
                100.0 + 3000.0 * rng.next()
            ),
        }
    }
    Ok(())
}
