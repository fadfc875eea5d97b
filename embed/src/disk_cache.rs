//! A content-addressed on-disk cache of the embeddings of a set of strings.
//!
//! The key is the sha256 of the model hash and the sorted, de-duplicated strings, so the same
//! map content with the same model always finds its file, and any change of either misses.
//! One file per key, `<key>.emb`, under `${XDG_CACHE_HOME:-$HOME/.cache}/beliefnav/embeddings/`
//! by default. Files are written to a temporary name and renamed, so readers never see half a
//! file; a file that fails any check (truncated, flipped bits, other version) is a miss.
//!
//! File layout, little-endian:
//! `b"BNEMB\x00\x00\x01"`, model hash (64 ASCII hex bytes), dim `u32`, count `u32`, then per
//! string in sorted order: byte length `u32`, UTF-8 bytes, `dim` × `f32`; last, the sha256 of
//! everything before it.

use std::collections::{BTreeSet, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use sha2::{Digest, Sha256};

use crate::model_dir::hex;

/// Largest cache file read: 1 GiB holds the vectors of about 700,000 strings.
const MAX_CACHE_FILE_BYTES: u64 = 1 << 30;

/// A cache file's bytes, or `None` for anything but a regular file within the size bound. It
/// is opened with `O_NONBLOCK` and checked on the open handle: a FIFO or `/dev/zero` planted
/// under the cache's name must neither block the load nor be read without end.
fn read_cache_file(path: &Path) -> Option<Vec<u8>> {
    use std::io::Read;
    let mut open = std::fs::OpenOptions::new();
    open.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        open.custom_flags(libc::O_NONBLOCK);
    }
    let file = open.open(path).ok()?;
    let meta = file.metadata().ok()?;
    if !meta.is_file() || meta.len() > MAX_CACHE_FILE_BYTES {
        return None;
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_CACHE_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .ok()?;
    (bytes.len() as u64 <= MAX_CACHE_FILE_BYTES).then_some(bytes)
}
use crate::EmbedError;

const MAGIC: &[u8; 8] = b"BNEMB\x00\x00\x01";
const EXTENSION: &str = "emb";

/// `${XDG_CACHE_HOME:-$HOME/.cache}`, empty variables counting as unset.
pub(crate) fn cache_home() -> Option<PathBuf> {
    let var = |name| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("XDG_CACHE_HOME").or_else(|| var("HOME").map(|h| h.join(".cache")))
}

/// Identifies one set of strings embedded by one model.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CacheKey {
    model_hash: String,
    digest: [u8; 32],
}

impl CacheKey {
    /// The key of the distinct strings of `strings` (order and repeats do not matter) embedded
    /// by the model whose `model.onnx` has sha256 `model_hash`.
    pub fn new<S: AsRef<str>>(model_hash: &str, strings: &[S]) -> CacheKey {
        let unique: BTreeSet<&str> = strings.iter().map(AsRef::as_ref).collect();
        CacheKey::from_sorted(model_hash, unique.into_iter())
    }

    fn from_sorted<'a>(model_hash: &str, sorted_unique: impl Iterator<Item = &'a str>) -> CacheKey {
        let mut h = Sha256::new();
        h.update(b"beliefnav-embed cache key v1\x00");
        // Length prefixes make the encoding unambiguous ("ab","c" differs from "a","bc").
        h.update((model_hash.len() as u64).to_le_bytes());
        h.update(model_hash.as_bytes());
        for s in sorted_unique {
            h.update((s.len() as u64).to_le_bytes());
            h.update(s.as_bytes());
        }
        CacheKey {
            model_hash: model_hash.to_string(),
            digest: h.finalize().into(),
        }
    }

    /// The key as 64 hex digits (also the file name, without extension).
    pub fn to_hex(&self) -> String {
        hex(&self.digest)
    }

    /// The model hash this key was made with.
    pub fn model_hash(&self) -> &str {
        &self.model_hash
    }
}

impl std::fmt::Display for CacheKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_hex())
    }
}

/// A folder of cached embedding sets.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DiskCache {
    dir: PathBuf,
}

impl DiskCache {
    /// A cache in `dir` (created on the first store).
    pub fn new(dir: impl Into<PathBuf>) -> DiskCache {
        DiskCache { dir: dir.into() }
    }

    /// `${XDG_CACHE_HOME:-$HOME/.cache}/beliefnav/embeddings`.
    pub fn default_dir() -> Result<PathBuf, EmbedError> {
        let home = cache_home().ok_or_else(|| {
            EmbedError::CacheStore(
                "neither XDG_CACHE_HOME nor HOME is set; give the cache a folder".into(),
            )
        })?;
        Ok(home.join("beliefnav").join("embeddings"))
    }

    /// A cache in [`DiskCache::default_dir`].
    pub fn at_default_dir() -> Result<DiskCache, EmbedError> {
        Ok(DiskCache::new(DiskCache::default_dir()?))
    }

    /// The cache folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the file for `key` lives.
    pub fn path_for(&self, key: &CacheKey) -> PathBuf {
        self.dir.join(format!("{}.{EXTENSION}", key.to_hex()))
    }

    /// The embeddings stored for `key`, or `None` when there is no file or it fails any check.
    pub fn load(&self, key: &CacheKey) -> Option<HashMap<String, Vec<f32>>> {
        let bytes = read_cache_file(&self.path_for(key))?;
        decode(&bytes, key)
    }

    /// Stores `embeddings` as the set of `key`, atomically; returns the file's path.
    ///
    /// `embeddings` must hold exactly the strings `key` was made from, all vectors of one
    /// length.
    pub fn store(
        &self,
        key: &CacheKey,
        embeddings: &HashMap<String, Vec<f32>>,
    ) -> Result<PathBuf, EmbedError> {
        let mut entries: Vec<(&String, &Vec<f32>)> = embeddings.iter().collect();
        entries.sort_by(|a, b| a.0.cmp(b.0));
        let recomputed =
            CacheKey::from_sorted(&key.model_hash, entries.iter().map(|(k, _)| k.as_str()));
        if recomputed != *key {
            return Err(EmbedError::CacheStore(format!(
                "the {} strings given are not the set the key {key} was made from",
                entries.len()
            )));
        }
        if key.model_hash.len() != 64 || !key.model_hash.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(EmbedError::CacheStore(format!(
                "model hash {:?} is not a sha256",
                key.model_hash
            )));
        }
        let dim = entries.first().map_or(0, |(_, v)| v.len());
        if entries.iter().any(|(_, v)| v.len() != dim) {
            return Err(EmbedError::CacheStore(
                "vectors of different lengths".into(),
            ));
        }
        let too_big =
            |what: &str| EmbedError::CacheStore(format!("{what} does not fit the file format"));
        let dim32 = u32::try_from(dim).map_err(|_| too_big("the vector length"))?;
        let count32 = u32::try_from(entries.len()).map_err(|_| too_big("the number of strings"))?;

        let mut buf = Vec::with_capacity(8 + 64 + 8 + entries.len() * (8 + 4 * dim) + 32);
        buf.extend_from_slice(MAGIC);
        buf.extend_from_slice(key.model_hash.as_bytes());
        buf.extend_from_slice(&dim32.to_le_bytes());
        buf.extend_from_slice(&count32.to_le_bytes());
        for (text, vector) in &entries {
            let len = u32::try_from(text.len()).map_err(|_| too_big("a string"))?;
            buf.extend_from_slice(&len.to_le_bytes());
            buf.extend_from_slice(text.as_bytes());
            for x in vector.iter() {
                buf.extend_from_slice(&x.to_le_bytes());
            }
        }
        let checksum: [u8; 32] = Sha256::digest(&buf).into();
        buf.extend_from_slice(&checksum);

        std::fs::create_dir_all(&self.dir).map_err(|e| EmbedError::io(&self.dir, e))?;
        let path = self.path_for(key);
        write_atomically(&path, &buf)?;
        Ok(path)
    }
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), EmbedError> {
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{file_name}.{}.{nanos}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        EmbedError::io(path, e)
    })
}

/// Parses a cache file; `None` on any inconsistency.
fn decode(bytes: &[u8], key: &CacheKey) -> Option<HashMap<String, Vec<f32>>> {
    let body_len = bytes.len().checked_sub(32)?;
    let (body, checksum) = bytes.split_at(body_len);
    if Sha256::digest(body).as_slice() != checksum {
        return None;
    }
    let mut r = Reader { bytes: body };
    if r.take(MAGIC.len())? != MAGIC {
        return None;
    }
    let model_hash = std::str::from_utf8(r.take(64)?).ok()?;
    if model_hash != key.model_hash {
        return None;
    }
    let dim = r.u32()? as usize;
    let count = r.u32()? as usize;
    let mut map = HashMap::with_capacity(count.min(body.len()));
    let mut order = Vec::with_capacity(count.min(body.len()));
    for _ in 0..count {
        let len = r.u32()? as usize;
        let text = std::str::from_utf8(r.take(len)?).ok()?.to_string();
        let raw = r.take(dim.checked_mul(4)?)?;
        let vector: Vec<f32> = raw
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        order.push(text.clone());
        if map.insert(text, vector).is_some() {
            return None;
        }
    }
    if !r.bytes.is_empty() {
        return None;
    }
    order.sort();
    if CacheKey::from_sorted(model_hash, order.iter().map(String::as_str)) != *key {
        return None;
    }
    Some(map)
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        if n > self.bytes.len() {
            return None;
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Some(head)
    }

    fn u32(&mut self) -> Option<u32> {
        let b = self.take(4)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}
