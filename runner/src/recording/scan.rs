//! Reading an MCAP file's records linearly: a finished file, a cut one (lenient), or one still
//! being written (up to its last complete record).

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::ops::ControlFlow;
use std::path::Path;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::Tail;
use crate::recorder::RecordError;

/// Largest read handed to the reader at once (it asks again for the rest).
const READ_SIZE_LIMIT: usize = 4 << 20;

/// Reads `path`'s records linearly, handing each to `f`. A lenient read ends at the first record
/// that cannot be read instead of failing; errors of `f` always propagate.
pub(crate) fn scan_records(
    path: &Path,
    lenient: bool,
    f: impl FnMut(Record<'_>) -> Result<ControlFlow<()>, RecordError>,
) -> Result<Tail, RecordError> {
    scan_file(File::open(path)?, lenient, None, f)
}

/// A file still being written, read only up to the end of its last complete top-level record.
/// The mcap writer streams a chunk behind a placeholder header (length `!0`) and writes the
/// real header once the chunk is complete (its data is in the file by then: the `BufWriter`
/// writes its buffer out before seeking back), so a reader that ran into the open chunk would
/// take it for a corrupt one.
struct Growing {
    file: File,
    /// Where the next read starts.
    pos: u64,
    /// The end of the last complete record (of the magic, at first).
    end: u64,
}

/// The opcode and length of a record.
const RECORD_HEAD: usize = 9;

impl Growing {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.pos == self.end {
            self.advance()?;
        }
        let n = usize::try_from(self.end - self.pos).map_or(buf.len(), |n| n.min(buf.len()));
        if n == 0 {
            return Ok(0);
        }
        self.file.seek(SeekFrom::Start(self.pos))?;
        let n = self.file.read(&mut buf[..n])?;
        self.pos += n as u64;
        Ok(n)
    }

    /// Moves `end` past the next record if it is all in the file.
    fn advance(&mut self) -> std::io::Result<()> {
        let len = self.file.metadata()?.len();
        if self.end == 0 {
            if len >= mcap::MAGIC.len() as u64 {
                self.end = mcap::MAGIC.len() as u64;
            }
            return Ok(());
        }
        let mut head = [0u8; RECORD_HEAD];
        self.file.seek(SeekFrom::Start(self.end))?;
        let mut got = 0;
        while got < RECORD_HEAD {
            match self.file.read(&mut head[got..])? {
                0 => return Ok(()),
                n => got += n,
            }
        }
        let record_len = u64::from_le_bytes(head[1..].try_into().expect("8 bytes"));
        let end = (record_len != u64::MAX)
            .then(|| self.end.checked_add(RECORD_HEAD as u64 + record_len))
            .flatten();
        if let Some(end) = end.filter(|&end| end <= len) {
            if head[0] == mcap::records::op::CHUNK && !self.chunk_header_is_written(record_len)? {
                return Ok(());
            }
            self.end = end;
        }
        Ok(())
    }

    /// Whether the chunk at `end`, `record_len` long by its length field, has its real header
    /// in full: its `compressed_size`, the header's last field, must be what the length leaves
    /// for the data. The writer overwrites the placeholder header with one `write`, but a read
    /// racing it can see the new length before the rest (the CI of 2026-12-18 read a chunk
    /// whose sizes were still the placeholder's `!0`); the bytes land in file order, so a
    /// consistent last field means the fields before it are written too.
    fn chunk_header_is_written(&mut self, record_len: u64) -> std::io::Result<bool> {
        // message_start_time, message_end_time, uncompressed_size, uncompressed_crc, and the
        // compression name's length.
        const FIXED: usize = 8 + 8 + 8 + 4 + 4;
        let mut fixed = [0u8; FIXED];
        self.file
            .seek(SeekFrom::Start(self.end + RECORD_HEAD as u64))?;
        self.file.read_exact(&mut fixed)?;
        let name_len = u64::from(u32::from_le_bytes(
            fixed[FIXED - 4..].try_into().expect("4 bytes"),
        ));
        let header_len = FIXED as u64 + name_len + 8;
        if header_len > record_len {
            return Ok(false);
        }
        self.file.seek(SeekFrom::Start(
            self.end + RECORD_HEAD as u64 + header_len - 8,
        ))?;
        let mut size = [0u8; 8];
        self.file.read_exact(&mut size)?;
        Ok(u64::from_le_bytes(size) == record_len - header_len)
    }
}

/// [`scan_records`] over an open file. With `follow`, the file may still be growing: it is read
/// up to its last complete record, and there `follow()` is asked whether to wait for more (it
/// does the waiting and returns `true`) or to stop (`false`). Without it, a record claiming
/// more bytes than the file has left ends the read as truncated before anything is allocated
/// for it.
pub(crate) fn scan_file(
    file: File,
    lenient: bool,
    mut follow: Option<&mut dyn FnMut() -> bool>,
    mut f: impl FnMut(Record<'_>) -> Result<ControlFlow<()>, RecordError>,
) -> Result<Tail, RecordError> {
    let mut left = file.metadata()?.len();
    // A file being written grows past what it holds now: its records are only read once they
    // are complete in the file (`Growing`), so only a finished file's size bounds them.
    let limit = record_length_limit(if follow.is_some() { u64::MAX } else { left });
    let (mut plain, mut growing) = match follow {
        Some(_) => (
            None,
            Some(Growing {
                file,
                pos: 0,
                end: 0,
            }),
        ),
        None => (Some(file), None),
    };
    let options = LinearReaderOptions::default()
        .with_record_length_limit(limit)
        .with_prevalidate_chunk_crcs(true)
        .with_skip_end_magic(lenient);
    let mut reader = LinearReader::new_with_options(options);
    let bad = |e: mcap::McapError| -> Result<Tail, RecordError> {
        if lenient {
            Ok(Tail::Truncated {
                reason: e.to_string(),
            })
        } else {
            Err(e.into())
        }
    };
    while let Some(event) = reader.next_event() {
        match event {
            Err(e) => return bad(e),
            Ok(LinearReadEvent::ReadRequest(need)) => {
                // A record is never longer than the rest of the file: a corrupt length field
                // must end the read, not become an allocation (fuzzing found one of 16 PB).
                if follow.is_none() && need as u64 > left {
                    return bad(mcap::McapError::UnexpectedEof);
                }
                let n = loop {
                    let buf = reader.insert(need.min(READ_SIZE_LIMIT));
                    let read = match (growing.as_mut(), plain.as_mut()) {
                        (Some(growing), _) => growing.read(buf),
                        (None, Some(file)) => file.read(buf),
                        (None, None) => Ok(0),
                    };
                    match read {
                        Ok(0) if follow.as_mut().is_some_and(|wait| wait()) => continue,
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => return Err(e.into()),
                    }
                };
                left = left.saturating_sub(n as u64);
                reader.notify_read(n);
            }
            Ok(LinearReadEvent::Record { opcode, data }) => {
                let record = match mcap::parse_record(opcode, data) {
                    Ok(r) => r,
                    Err(e) => return bad(e),
                };
                // With end magic optional, the footer is where a lenient read stops.
                let footer = matches!(record, Record::Footer(_));
                if f(record)?.is_break() {
                    return Ok(Tail::Stopped);
                }
                if footer && lenient {
                    return Ok(Tail::Complete);
                }
            }
        }
    }
    Ok(if lenient {
        Tail::Truncated {
            reason: "the file ends before its footer".into(),
        }
    } else {
        // A strict reader returns `None` only after the end magic, which follows the footer.
        Tail::Complete
    })
}

/// The longest record, compressed or not, that a file of `file_len` bytes may hold: 64 times
/// the file, and at least 64 MiB. zstd shrinks a frame of float64 columns a few times (×3 on
/// the seeds of `fuzz/`, more for fields that are constant), never ×64, so no recording this
/// crate wrote reaches it; a corrupt length inside a chunk (fuzzing found one of 2^55 bytes)
/// is refused instead of allocated.
fn record_length_limit(file_len: u64) -> usize {
    let limit = file_len.saturating_mul(64).max(64 << 20);
    usize::try_from(limit).unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    /// A chunk record as the writer leaves it: the length field, then its header with
    /// `compressed_size` given, then `data`.
    fn chunk(compressed_size: u64, data: &[u8]) -> Vec<u8> {
        let name = b"zstd";
        let header_len = 8 + 8 + 8 + 4 + 4 + name.len() + 8;
        let mut out = vec![mcap::records::op::CHUNK];
        out.extend(((header_len + data.len()) as u64).to_le_bytes());
        out.extend([0u8; 8 + 8 + 8 + 4]);
        out.extend((name.len() as u32).to_le_bytes());
        out.extend(name);
        out.extend(compressed_size.to_le_bytes());
        out.extend(data);
        out
    }

    #[test]
    fn a_chunk_whose_header_is_half_rewritten_is_not_yet_complete() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("growing.mcap");
        let data = [7u8; 40];
        // The length is the real one, the sizes still the placeholder's: the race the writer's
        // one `write` of the header leaves a reader.
        let mut bytes = mcap::MAGIC.to_vec();
        bytes.extend(chunk(!0, &data));
        std::fs::write(&path, &bytes).unwrap();
        let mut growing = Growing {
            file: File::open(&path).unwrap(),
            pos: 0,
            end: 0,
        };
        growing.advance().unwrap();
        let start = mcap::MAGIC.len() as u64;
        assert_eq!(growing.end, start, "the magic");
        growing.advance().unwrap();
        assert_eq!(
            growing.end, start,
            "a chunk read while its header is rewritten"
        );
        // The header finished: the chunk is complete.
        let mut file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        file.write_all(&[mcap::MAGIC.to_vec(), chunk(data.len() as u64, &data)].concat())
            .unwrap();
        growing.advance().unwrap();
        assert_eq!(growing.end, bytes.len() as u64);
    }
}
