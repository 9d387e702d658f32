//! Files in the cluster's object store: put from and get into the local data directory.

use std::path::Path;

use anyhow::Context;
use async_nats::jetstream::object_store::{self, ObjectStore};

/// The cluster's object store (`sph_files`).
pub struct Files(pub ObjectStore);

impl std::fmt::Debug for Files {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Files(sph_files)")
    }
}

/// Uploads the file at `path` as `name` (replacing an earlier one, atomically for readers).
pub async fn put(files: &Files, name: &str, path: &Path) -> anyhow::Result<u64> {
    let mut file = tokio::fs::File::open(path)
        .await
        .with_context(|| format!("opening {}", path.display()))?;
    let info = files
        .0
        .put(name, &mut file)
        .await
        .with_context(|| format!("uploading {name}"))?;
    Ok(info.size as u64)
}

/// Uploads `bytes` as `name`.
pub async fn put_bytes(files: &Files, name: &str, bytes: &[u8]) -> anyhow::Result<()> {
    let mut reader = bytes;
    files
        .0
        .put(name, &mut reader)
        .await
        .with_context(|| format!("uploading {name}"))?;
    Ok(())
}

/// Downloads `name` into `path` (through a temporary file beside it, renamed when whole);
/// whether it existed.
pub async fn get(files: &Files, name: &str, path: &Path) -> anyhow::Result<bool> {
    let mut object = match files.0.get(name).await {
        Ok(object) => object,
        Err(e) if e.kind() == object_store::GetErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(e).with_context(|| format!("downloading {name}")),
    };
    if let Some(dir) = path.parent() {
        tokio::fs::create_dir_all(dir).await?;
    }
    let part = path.with_extension("download");
    let mut file = tokio::fs::File::create(&part)
        .await
        .with_context(|| format!("creating {}", part.display()))?;
    tokio::io::copy(&mut object, &mut file)
        .await
        .with_context(|| format!("downloading {name}"))?;
    file.sync_all().await?;
    drop(file);
    tokio::fs::rename(&part, path).await?;
    Ok(true)
}

/// Downloads `name` as text.
pub async fn get_text(files: &Files, name: &str) -> anyhow::Result<Option<String>> {
    use tokio::io::AsyncReadExt;
    let mut object = match files.0.get(name).await {
        Ok(object) => object,
        Err(e) if e.kind() == object_store::GetErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("downloading {name}")),
    };
    let mut text = String::new();
    object.read_to_string(&mut text).await?;
    Ok(Some(text))
}

/// Deletes `name`, if it exists.
pub async fn delete(files: &Files, name: &str) {
    if let Err(e) = files.0.delete(name).await {
        if e.kind() != object_store::DeleteErrorKind::NotFound {
            tracing::warn!(object = name, error = %e, "object not deleted");
        }
    }
}
