//! Reading a recording back with Rerun's chunk store, for the recording tests.

/// Every chunk of `entity` in the `.rrd` file at `path`, with its times on gaitlab's
/// timeline (s), handed to `each`.
pub fn for_each_chunk(path: &std::path::Path, entity: &str, mut each: impl FnMut(&rerun::log::Chunk, Vec<f64>)) {
    let mut file = std::fs::File::open(path).unwrap();
    let stores = rerun::ChunkStore::from_rrd_reader(&rerun::ChunkStoreConfig::COMPACTION_DISABLED, &mut file).unwrap();
    for store in stores.values() {
        for chunk in store.iter_physical_chunks() {
            if chunk.entity_path().to_string() != entity {
                continue;
            }
            let Some(times) = chunk.timelines().get(&rerun::TimelineName::from(gaitlab::record::TIMELINE)) else { continue };
            let seconds = times.times_raw().iter().map(|t| *t as f64 * 1e-9).collect();
            each(chunk, seconds);
        }
    }
}

/// (time, value) samples of one scalar entity, in time order.
#[allow(dead_code)] // not every recording test reads a series
pub fn read_series(path: &std::path::Path, entity: &str) -> Vec<(f64, f64)> {
    let component = rerun::Scalars::descriptor_scalars().component;
    let mut out = Vec::new();
    for_each_chunk(path, entity, |chunk, times| {
        let values = chunk.iter_component::<rerun::components::Scalar>(component);
        out.extend(times.into_iter().zip(values).map(|(t, v)| (t, v[0].0.0)));
    });
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}
