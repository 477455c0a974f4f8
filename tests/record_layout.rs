//! Each command's recording, read back with Rerun's own chunk store: it carries a default
//! blueprint, the engine's axes on `world`, the body geometry, and the series its layout
//! plots.
#![cfg(feature = "rerun")]

use std::collections::BTreeSet;
use std::process::Command;

/// The recording's entity paths, whether it holds a blueprint, and whether `/world`
/// carries view coordinates.
fn read(path: &std::path::Path) -> (BTreeSet<String>, bool, bool) {
    let mut file = std::fs::File::open(path).unwrap();
    let stores = rerun::ChunkStore::from_rrd_reader(&rerun::ChunkStoreConfig::COMPACTION_DISABLED, &mut file).unwrap();
    let (mut entities, mut blueprint, mut axes) = (BTreeSet::new(), false, false);
    for (id, store) in &stores {
        if id.kind() == rerun::StoreKind::Blueprint {
            blueprint |= store.iter_physical_chunks().next().is_some();
            // Blueprint entities go in with a mark, so the body view's eye can be looked for.
            entities.extend(store.iter_physical_chunks().map(|c| format!("blueprint:{}", c.entity_path())));
            continue;
        }
        for chunk in store.iter_physical_chunks() {
            let entity = chunk.entity_path().to_string();
            if entity == "/world" && chunk.components().keys().any(|c| c.to_string().contains("ViewCoordinates")) {
                axes = true;
            }
            entities.insert(entity);
        }
    }
    (entities, blueprint, axes)
}

/// The distinct colours of the skeleton's line strips.
fn skeleton_colours(path: &std::path::Path) -> BTreeSet<u32> {
    let mut file = std::fs::File::open(path).unwrap();
    let stores = rerun::ChunkStore::from_rrd_reader(&rerun::ChunkStoreConfig::COMPACTION_DISABLED, &mut file).unwrap();
    let component = rerun::LineStrips3D::descriptor_colors().component;
    let mut out = BTreeSet::new();
    for store in stores.values() {
        for chunk in store.iter_physical_chunks().filter(|c| c.entity_path().to_string() == "/world/skeleton") {
            for colours in chunk.iter_component::<rerun::components::Color>(component) {
                out.extend(colours.iter().map(|c| c.0.0));
            }
        }
    }
    out
}

#[test]
fn every_recording_opens_on_its_layout_with_its_series() {
    let dir = std::env::temp_dir().join(format!("gaitlab-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let runs: Vec<(&str, Vec<&str>, Vec<&str>)> = vec![
        (
            "walk",
            vec!["walk", "--steps", "2"],
            vec!["/walk/grf/left_vertical_n", "/walk/torque/", "/walk/com/x_m", "/walk/com_ref/x_m", "/world/bodies/"],
        ),
        (
            "push",
            vec!["push", "--impulse", "30", "--settle", "0.2", "--seconds", "1.5"],
            vec!["/balance/capture_distance_m", "/balance/decisions", "/pads/normal_force_n/", "/world/balance/support"],
        ),
        ("stand", vec!["stand", "--seconds", "0.3"], vec!["/balance/capture_distance_m", "/pads/normal_force_n/"]),
        (
            "slip",
            vec!["slip", "--steps", "2"],
            vec!["/slip/grf/left_vertical_n", "/slip/torque/left_knee_nm", "/slip/com_error_m", "/slip/legs"],
        ),
        ("heel-drop", vec!["heel-drop"], vec!["/heel/loop", "/heel/normal_force_n", "/heel/compression_mm"]),
        ("drop", vec!["drop", "--max-time", "0.3"], vec!["/pads/normal_force_n/", "/pads/depth_m/", "/world/bodies/"]),
    ];
    for (name, args, expected) in runs {
        let file = dir.join(format!("{name}.rrd"));
        let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(&args).arg("--rrd").arg(&file).arg("--json").output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let (entities, blueprint, axes) = read(&file);
        assert!(blueprint, "{name}: no blueprint in the recording");
        assert!(axes, "{name}: no view coordinates on /world");
        for e in expected {
            assert!(entities.iter().any(|x| x.starts_with(e)), "{name}: nothing at {e}; entities: {entities:?}");
        }
        // Every plot and log of the layout shows something the recording holds.
        let layout = gaitlab::record::layout::layout(&format!("gaitlab {name}")).unwrap();
        let shown = layout.plots.iter().flat_map(|(_, p)| p.iter()).chain(layout.logs.iter().map(|(_, p)| p));
        for p in shown {
            assert!(entities.iter().any(|x| x == p || x.starts_with(&format!("{p}/"))), "{name}: the layout shows {p}, which is empty");
        }
        if let Some(urdf) = match name {
            "walk" => Some("sagittal11.urdf"),
            "push" | "stand" => Some("humanoid3d.urdf"),
            _ => None,
        } {
            // The model's own look: every body's URDF visuals, under the body that moves them.
            let model = gaitlab::model::load_file(format!("{}/urdf/{urdf}", env!("CARGO_MANIFEST_DIR")), &Default::default()).unwrap();
            for b in model.bodies.iter().filter(|b| !b.visuals.is_empty()) {
                for i in 0..b.visuals.len() {
                    let path = format!("/world/bodies/{}/visual/{i}", b.name);
                    assert!(entities.contains(&path), "{name}: no {path}; entities: {entities:?}");
                }
            }
            // Each pad is drawn once, by its own entry: never again as a body's collision shape.
            for b in &model.bodies {
                for p in &b.pads {
                    assert!(entities.contains(&format!("/world/pads/{}", p.name)), "{name}: pad {} not drawn", p.name);
                }
            }
            assert!(!entities.iter().any(|x| x.starts_with("/world/bodies/") && x.contains("/shape_")), "{name}: {entities:?}");
        }
        // The body view opens on an eye that frames the whole body (the walk, push and stand).
        let eye = entities.iter().any(|x| x.starts_with("blueprint:/view/") && x.ends_with("/EyeControls3D"));
        assert_eq!(eye, matches!(name, "walk" | "push" | "stand"), "{name}: eye controls {eye}");
        if name == "walk" {
            // The stick figure's legs differ in colour: left, right and the trunk.
            let colours = skeleton_colours(&file);
            assert!(colours.len() >= 3, "skeleton colours {colours:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
