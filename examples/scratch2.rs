use aerostat::{ascent, Config, Method, Model};
fn main() {
    let m = Model::new(&Config::default()).unwrap();
    let mut n = 0;
    for _ in 0..300 {
        n += ascent::ascent(&m, Method::Continuous).unwrap().path.len();
    }
    println!("{n}");
}
