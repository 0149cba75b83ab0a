//! The shared-memory leak check: a census of the files one iceoryx2 prefix (domain) owns.
//!
//! iceoryx2 0.10 keeps its shared-memory segments in `/dev/shm` and its node and service
//! descriptions under `/tmp/iceoryx2` (`nodes/`, `services/`); every one of those files is
//! named with the domain's prefix first (`<prefix><hash>.<kind>`). A census counts the
//! regular files under those roots whose *file name* starts with the prefix, and their total
//! size. Taken at the start and at the end of a soak with the same processes alive, the two
//! must be equal: more files at the end means something creates ports, services or nodes
//! per cycle and never removes them.

use std::path::{Path, PathBuf};

use serde::Serialize;

/// Where iceoryx2 0.10 puts its files with the default configuration.
pub fn default_roots() -> Vec<PathBuf> {
    vec![PathBuf::from("/dev/shm"), PathBuf::from("/tmp/iceoryx2")]
}

/// How deep the census descends below each root (iceoryx2 uses two levels).
const MAX_DEPTH: usize = 4;
/// At most this many file names are kept for the report (the counts are always exact).
const MAX_NAMES: usize = 64;

/// The files of one prefix at one moment.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct Census {
    /// Regular files whose name starts with the prefix.
    pub files: usize,
    /// Their total size (bytes, as `stat` reports it).
    pub bytes: u64,
    /// Their paths (at most the first 64, sorted).
    pub names: Vec<String>,
}

impl Census {
    /// Files of `prefix` under each of `roots` (missing roots count as empty).
    pub fn take(prefix: &str, roots: &[PathBuf]) -> Census {
        let mut census = Census::default();
        if prefix.is_empty() {
            return census;
        }
        for root in roots {
            walk(root, prefix, 0, &mut census);
        }
        census.names.sort();
        census.names.truncate(MAX_NAMES);
        census
    }

    /// Names present in `self` but not in `before` (within the kept names).
    pub fn new_since(&self, before: &Census) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| !before.names.contains(n))
            .cloned()
            .collect()
    }
}

fn walk(dir: &Path, prefix: &str, depth: usize, census: &mut Census) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        let path = entry.path();
        if kind.is_dir() {
            if depth < MAX_DEPTH {
                walk(&path, prefix, depth + 1, census);
            }
        } else if kind.is_file() && entry.file_name().to_string_lossy().starts_with(prefix) {
            census.files += 1;
            census.bytes += entry.metadata().map_or(0, |m| m.len());
            if census.names.len() < 4 * MAX_NAMES {
                census.names.push(path.to_string_lossy().into_owned());
            }
        }
    }
}

/// Removes the files of `prefix` under `roots` (after a run in a domain of our own, once no
/// process uses it); returns how many were removed.
pub fn remove_all(prefix: &str, roots: &[PathBuf]) -> usize {
    if prefix.is_empty() {
        return 0;
    }
    let mut census = Census::default();
    for root in roots {
        walk(root, prefix, 0, &mut census);
    }
    census
        .names
        .iter()
        .filter(|p| std::fs::remove_file(p).is_ok())
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(crate::proc::unique_name(tag));
        std::fs::create_dir_all(dir.join("nodes/sub")).unwrap();
        dir
    }

    #[test]
    fn counts_only_the_prefix_files_at_any_depth() {
        let dir = scratch("census");
        std::fs::write(dir.join("pfx_a.shm"), [0u8; 10]).unwrap();
        std::fs::write(dir.join("nodes/pfx_b.node"), [0u8; 5]).unwrap();
        std::fs::write(dir.join("nodes/sub/pfx_c"), []).unwrap();
        std::fs::write(dir.join("other_pfx_d"), [0u8; 7]).unwrap();
        let c = Census::take("pfx_", std::slice::from_ref(&dir));
        assert_eq!(c.files, 3);
        assert_eq!(c.bytes, 15);
        assert!(c.names.iter().all(|n| n.contains("pfx_")));
        std::fs::write(dir.join("pfx_new"), [0u8; 1]).unwrap();
        let later = Census::take("pfx_", std::slice::from_ref(&dir));
        assert_eq!(later.files, 4);
        assert_eq!(later.new_since(&c).len(), 1);
        assert_eq!(remove_all("pfx_", std::slice::from_ref(&dir)), 4);
        assert_eq!(Census::take("pfx_", std::slice::from_ref(&dir)).files, 0);
        assert!(dir.join("other_pfx_d").exists());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn empty_prefix_and_missing_root_count_nothing() {
        let missing = vec![PathBuf::from("/nonexistent/soak/census")];
        assert_eq!(Census::take("x", &missing).files, 0);
        assert_eq!(Census::take("", &default_roots()).files, 0);
        assert_eq!(remove_all("", &default_roots()), 0);
    }

    #[test]
    fn an_iceoryx2_node_and_service_show_up_under_their_prefix() {
        use ipc_types::ObstacleSnapshot;
        use node_runtime::transport::{Inbox, PrivateDomain, open_node};
        let domain = PrivateDomain::new("census").unwrap();
        let before = Census::take(domain.prefix(), &default_roots());
        {
            let node = open_node("census", domain.config()).unwrap();
            let _inbox = Inbox::<ObstacleSnapshot>::open(&node, "census").unwrap();
            let during = Census::take(domain.prefix(), &default_roots());
            assert!(
                during.files > before.files,
                "no files for {}: {during:?}",
                domain.prefix()
            );
        }
        let after = Census::take(domain.prefix(), &default_roots());
        assert!(after.files <= before.files + 1, "{after:?}");
    }
}
