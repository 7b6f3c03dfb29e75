//! Generates every split house and prints its size, attempts and generation time.
//!
//! `cargo run --release -p spp-tools --example objectnav_houses`

use std::time::Instant;

use spp_tasks::objectnav::House;

fn main() {
    let mut worst = 0.0f64;
    let mut total = 0.0f64;
    let mut failed = 0;
    for seed in (1..=60).chain(1001..=1015) {
        let t = Instant::now();
        match House::generate(seed) {
            Ok(h) => {
                let ms = t.elapsed().as_secs_f64() * 1e3;
                worst = worst.max(ms);
                total += ms;
                let reachable = h.nav.reachable.iter().filter(|r| **r).count();
                println!(
                    "house {seed}: {:.1} ms, attempt {}, {} rooms, {} pieces, {} objects, {} reachable cells, {} instances",
                    ms,
                    h.attempts,
                    h.plan.rooms.len(),
                    h.furniture.len(),
                    h.objects.len(),
                    reachable,
                    h.scene.instances.len()
                );
            }
            Err(e) => {
                failed += 1;
                println!("house {seed}: {e}");
            }
        }
    }
    println!("75 houses: mean {:.1} ms, worst {worst:.1} ms, {failed} failed", total / 75.0);
}
