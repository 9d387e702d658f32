//! Embeds the dashboard (`web/assets/**`) into `sphd`: writes `$OUT_DIR/web_assets.rs`, a table
//! of every file's path, bytes (`include_bytes!`) and ETag, so that `cargo build` needs neither
//! Node nor the files at run time. `rerun-if-changed` on the folder makes cargo scan it whole, so
//! a file added or removed (which `include_bytes!` alone would not notice) rebuilds the table.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("web")
        .join("assets");
    println!("cargo:rerun-if-changed={}", root.display());
    println!("cargo:rerun-if-changed=build.rs");
    let mut files = Vec::new();
    if root.is_dir() {
        collect(&root, &mut files);
    } else {
        println!(
            "cargo:warning=no dashboard at {}: sphd will answer 404 at /",
            root.display()
        );
    }
    // Sorted as strings, the order in which sphd looks a path up (binary search).
    let mut entries: Vec<(String, &PathBuf)> = files
        .iter()
        .map(|file| {
            let relative = file
                .strip_prefix(&root)
                .expect("under the root")
                .to_str()
                .unwrap_or_else(|| panic!("{}: the name is not UTF-8", file.display()))
                .replace('\\', "/");
            (relative, file)
        })
        .collect();
    entries.sort();
    let mut table = String::from("&[\n");
    for (relative, file) in entries {
        let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let absolute = file.to_str().expect("checked above");
        writeln!(
            table,
            "    Asset {{ path: {relative:?}, bytes: include_bytes!({absolute:?}), etag: {:?} }},",
            etag(&bytes)
        )
        .expect("writing to a String");
    }
    table.push(']');
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("web_assets.rs"), table).expect("writing web_assets.rs");
}

/// Every file under `dir`, hidden ones (`.gitkeep`, editors' files) left out.
fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries {
        let entry = entry.unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        let path = entry.path();
        if entry.file_name().to_string_lossy().starts_with('.') {
            continue;
        }
        if path.is_dir() {
            collect(&path, files);
        } else {
            files.push(path);
        }
    }
}

/// A strong ETag from the content: its length and 64-bit FNV-1a hash, which changes with any
/// byte (a cache key, not a defence against anyone choosing colliding files).
fn etag(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("\"{:x}-{hash:016x}\"", bytes.len())
}
