//! `load_colliders` (feature `formats`): a map file straight to colliders.
#![cfg(feature = "formats")]

use rapier2d::prelude::*;
use tilepoly_formats::ReadOptions;
use tilepoly_rapier::{load_colliders, ColliderShape, RapierOptions};

#[test]
fn a_tiled_map_becomes_colliders_in_its_pixels() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/maps/tiled-examples/perspective_walls.tmx"
    );
    let maps = load_colliders(path, &ReadOptions::default(), &RapierOptions::default()).unwrap();
    let [classes] = maps.as_slice() else {
        panic!("one map")
    };
    let (name, colliders) = &classes[0];
    assert_eq!(name, "solid");
    // One oriented polyline per polygon, inside the map's 32 × 32 tiles of 31 px.
    let mut set = ColliderSet::new();
    for c in colliders {
        set.insert(c.clone());
    }
    assert!(!set.is_empty());
    for (_, c) in set.iter() {
        let aabb = c.compute_aabb();
        assert!(aabb.mins.x >= 0.0 && aabb.mins.y >= 0.0);
        assert!(aabb.maxs.x <= 32.0 * 31.0 && aabb.maxs.y <= 32.0 * 31.0);
    }
    // Rects from the same file: one cuboid per rectangle.
    let rects = RapierOptions::default().with_shape(ColliderShape::Rects);
    let maps = load_colliders(path, &ReadOptions::default(), &rects).unwrap();
    assert!(maps[0][0].1.len() >= colliders.len());
}
