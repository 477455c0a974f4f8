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
