//! A read-only view of a whole file, memory-mapped where the system allows it.
//!
//! The optimized graph is 90 MB of f32 weights. Reading it into memory copies every byte once
//! more than ONNX Runtime needs (it repacks the weights anyway), and that copy was a third of
//! the session's start (creating it took 103 ms from a mapping and 149 ms from a `read`, best
//! of 9 at load average 8). Mapped pages come straight from the page cache.

use std::fs::File;
use std::path::Path;

/// A file's bytes: mapped, or read into memory when mapping fails.
pub(crate) struct Mapped {
    kind: Kind,
}

enum Kind {
    #[cfg(unix)]
    Map {
        ptr: *mut libc::c_void,
        len: usize,
    },
    Heap(Vec<u8>),
}

// SAFETY: the mapping is private and read-only and is only ever read through `&[u8]`; nothing
// about it is tied to the thread that made it.
unsafe impl Send for Mapped {}
unsafe impl Sync for Mapped {}

impl Mapped {
    /// The bytes of `path` if it is a regular file of at most `max_len` bytes, else `None`.
    /// Opened with `O_NONBLOCK` and checked on the open handle, so a FIFO under that name
    /// neither blocks nor is read.
    ///
    /// The file must not be truncated while it is mapped (a read past its new end would raise
    /// SIGBUS). The files mapped here are only ever replaced by `rename`, never rewritten in
    /// place, and a replaced file's pages stay valid for whoever still maps them.
    pub fn open(path: &Path, max_len: u64) -> Option<Mapped> {
        let mut options = std::fs::OpenOptions::new();
        options.read(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            options.custom_flags(libc::O_NONBLOCK);
        }
        let file = options.open(path).ok()?;
        let meta = file.metadata().ok()?;
        if !meta.is_file() || meta.len() == 0 || meta.len() > max_len {
            return None;
        }
        let len = usize::try_from(meta.len()).ok()?;
        #[cfg(unix)]
        if let Some(mapped) = map(&file, len) {
            return Some(mapped);
        }
        read(file, len)
    }

    /// The bytes.
    pub fn bytes(&self) -> &[u8] {
        match &self.kind {
            // SAFETY: `ptr` is a live mapping of `len` readable bytes until `drop`.
            #[cfg(unix)]
            Kind::Map { ptr, len } => unsafe { std::slice::from_raw_parts(ptr.cast::<u8>(), *len) },
            Kind::Heap(bytes) => bytes,
        }
    }
}

#[cfg(unix)]
fn map(file: &File, len: usize) -> Option<Mapped> {
    use std::os::fd::AsRawFd;
    // SAFETY: a fresh private read-only mapping of an open file; the fd may be closed after
    // mmap returns (the mapping keeps its own reference).
    let ptr = unsafe {
        libc::mmap(
            std::ptr::null_mut(),
            len,
            libc::PROT_READ,
            libc::MAP_PRIVATE,
            file.as_raw_fd(),
            0,
        )
    };
    (ptr != libc::MAP_FAILED).then_some(Mapped {
        kind: Kind::Map { ptr, len },
    })
}

fn read(file: File, len: usize) -> Option<Mapped> {
    use std::io::Read;
    let mut bytes = Vec::with_capacity(len);
    file.take(len as u64).read_to_end(&mut bytes).ok()?;
    (bytes.len() == len).then_some(Mapped {
        kind: Kind::Heap(bytes),
    })
}

impl Drop for Mapped {
    fn drop(&mut self) {
        #[cfg(unix)]
        if let Kind::Map { ptr, len } = self.kind {
            // SAFETY: unmapping the mapping made in `map`, once; no slice of it outlives
            // `self` (`bytes` borrows `self`).
            unsafe {
                libc::munmap(ptr, len);
            }
        }
    }
}
