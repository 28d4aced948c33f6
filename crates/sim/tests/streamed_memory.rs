//! A run streamed to its files holds the same heap however many steps it
//! takes: rows go to the files, the figures keep a bounded sample.

use std::path::Path;

use manip_testdata::{CountingAllocator, live_bytes, peak_bytes, reset_peak_bytes};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// The most heap bytes held above the start while streaming `text` into a
/// fresh folder.
fn peak_while_streaming(text: &str, name: &str) -> usize {
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    let dir = std::env::temp_dir().join(format!("manip-memory-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let start = live_bytes();
    reset_peak_bytes();
    let run = manip_sim::run_into(&scenario, &dir, &|_, _| {}).unwrap();
    let peak = peak_bytes() - start;
    drop(run);
    std::fs::remove_dir_all(dir).unwrap();
    peak
}

#[test]
fn the_heap_of_a_streamed_run_does_not_grow_with_its_steps() {
    let text = manip_sim::bundled("thesis-pi-corrected").unwrap().text;
    let short = peak_while_streaming(&text.replace("steps = 600", "steps = 10000"), "short");
    let long = peak_while_streaming(&text.replace("steps = 600", "steps = 100000"), "long");
    // 10× the steps: kept in memory, the 9·10^4 more rows would be 23 MB.
    assert!(
        long <= short + 64 * 1024,
        "{short} B for 10^4 steps, {long} B for 10^5"
    );
    assert!(long < 4 << 20, "{long} B");
}

#[test]
fn the_heap_of_a_streamed_tracking_run_does_not_grow_with_its_steps() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/plan-track.toml"),
    )
    .unwrap();
    let short = peak_while_streaming(&text, "track-short");
    let long = peak_while_streaming(
        &text
            .replace("steps = 500", "steps = 5000")
            .replace("steps = 6000", "steps = 60000"),
        "track-long",
    );
    assert!(
        long <= short + 64 * 1024,
        "{short} B for 6000 control steps, {long} B for 60000"
    );
}
