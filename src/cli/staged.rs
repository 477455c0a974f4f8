//! Output files written under a temporary name beside their destination and renamed into
//! place when the command succeeds: a failed run leaves no stub (a header-only CSV, a
//! recording without its footer), and an unwritable destination fails before any work.

use std::path::{Path, PathBuf};

use anyhow::Context;

/// A file being written; [`Staged::commit`] gives it its name, dropping it deletes it.
#[derive(Debug)]
pub struct Staged {
    partial: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staged {
    /// Creates the temporary file now, so a missing directory or a read-only one is told
    /// before the run starts.
    pub fn create(target: &Path) -> anyhow::Result<Staged> {
        // The extension stays last: some writers (the PNG encoder) choose the format by it.
        let stem = target.file_stem().with_context(|| format!("{}: not a file name", target.display()))?.to_string_lossy();
        let name = match target.extension() {
            Some(ext) => format!(".{stem}.partial.{}", ext.to_string_lossy()),
            None => format!(".{stem}.partial"),
        };
        let partial = target.with_file_name(name);
        std::fs::File::create(&partial).with_context(|| format!("cannot write {}", target.display()))?;
        Ok(Staged { partial, target: target.to_path_buf(), committed: false })
    }

    /// Where to write meanwhile.
    pub fn path(&self) -> &Path {
        &self.partial
    }

    /// The name it will have.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the finished file to its destination.
    pub fn commit(mut self) -> anyhow::Result<()> {
        std::fs::rename(&self.partial, &self.target).with_context(|| format!("cannot write {}", self.target.display()))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

/// [`Staged::create`] for an optional output.
pub fn stage(target: Option<&PathBuf>) -> anyhow::Result<Option<Staged>> {
    target.map(|t| Staged::create(t)).transpose()
}

#[cfg(test)]
mod tests {
    use super::Staged;

    #[test]
    fn only_a_committed_file_takes_its_name() {
        let dir = std::env::temp_dir().join(format!("gaitlab-staged-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (kept, dropped) = (dir.join("kept.csv"), dir.join("dropped.csv"));
        let s = Staged::create(&kept).unwrap();
        std::fs::write(s.path(), "a,b\n").unwrap();
        s.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&kept).unwrap(), "a,b\n");
        let s = Staged::create(&dropped).unwrap();
        let partial = s.path().to_path_buf();
        assert!(partial.exists());
        drop(s);
        assert!(!partial.exists() && !dropped.exists());
        assert!(Staged::create(&dir.join("missing").join("x.csv")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
