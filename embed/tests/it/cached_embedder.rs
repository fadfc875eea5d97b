//! The caches in front of the real model: each distinct string reaches the model once.

use crate::common;

use beliefnav_embed::{cosine, CachedEmbedder, DiskCache};

#[test]
fn each_distinct_word_is_embedded_once() {
    let mut embedder = CachedEmbedder::new(common::model_dir());
    assert!(!embedder.model_loaded(), "the model loads lazily");
    let v = embedder
        .embed(&["office", "lobby", "office", "kitchen", "lobby"])
        .expect("embedding");
    assert_eq!(embedder.embedded_count(), 3);
    assert_eq!(v.len(), 5);
    assert_eq!(v[0], v[2]);
    assert_eq!(v[1], v[4]);
    embedder
        .embed(&["kitchen", "office", "stairs"])
        .expect("embedding");
    assert_eq!(embedder.embedded_count(), 4, "only `stairs` is new");
    let set = embedder.embed_set(&["stairs", "lobby"]).expect("embedding");
    assert_eq!(embedder.embedded_count(), 4);
    assert_eq!(set.len(), 2);
    assert!(cosine(&set["stairs"], embedder.get("stairs").expect("in memory")) > 0.9999);
}

#[test]
fn a_second_load_of_the_same_map_does_not_re_embed() {
    let cache_dir = tempfile::tempdir().expect("tempdir");
    let map_words = [
        "Room 270",
        "restroom",
        "cafeteria",
        "main lobby",
        "restroom",
        "workspace",
    ];

    let mut first =
        CachedEmbedder::new(common::model_dir()).with_disk_cache(DiskCache::new(cache_dir.path()));
    let a = first.embed_set(&map_words).expect("embedding");
    assert_eq!(first.embedded_count(), 5);
    assert!(
        first.last_cache_error().is_none(),
        "{:?}",
        first.last_cache_error()
    );

    // A new embedder, as in a new process: nothing in memory, same disk cache.
    let mut second =
        CachedEmbedder::new(common::model_dir()).with_disk_cache(DiskCache::new(cache_dir.path()));
    let mut shuffled = map_words;
    shuffled.reverse();
    let b = second.embed_set(&shuffled).expect("embedding");
    assert_eq!(
        second.embedded_count(),
        0,
        "everything came from the disk cache"
    );
    assert!(
        !second.model_loaded(),
        "a fully cached map never loads the model"
    );
    assert_eq!(a, b);

    // Different content is a different key; `restroom` is in memory since the disk hit, so
    // only `kitchen` reaches the model.
    second
        .embed_set(&["restroom", "kitchen"])
        .expect("embedding");
    assert_eq!(second.embedded_count(), 1);
    assert!(second.model_loaded());
}
