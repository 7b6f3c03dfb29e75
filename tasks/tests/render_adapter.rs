//! Adapter selection by name (`SPP_BENCH_ADAPTER`); alone in its test binary because it sets
//! a process-wide environment variable.

use spp_tasks::sim::render::{Renderer, ADAPTER_ENV};

#[test]
fn an_unknown_adapter_name_is_an_error_listing_the_available_ones() {
    std::env::set_var(ADAPTER_ENV, "no-such-gpu-9000");
    let err = Renderer::new().err().expect("no adapter is called that").to_string();
    assert!(err.contains("`no-such-gpu-9000` matches no adapter; available:"), "{err}");
    // Selecting by part of the name works (every machine here has at least one adapter).
    let available =
        err.rsplit("available: ").next().unwrap().split(", ").next().unwrap().to_string();
    std::env::set_var(ADAPTER_ENV, &available[..available.len().min(6)]);
    let r = Renderer::new().unwrap();
    assert!(r.adapter().name.starts_with(&available[..available.len().min(6)]));
    std::env::remove_var(ADAPTER_ENV);
}
