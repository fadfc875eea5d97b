//! DiskCache on its own (no model needed): round trip, keys, and damaged files as misses.

use std::collections::HashMap;

use beliefnav_embed::{CacheKey, DiskCache};

const HASH: &str = "8199be6f699a395f99f89df973f9dc5285fbcfcdb2ae1a4e1201dab014f3d2a6";

fn sample() -> HashMap<String, Vec<f32>> {
    [
        ("restroom", 0.25f32),
        ("room 270", -1.5),
        ("café", 3.0),
        ("", 0.0),
    ]
    .into_iter()
    .map(|(k, x)| {
        (
            k.to_string(),
            (0..384).map(|i| x + i as f32 * 1e-3).collect(),
        )
    })
    .collect()
}

fn keys(map: &HashMap<String, Vec<f32>>) -> Vec<&str> {
    map.keys().map(String::as_str).collect()
}

#[test]
fn round_trip() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cache = DiskCache::new(tmp.path().join("nested/embeddings"));
    let map = sample();
    let key = CacheKey::new(HASH, &keys(&map));
    assert!(cache.load(&key).is_none(), "empty cache misses");
    let path = cache.store(&key, &map).expect("store");
    assert_eq!(path, cache.path_for(&key));
    assert_eq!(cache.load(&key), Some(map));
    let leftovers: Vec<_> = std::fs::read_dir(cache.dir())
        .expect("read dir")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn key_ignores_order_and_repeats_but_not_content_or_model() {
    let k = CacheKey::new(HASH, &["a", "b", "c"]);
    assert_eq!(k, CacheKey::new(HASH, &["c", "a", "b", "a"]));
    assert_ne!(k, CacheKey::new(HASH, &["a", "b"]));
    assert_ne!(
        CacheKey::new(HASH, &["ab", "c"]),
        CacheKey::new(HASH, &["a", "bc"])
    );
    assert_ne!(k, CacheKey::new(&"0".repeat(64), &["a", "b", "c"]));
    assert_eq!(k.to_hex().len(), 64);
    assert_eq!(k.model_hash(), HASH);
}

#[test]
fn corrupt_files_are_misses() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cache = DiskCache::new(tmp.path());
    let map = sample();
    let key = CacheKey::new(HASH, &keys(&map));
    let path = cache.store(&key, &map).expect("store");
    let good = std::fs::read(&path).expect("read");

    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x40;
    let damaged: Vec<(&str, Vec<u8>)> = vec![
        ("empty", Vec::new()),
        ("truncated", good[..good.len() - 7].to_vec()),
        ("one bit flipped", flipped),
        ("garbage", b"definitely not an embedding file".repeat(10)),
        ("trailing bytes", [good.as_slice(), b"x"].concat()),
    ];
    for (what, bytes) in damaged {
        std::fs::write(&path, bytes).expect("write");
        assert!(cache.load(&key).is_none(), "{what} file should be a miss");
    }

    // A valid file for another set, renamed to this key, is a miss too.
    let other = HashMap::from([("kitchen".to_string(), vec![1.0f32; 384])]);
    let other_key = CacheKey::new(HASH, &["kitchen"]);
    let other_path = cache.store(&other_key, &other).expect("store");
    std::fs::rename(&other_path, &path).expect("rename");
    assert!(
        cache.load(&key).is_none(),
        "a file of another set should be a miss"
    );

    // Storing again repairs the entry.
    cache.store(&key, &map).expect("store");
    assert_eq!(cache.load(&key), Some(map));
}

#[test]
fn store_refuses_embeddings_of_another_set() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cache = DiskCache::new(tmp.path());
    let map = sample();
    let key = CacheKey::new(HASH, &["restroom"]);
    assert!(cache.store(&key, &map).is_err());
    let mut uneven = sample();
    uneven.insert("short".into(), vec![0.0; 3]);
    assert!(cache
        .store(&CacheKey::new(HASH, &keys(&uneven)), &uneven)
        .is_err());
}

#[test]
fn a_fifo_or_device_under_the_cache_name_is_a_miss_not_a_hang() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cache = DiskCache::new(dir.path());
    let map = sample();
    let names = keys(&map);
    let key = CacheKey::new(HASH, &names);
    let path = cache.path_for(&key);
    let made = std::process::Command::new("mkfifo")
        .arg(&path)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    // Opening a FIFO for reading blocks until a writer comes: the load must not wait.
    let (tx, rx) = std::sync::mpsc::channel();
    let c = DiskCache::new(dir.path());
    std::thread::spawn(move || {
        let _ = tx.send(c.load(&key).is_none());
    });
    let miss = rx
        .recv_timeout(std::time::Duration::from_secs(20))
        .expect("the load returned (it did not block on the FIFO)");
    assert!(miss, "a FIFO is no cache file");
    // /dev/zero, which never ends, as the cache file: a miss too.
    std::fs::remove_file(&path).expect("remove FIFO");
    std::os::unix::fs::symlink("/dev/zero", &path).expect("symlink");
    assert!(cache.load(&CacheKey::new(HASH, &names)).is_none());
}
