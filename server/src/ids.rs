//! Job ids: ULIDs (26 characters of Crockford base32), unique and sortable by creation time, so
//! the job list orders newest first by sorting ids. Ids taken from a URL are checked to be in
//! canonical form before they name a directory.

use std::sync::Mutex;

use ulid::{Generator, Ulid};

/// Monotonic: two ids made in the same millisecond still sort in creation order.
static GENERATOR: Mutex<Option<Generator>> = Mutex::new(None);

/// A new job id, greater than every id made before it by this process.
pub fn new_id() -> String {
    let mut generator = GENERATOR.lock().unwrap_or_else(|p| p.into_inner());
    let generator = generator.get_or_insert_with(Generator::new);
    // Overflow needs 2^80 ids within one millisecond; fall back to a fresh random id.
    generator
        .generate()
        .unwrap_or_else(|_| Ulid::new())
        .to_string()
}

/// Whether `id` is a job id in canonical form (and so safe as a path component).
pub fn is_valid(id: &str) -> bool {
    Ulid::from_string(id).is_ok_and(|u| u.to_string() == id)
}

/// The current time as RFC 3339 (UTC).
pub fn now_rfc3339() -> String {
    time::OffsetDateTime::now_utc()
        .format(&time::format_description::well_known::Rfc3339)
        .unwrap_or_else(|_| "1970-01-01T00:00:00Z".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_valid_increasing_and_unique() {
        let ids: Vec<String> = (0..1000).map(|_| new_id()).collect();
        assert!(ids.iter().all(|id| is_valid(id)));
        assert!(ids.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn non_canonical_ids_are_refused() {
        assert!(!is_valid("../etc"));
        assert!(!is_valid(""));
        assert!(!is_valid(&new_id().to_lowercase()));
    }

    #[test]
    fn timestamps_are_rfc3339() {
        let now = now_rfc3339();
        assert!(now.ends_with('Z') && now.contains('T'), "{now}");
    }
}
