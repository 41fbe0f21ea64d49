use generated_kin::trig::sin_cos_array;
#[test]
fn speed_probe() {
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..100_000 {
        let x = i as f64 * 0.37;
        let (s, c) = sin_cos_array(&[x, x + 1.0, x + 2.0, x + 3.0, x + 4.0, x + 5.0, x + 6.0]);
        acc += s[0] + c[6];
    }
    eprintln!("700k angles: {:?} {acc}", t0.elapsed());
    let t0 = std::time::Instant::now();
    for i in 0..700_000 {
        let x = i as f64 * 0.37;
        let (s, c) = x.sin_cos();
        acc += s + c;
    }
    eprintln!("700k libm: {:?} {acc}", t0.elapsed());
}
