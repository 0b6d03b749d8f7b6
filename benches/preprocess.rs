//! Per-pair scene-building time on the shared WOMD scenario (`womd/womd_scenario_input.tfrecord`,
//! found through `JAM_FIXTURES` or `../shared`; skipped when absent).
//!
//! - `preprocess/pair`: one pair (18_234) with the scenario's map index already built — the
//!   per-pair cost once a scenario is loaded.
//! - `preprocess/scenario_all_pairs`: map index + all 8 training pairs; divide by 8 for the
//!   amortized per-pair cost including the index.
//! - `preprocess/map_index`: building the map index alone.
//! - `lanelet2/read_mapping_example`, `lanelet2/read_and_index_mapping_example`: reading and
//!   converting Lanelet2's example map (`tests/data/lanelet2/mapping_example.osm`), then
//!   building the scene builder's map index on it.
//! - `lanelet2/read_city`, `lanelet2/read_and_index_city`: the same on the map
//!   `JAM_LANELET2_CITY` names (e.g. the example tiled 10 × 10 by `benches/tile_lanelet2.py`);
//!   skipped when unset, and the index when the map is over the scene builder's limits.

use criterion::{Criterion, criterion_group, criterion_main};
use jam::scene::{PairMode, SceneBuilder};
use std::hint::black_box;
use std::path::PathBuf;

fn fixture() -> Option<PathBuf> {
    let root = std::env::var_os("JAM_FIXTURES")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    let path = root.join("womd/womd_scenario_input.tfrecord");
    path.exists().then_some(path)
}

fn bench(c: &mut Criterion) {
    let Some(path) = fixture() else {
        eprintln!("SKIPPED: womd/womd_scenario_input.tfrecord not found (set JAM_FIXTURES)");
        return;
    };
    let Some(Ok(input)) = jam::sources::womd::read_scenarios(&path)
        .ok()
        .and_then(|mut s| s.next())
    else {
        eprintln!("SKIPPED: could not read a scenario from {}", path.display());
        return;
    };
    let Ok(builder) = SceneBuilder::new(&input) else {
        eprintln!("SKIPPED: scenario not usable");
        return;
    };
    let Some(pair) = builder
        .pairs(PairMode::Training)
        .ok()
        .and_then(|p| p.first().copied())
    else {
        eprintln!("SKIPPED: scenario has no pairs");
        return;
    };
    let mut group = c.benchmark_group("preprocess");
    group.bench_function("pair", |b| {
        b.iter(|| builder.build(black_box(pair), PairMode::Training))
    });
    group.bench_function("pair_to_scene", |b| {
        b.iter(|| {
            builder
                .build(black_box(pair), PairMode::Training)
                .and_then(|a| a.to_scene())
        })
    });
    group.bench_function("map_index", |b| {
        b.iter(|| SceneBuilder::new(black_box(&input)))
    });
    group.bench_function("scenario_all_pairs", |b| {
        b.iter(|| {
            SceneBuilder::new(black_box(&input)).and_then(|b| b.build_all(PairMode::Training))
        })
    });
    group.finish();
}

fn lanelet2(c: &mut Criterion) {
    use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
    let origin = Some(GeoOrigin {
        lat: 49.0,
        lon: 8.4,
    });
    let example =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/lanelet2/mapping_example.osm");
    // Indexed as a session indexes its HD map (the HD-map limits, not a WOMD scenario's).
    let read_and_index = |path: &PathBuf| {
        let map = Lanelet2Map::read(path, origin)?;
        jam::session::Session::index_map(&map.map, "bench").map(|_| ())
    };
    let mut group = c.benchmark_group("lanelet2");
    group.bench_function("read_mapping_example", |b| {
        b.iter(|| Lanelet2Map::read(black_box(&example), origin))
    });
    group.bench_function("read_and_index_mapping_example", |b| {
        b.iter(|| read_and_index(black_box(&example)))
    });
    if let Some(city) = std::env::var_os("JAM_LANELET2_CITY").map(PathBuf::from) {
        group.sample_size(10);
        group.bench_function("read_city", |b| {
            b.iter(|| Lanelet2Map::read(black_box(&city), origin))
        });
        match read_and_index(&city) {
            Ok(()) => {
                group.bench_function("read_and_index_city", |b| {
                    b.iter(|| read_and_index(black_box(&city)))
                });
            }
            Err(e) => eprintln!("SKIPPED lanelet2/read_and_index_city: {e}"),
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotting back end needs system fonts a bare machine lacks.
    config = Criterion::default().without_plots();
    targets = bench, lanelet2
}
criterion_main!(benches);
