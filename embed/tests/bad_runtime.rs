//! A libonnxruntime.so that cannot be loaded is an error, not a panic. (Its own test binary:
//! ONNX Runtime, once loaded, stays loaded for the whole process.)

use beliefnav_embed::{EmbedError, MiniLm, ModelDir};

const HASH: &str = "8199be6f699a395f99f89df973f9dc5285fbcfcdb2ae1a4e1201dab014f3d2a6";

#[test]
fn an_unloadable_runtime_is_an_error() {
    std::env::remove_var("ORT_DYLIB_PATH");
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut manifest = String::new();
    for name in ModelDir::FILES {
        std::fs::write(tmp.path().join(name), b"not a real file").expect("write");
        manifest.push_str(&format!("{HASH}  {name}\n"));
    }
    std::fs::write(tmp.path().join("MANIFEST"), manifest).expect("write");
    let dir = ModelDir::open(tmp.path()).expect("all files present");
    let err = MiniLm::load(&dir).expect_err("the library is not a shared object");
    assert!(matches!(err, EmbedError::OnnxRuntime { .. }), "{err:?}");
    assert!(err.to_string().contains("libonnxruntime.so"), "{err}");
    // Trying again gives the same error (a failed load is not remembered as success).
    assert!(matches!(
        MiniLm::load(&dir),
        Err(EmbedError::OnnxRuntime { .. })
    ));
}
