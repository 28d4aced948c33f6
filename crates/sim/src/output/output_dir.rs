//! An output folder written whole or not at all: every file goes into a
//! staging folder beside the target, which replaces the target only when
//! the run is complete.

use std::path::{Path, PathBuf};

use crate::error::ScenarioError;

/// The file that marks a folder as manip's output, which a later run may
/// replace.
pub const OUTPUT_MARKER: &str = ".manip-output";

/// A run's output folder, being written.
///
/// [`OutputDir::prepare`] checks the target and makes a staging folder beside
/// it; the run writes into [`OutputDir::path`]; [`OutputDir::commit`] puts it
/// in place of the target. Dropped without a commit (a failed run), the
/// staging folder is removed and the target is left as it was.
///
/// # Examples
/// ```
/// let target = std::env::temp_dir().join(format!("manip-doc-output-{}", std::process::id()));
/// let out = manip_sim::OutputDir::prepare(&target, false)?;
/// std::fs::write(out.path().join("summary.json"), "{}").unwrap();
/// assert!(!target.exists()); // nothing there until the run is complete
/// out.commit()?;
/// assert!(target.join("summary.json").exists());
/// # std::fs::remove_dir_all(&target).unwrap();
/// # Ok::<(), manip_sim::ScenarioError>(())
/// ```
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

fn io(path: &Path, e: &std::io::Error) -> ScenarioError {
    ScenarioError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl OutputDir {
    /// Checks `target` and makes the staging folder beside it.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] (exit code 2) when `target` is a file, or
    /// a folder with files that is not an earlier manip output (unless
    /// `force`); [`ScenarioError::Io`] when the staging folder cannot be made.
    pub fn prepare(target: &Path, force: bool) -> Result<OutputDir, ScenarioError> {
        let key = target.display().to_string();
        if target.exists() {
            if !target.is_dir() {
                return Err(ScenarioError::invalid(key, "not a directory"));
            }
            let mut entries = std::fs::read_dir(target).map_err(|e| io(target, &e))?;
            let empty = entries.next().is_none();
            if !empty && !target.join(OUTPUT_MARKER).exists() && !force {
                return Err(ScenarioError::invalid(
                    key,
                    "holds files that are not an earlier manip output; \
                     choose another --out, or --force to replace it",
                ));
            }
        }
        let name = target
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| io(&parent, &e))?;
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| io(&staging, &e))?;
        std::fs::write(staging.join(OUTPUT_MARKER), "written by manip\n")
            .map_err(|e| io(&staging, &e))?;
        Ok(OutputDir {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Where the run writes its files until the commit.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the output ends up in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Replaces the target (an earlier output, or nothing) by the complete
    /// output.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] when a rename or the removal of the earlier
    /// output fails; the new output is then left in the staging folder, whose
    /// path the error names.
    pub fn commit(mut self) -> Result<(), ScenarioError> {
        if self.target.exists() {
            let old = self.staging.with_extension("old");
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(&self.target, &old).map_err(|e| io(&self.target, &e))?;
            std::fs::rename(&self.staging, &self.target).map_err(|e| io(&self.staging, &e))?;
            std::fs::remove_dir_all(&old).map_err(|e| io(&old, &e))?;
        } else {
            std::fs::rename(&self.staging, &self.target).map_err(|e| io(&self.staging, &e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}
