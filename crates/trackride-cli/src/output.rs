//! Output folders: atomic writes, and a record of what trackride wrote.
//!
//! The rules, for every command that writes files:
//!
//! - trackride writes into a folder it created (it holds the marker
//!   [`MARKER`]), an empty folder, or, with `--force`, any other folder.
//! - The marker records every file trackride wrote there, with its size and
//!   content hash (XXH3-64). trackride replaces or deletes a file only if the
//!   marker lists it and its content is unchanged; a file it did not write,
//!   or one changed since, is never replaced (the run is refused before it
//!   starts writing) and never deleted (it is kept and reported).
//! - It never follows a symbolic link to write or delete: a link where a file
//!   or subfolder would go is refused.
//! - Every file is written to a temporary name in the same folder, synced and
//!   renamed into place, so a reader never sees half a file. The temporary
//!   names are recorded in the marker before they are created, so a later run
//!   into the folder removes what a killed run left.
//! - A journal (a study's `variants.csv`, one line per finished variant) is
//!   the one file written in place: it is recorded as a journal before its
//!   first line, appended line by line, and replaced atomically by the whole
//!   file at the end of the run.
//! - At the end of a run, the files of an earlier run that this run did not
//!   write again (a `cross_*.csv` of an earlier `--cross`, a table the report
//!   no longer has) are removed, if unchanged.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::io::{Read, Write};
use std::path::{Component, Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::usage::UsageError;

/// Name of the marker file that records what trackride wrote into a folder.
pub const MARKER: &str = ".trackride-output";

/// Part of every temporary file name trackride makes.
const TMP_TAG: &str = ".trackride-tmp-";

/// Size and content hash of a file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Entry {
    size: u64,
    xxh3_64: String,
}

impl Entry {
    fn of(bytes: &[u8]) -> Self {
        Self {
            size: bytes.len() as u64,
            xxh3_64: format!("{:016x}", xxhash_rust::xxh3::xxh3_64(bytes)),
        }
    }
}

/// A file being written: its final name, its temporary name, and the entry
/// it will have.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Pending {
    file: String,
    temporary: String,
    #[serde(flatten)]
    entry: Entry,
}

/// The marker's content.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Record {
    #[serde(default)]
    note: String,
    #[serde(default)]
    written_by: String,
    /// Files trackride wrote, by path relative to the folder (`/`-separated).
    #[serde(default)]
    files: BTreeMap<String, Entry>,
    /// Files being written when the record was last saved.
    #[serde(default)]
    pending: Vec<Pending>,
    /// Journals: files trackride appends to as a run proceeds (a study's
    /// `variants.csv`), recorded before their first line, without a hash
    /// until written whole.
    #[serde(default, skip_serializing_if = "BTreeSet::is_empty")]
    journals: BTreeSet<String>,
}

const NOTE: &str = "This folder was written by trackride. It replaces or deletes only the \
                    files listed here, and only while their size and content hash are unchanged.";

/// What a path holds, without following a final symbolic link.
enum Found {
    Nothing,
    File(u64),
    Link,
    Folder,
    Other,
}

fn look(path: &Path) -> Result<Found> {
    match fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Found::Nothing),
        Err(e) => Err(e).with_context(|| format!("{}: cannot inspect", path.display())),
        Ok(m) if m.file_type().is_symlink() => Ok(Found::Link),
        Ok(m) if m.is_dir() => Ok(Found::Folder),
        Ok(m) if m.is_file() => Ok(Found::File(m.len())),
        Ok(_) => Ok(Found::Other),
    }
}

/// XXH3-64 of a file's content, read in blocks.
fn hash_file(path: &Path) -> Result<String> {
    let mut f = fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut h = xxhash_rust::xxh3::Xxh3::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = f
            .read(&mut buf)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(format!("{:016x}", h.digest()))
}

/// Whether the regular file at `path` has exactly this size and hash.
fn matches(path: &Path, size: u64, e: &Entry) -> Result<bool> {
    Ok(size == e.size && hash_file(path)? == e.xxh3_64)
}

/// Whether the process that made a temporary file may still be running.
fn pid_alive(temporary: &str) -> bool {
    let Some(pid) = temporary
        .rsplit(TMP_TAG)
        .next()
        .and_then(|p| p.parse::<u32>().ok())
    else {
        return false;
    };
    pid != std::process::id() && Path::new("/proc").join(pid.to_string()).exists()
}

/// A folder prepared for writing.
pub struct OutputDir {
    /// Whether this run created the folder (removed again if the run ends
    /// without writing into it).
    created: bool,
    path: PathBuf,
    /// Files recorded before this run (what may be replaced or cleaned).
    previous: BTreeMap<String, Entry>,
    record: Record,
    /// Files written by this run.
    written: BTreeSet<String>,
}

impl OutputDir {
    /// Create `path` (and parents), or accept an existing folder that is
    /// empty, carries the marker, or `force` is set; remove the temporaries
    /// of an earlier killed run recorded in the marker; write the marker.
    ///
    /// Call it only once every argument has been checked: it creates the
    /// folder.
    ///
    /// # Errors
    /// [`UsageError`] when `path` is a file, or holds files trackride did
    /// not create and `force` is not set; an I/O error when the folder
    /// cannot be created or written.
    pub fn prepare(path: &Path, force: bool) -> Result<Self> {
        let mut record = Record::default();
        let mut created = false;
        if fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(UsageError(format!(
                "--out {}: is a symbolic link; trackride does not write through links: give the folder itself",
                path.display()
            ))
            .into());
        }
        if path.exists() {
            if !path.is_dir() {
                return Err(UsageError(format!(
                    "--out {}: exists and is not a folder",
                    path.display()
                ))
                .into());
            }
            let marker = path.join(MARKER);
            match look(&marker)? {
                Found::Nothing => {
                    let empty = fs::read_dir(path)
                        .with_context(|| format!("{}: cannot read folder", path.display()))?
                        .next()
                        .is_none();
                    if !empty && !force {
                        return Err(UsageError(format!(
                            "--out {}: folder exists and was not created by trackride; choose another --out, or pass --force to write beside its files (trackride never replaces or deletes a file it did not write)",
                            path.display()
                        ))
                        .into());
                    }
                }
                Found::File(_) => {
                    // A marker that does not parse as trackride's record is
                    // not trackride's: the folder is the user's.
                    let text = fs::read_to_string(&marker).unwrap_or_default();
                    match serde_json::from_str::<Record>(&text) {
                        Ok(r) if r.written_by.starts_with("trackride") => record = r,
                        _ => {
                            return Err(UsageError(format!(
                                "{}: is not a trackride record (a file of yours?); trackride keeps it and will not write into this folder: move it away or choose another --out",
                                marker.display()
                            ))
                            .into());
                        }
                    }
                }
                _ => {
                    return Err(UsageError(format!(
                        "{}: is not a regular file; trackride will not write there",
                        marker.display()
                    ))
                    .into());
                }
            }
        } else {
            // The user chose the path: a folder that cannot be made there
            // (a file on the way, no permission) is their error.
            fs::create_dir_all(path).map_err(|e| {
                UsageError(format!(
                    "--out {}: cannot create folder: {e}",
                    path.display()
                ))
            })?;
            created = true;
        }
        let mut dir = Self {
            created,
            path: path.to_path_buf(),
            previous: BTreeMap::new(),
            record,
            written: BTreeSet::new(),
        };
        let had_pending = !dir.record.pending.is_empty();
        dir.recover_pending()?;
        dir.previous = dir.record.files.clone();
        dir.record.note = NOTE.into();
        dir.record.written_by = format!("trackride {}", env!("CARGO_PKG_VERSION"));
        // The marker is written with the first file (a run refused before
        // it writes leaves a foreign folder as it was), or now when a killed
        // run's record was just settled.
        if had_pending {
            dir.save()?;
        }
        Ok(dir)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Finish what a killed run left: its temporaries are removed, and a
    /// pending file that reached its place with the recorded content is
    /// recorded as written.
    fn recover_pending(&mut self) -> Result<()> {
        let mut still_running = Vec::new();
        for p in std::mem::take(&mut self.record.pending) {
            let Ok(tmp) = self.resolve(&p.temporary) else {
                continue;
            };
            // A temporary of a process that still exists (another run, or
            // one just killed and not yet reaped) stays recorded, so a later
            // run removes it.
            if pid_alive(&p.temporary) {
                still_running.push(p);
                continue;
            }
            if p.temporary.contains(TMP_TAG) && matches!(look(&tmp)?, Found::File(_)) {
                fs::remove_file(&tmp)
                    .with_context(|| format!("{}: cannot remove", tmp.display()))?;
            }
            if let Ok(target) = self.resolve(&p.file)
                && let Found::File(size) = look(&target)?
                && matches(&target, size, &p.entry)?
            {
                self.record.files.insert(p.file, p.entry);
            }
        }
        self.record.pending = still_running;
        // The marker's own temporary (not recorded: it writes the record).
        if let Ok(rd) = fs::read_dir(&self.path) {
            let prefix = format!(".{MARKER}{TMP_TAG}");
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with(&prefix)
                    && !pid_alive(&name)
                    && matches!(look(&e.path())?, Found::File(_))
                {
                    fs::remove_file(e.path())
                        .with_context(|| format!("{}: cannot remove", e.path().display()))?;
                }
            }
        }
        Ok(())
    }

    /// The path of `rel` (a `/`-separated relative name) inside the folder;
    /// every folder on the way must be a real folder, not a link.
    fn resolve(&self, rel: &str) -> Result<PathBuf> {
        let mut p = self.path.clone();
        let parts: Vec<&str> = rel.split('/').collect();
        for (i, part) in parts.iter().enumerate() {
            let ok = matches!(
                Path::new(part).components().next(),
                Some(Component::Normal(_))
            ) && Path::new(part).components().count() == 1;
            if !ok {
                anyhow::bail!("{rel}: not a plain relative file name");
            }
            p.push(part);
            if i + 1 < parts.len() {
                match look(&p)? {
                    Found::Folder | Found::Nothing => {}
                    Found::Link => {
                        return Err(UsageError(format!(
                            "{}: is a symbolic link; trackride does not write or delete through links",
                            p.display()
                        ))
                        .into());
                    }
                    _ => {
                        return Err(UsageError(format!(
                            "{}: exists and is not a folder",
                            p.display()
                        ))
                        .into());
                    }
                }
            }
        }
        Ok(p)
    }

    /// Refuse to replace `rel` unless it is absent or trackride's unchanged file.
    fn check_replace(&self, rel: &str, path: &Path) -> Result<()> {
        let refuse = |why: &str| -> Result<()> {
            Err(UsageError(format!(
                "{}: {why}; trackride keeps it and will not replace it: move it away or choose another --out",
                path.display()
            ))
            .into())
        };
        match look(path)? {
            Found::Nothing => Ok(()),
            Found::Link => refuse("is a symbolic link"),
            Found::Folder => refuse("is a folder"),
            Found::Other => refuse("is not a regular file"),
            Found::File(_) if self.record.journals.contains(rel) => Ok(()),
            // Written by this run: replaceable while it is as written.
            Found::File(size) if self.written.contains(rel) => match self.record.files.get(rel) {
                Some(e) if !matches(path, size, e)? => {
                    refuse("was changed since trackride wrote it")
                }
                _ => Ok(()),
            },
            Found::File(size) => match self.previous.get(rel) {
                None if self.written.contains(rel) => Ok(()),
                None => refuse("exists and was not written by trackride"),
                Some(e) if matches(path, size, e)? => Ok(()),
                Some(_) => refuse("was changed since trackride wrote it"),
            },
        }
    }

    /// Write the record atomically.
    fn save(&self) -> Result<()> {
        let text = serde_json::to_string_pretty(&self.record)?;
        write_atomic(&self.path.join(MARKER), text.as_bytes())?;
        Ok(())
    }

    /// Write one file atomically; see [`OutputDir::write_all`].
    ///
    /// # Errors
    /// As [`OutputDir::write_all`].
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        self.write_all(&[(name, bytes)])?;
        Ok(self.path.join(name))
    }

    /// Write files (names relative to the folder, `/`-separated, e.g.
    /// `tables/modes.csv`) atomically. Every name is checked first, so a
    /// refused name writes nothing; subfolders are created as needed.
    ///
    /// # Errors
    /// [`UsageError`] when a name would replace a file trackride did not
    /// write, a changed file, a link or a folder, or passes through a link;
    /// an I/O error when a file cannot be written.
    pub fn write_all(&mut self, files: &[(&str, &[u8])]) -> Result<()> {
        let mut targets = Vec::with_capacity(files.len());
        for (rel, _) in files {
            let path = self.resolve(rel)?;
            self.check_replace(rel, &path)?;
            targets.push(path);
        }
        let pid = std::process::id();
        let mine: Vec<Pending> = files
            .iter()
            .map(|(rel, bytes)| {
                let (folder, base) = rel.rsplit_once('/').unwrap_or(("", rel));
                let tmp = format!(".{base}{TMP_TAG}{pid}");
                Pending {
                    file: rel.to_string(),
                    temporary: if folder.is_empty() {
                        tmp
                    } else {
                        format!("{folder}/{tmp}")
                    },
                    entry: Entry::of(bytes),
                }
            })
            .collect();
        // Recorded before the first byte is written, so a killed run's
        // temporaries are known to the next run.
        self.record.pending.extend(mine.iter().cloned());
        self.save()?;
        for (path, (_, bytes)) in targets.iter().zip(files) {
            if let Some(parent) = path.parent() {
                fs::create_dir_all(parent)
                    .with_context(|| format!("{}: cannot create folder", parent.display()))?;
            }
            write_atomic(path, bytes)?;
        }
        self.record
            .pending
            .retain(|p| !mine.iter().any(|m| m.temporary == p.temporary));
        for p in mine {
            self.record.journals.remove(&p.file);
            self.written.insert(p.file.clone());
            self.record.files.insert(p.file, p.entry);
        }
        self.save()
    }

    /// Start writing `rel` (a `/`-separated relative name) as a stream, for
    /// a file too large to hold in memory: the bytes go to a temporary name
    /// in the same folder, recorded before the first byte is written, and
    /// reach `rel` only through [`OutputDir::commit`] (dropping the stream
    /// instead removes the temporary file).
    ///
    /// # Errors
    /// As [`OutputDir::write_all`] for the name; an I/O error when the
    /// temporary file cannot be created.
    pub fn stream(&mut self, rel: &str) -> Result<StreamedFile> {
        let target = self.resolve(rel)?;
        self.check_replace(rel, &target)?;
        self.start_stream(rel, target)
    }

    /// A scratch file for a run's intermediate data (samples kept for a
    /// second pass): written as a [`StreamedFile`], then read back through
    /// [`StreamedFile::into_scratch`], and removed when dropped. It lives
    /// under a temporary name beside the outputs (recorded, so a killed
    /// run's scratch is removed by the next run) and never becomes a file
    /// called `base`.
    ///
    /// # Errors
    /// An I/O error when it cannot be created.
    pub fn scratch(&mut self, base: &str) -> Result<StreamedFile> {
        let target = self.resolve(base)?;
        self.start_stream(base, target)
    }

    /// [`OutputDir::stream`] once the name is checked.
    fn start_stream(&mut self, rel: &str, target: PathBuf) -> Result<StreamedFile> {
        let (folder, base) = rel.rsplit_once('/').unwrap_or(("", rel));
        let tmp = format!(".{base}{TMP_TAG}{}", std::process::id());
        let temporary = if folder.is_empty() {
            tmp
        } else {
            format!("{folder}/{tmp}")
        };
        // Its content is not known yet: an entry no file matches, so a
        // killed run's temporary is removed and never adopted.
        let pending = Pending {
            file: rel.to_string(),
            temporary: temporary.clone(),
            entry: Entry {
                size: 0,
                xxh3_64: String::new(),
            },
        };
        self.record.pending.push(pending);
        self.save()?;
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent)
                .with_context(|| format!("{}: cannot create folder", parent.display()))?;
        }
        let tmp_path = self.resolve(&temporary)?;
        let file = fs::File::create(&tmp_path)
            .with_context(|| format!("{}: cannot create", tmp_path.display()))?;
        Ok(StreamedFile {
            rel: rel.to_string(),
            temporary,
            tmp_path,
            target,
            out: Some(std::io::BufWriter::with_capacity(1 << 20, file)),
            hash: xxhash_rust::xxh3::Xxh3::new(),
            size: 0,
            done: false,
        })
    }

    /// Put a finished stream in place: synced, recorded with its size and
    /// hash, then renamed to its name.
    ///
    /// # Errors
    /// When the file cannot be flushed, synced or renamed, or the record
    /// cannot be written.
    pub fn commit(&mut self, mut f: StreamedFile) -> Result<PathBuf> {
        let file = f
            .out
            .take()
            .expect("a stream is committed once")
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("{}: cannot write", f.tmp_path.display()))?;
        file.sync_all()
            .with_context(|| format!("{}: cannot sync", f.tmp_path.display()))?;
        drop(file);
        let entry = Entry {
            size: f.size,
            xxh3_64: format!("{:016x}", f.hash.digest()),
        };
        // The final entry is recorded before the rename, so a run killed
        // between the two leaves a file the next run knows as its own.
        for p in &mut self.record.pending {
            if p.temporary == f.temporary {
                p.entry = entry.clone();
            }
        }
        self.save()?;
        fs::rename(&f.tmp_path, &f.target)
            .with_context(|| format!("{}: cannot rename into place", f.target.display()))?;
        f.done = true;
        self.record.pending.retain(|p| p.temporary != f.temporary);
        self.record.journals.remove(&f.rel);
        self.written.insert(f.rel.clone());
        self.record.files.insert(f.rel.clone(), entry);
        self.save()?;
        Ok(f.target.clone())
    }

    /// Open the journal `rel` for appending: a file this or an earlier run
    /// of trackride recorded as a journal, or wrote whole and that is
    /// unchanged since, or no file yet. With `keep`, its content stays and
    /// is returned; without, it is emptied.
    ///
    /// # Errors
    /// [`UsageError`] when a file trackride did not write (or that was
    /// changed since) is there, or a link or folder; an I/O error when it
    /// cannot be opened.
    pub fn open_journal(&mut self, rel: &str, keep: bool) -> Result<(fs::File, String)> {
        let path = self.resolve(rel)?;
        let ours = self.record.journals.contains(rel);
        if !ours {
            self.check_replace(rel, &path)?;
        }
        let before = match look(&path)? {
            Found::File(_) if keep => fs::read_to_string(&path)
                .with_context(|| format!("{}: cannot read", path.display()))?,
            _ => String::new(),
        };
        self.record.files.remove(rel);
        self.record.journals.insert(rel.to_string());
        self.save()?;
        let mut f = fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .with_context(|| format!("{}: cannot open", path.display()))?;
        if !keep {
            f.set_len(0)
                .with_context(|| format!("{}: cannot empty", path.display()))?;
        }
        f.flush()?;
        Ok((f, before))
    }

    /// Whether `rel` is recorded as a journal (appended by a run that has
    /// not written it whole yet: an unfinished study).
    pub fn is_journal(&self, rel: &str) -> bool {
        self.record.journals.contains(rel)
    }

    /// The content of `rel` when it is a journal of an earlier run, or a
    /// file trackride wrote and that is unchanged since; `None` otherwise
    /// (no file, or not trackride's).
    ///
    /// # Errors
    /// When the file cannot be read.
    pub fn read_own(&self, rel: &str) -> Result<Option<String>> {
        let path = self.resolve(rel)?;
        let Found::File(size) = look(&path)? else {
            return Ok(None);
        };
        let ours = self.record.journals.contains(rel)
            || match self.previous.get(rel) {
                Some(e) => matches(&path, size, e)?,
                None => false,
            };
        if !ours {
            return Ok(None);
        }
        Ok(Some(fs::read_to_string(&path).with_context(|| {
            format!("{}: cannot read", path.display())
        })?))
    }

    /// End the run: remove the files an earlier run recorded that this run
    /// did not write, where they are unchanged; keep the others.
    ///
    /// Returns one note per file kept (changed since trackride wrote it, or
    /// replaced by a link or folder), for the caller to show as a warning.
    ///
    /// # Errors
    /// When a file cannot be removed or the record cannot be written.
    pub fn finish(&mut self) -> Result<Vec<String>> {
        let mut kept = Vec::new();
        // The streams and scratch files this run dropped are gone.
        let pid = std::process::id().to_string();
        let pending = std::mem::take(&mut self.record.pending);
        for p in pending {
            let mine = p.temporary.rsplit(TMP_TAG).next() == Some(pid.as_str());
            let gone = self
                .resolve(&p.temporary)
                .map(|t| !t.exists())
                .unwrap_or(true);
            if !(mine && gone) {
                self.record.pending.push(p);
            }
        }
        let stale: Vec<(String, Entry)> = self
            .previous
            .iter()
            .filter(|(rel, _)| !self.written.contains(*rel))
            .map(|(r, e)| (r.clone(), e.clone()))
            .collect();
        for (rel, entry) in stale {
            self.record.files.remove(&rel);
            let path = match self.resolve(&rel) {
                Ok(p) => p,
                Err(e) => {
                    kept.push(format!("kept {rel}: {e:#}"));
                    continue;
                }
            };
            match look(&path)? {
                Found::Nothing => {}
                Found::File(size) if matches(&path, size, &entry)? => {
                    fs::remove_file(&path)
                        .with_context(|| format!("{}: cannot remove", path.display()))?;
                }
                Found::File(_) => kept.push(format!(
                    "kept {}: an earlier run wrote it, and it was changed since",
                    path.display()
                )),
                _ => kept.push(format!(
                    "kept {}: an earlier run wrote a file there; it is now a link or folder",
                    path.display()
                )),
            }
        }
        self.save()?;
        Ok(kept)
    }
}

impl Drop for OutputDir {
    /// A folder this run created and never wrote an output into (the run
    /// failed after the folder was made, perhaps after streaming into
    /// temporaries, which their own drops remove) is removed again, with
    /// the record it holds; anything else in it keeps the folder.
    fn drop(&mut self) {
        if self.created && self.written.is_empty() {
            let _ = fs::remove_file(self.path.join(MARKER));
            let _ = fs::remove_dir(&self.path);
        }
    }
}

/// A file being written as a stream ([`OutputDir::stream`]): bytes are
/// counted and hashed as they go. Dropped without [`OutputDir::commit`],
/// its temporary file is removed.
pub struct StreamedFile {
    rel: String,
    temporary: String,
    tmp_path: PathBuf,
    target: PathBuf,
    /// Taken out when committed.
    out: Option<std::io::BufWriter<fs::File>>,
    hash: xxhash_rust::xxh3::Xxh3,
    size: u64,
    done: bool,
}

impl StreamedFile {
    /// The file's final path (for messages).
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// Finish writing a scratch file ([`OutputDir::scratch`]) and open it
    /// for reading.
    ///
    /// # Errors
    /// When it cannot be flushed or opened.
    pub fn into_scratch(mut self) -> Result<Scratch> {
        if let Some(mut out) = self.out.take() {
            out.flush()
                .with_context(|| format!("{}: cannot write", self.tmp_path.display()))?;
        }
        let file = fs::File::open(&self.tmp_path)
            .with_context(|| format!("{}: cannot read", self.tmp_path.display()))?;
        self.done = true;
        Ok(Scratch {
            file,
            path: self.tmp_path.clone(),
        })
    }
}

/// A scratch file open for reading; removed when dropped.
pub struct Scratch {
    file: fs::File,
    path: PathBuf,
}

impl Scratch {
    /// Read the little-endian f64 values at value index `index` into `out`.
    ///
    /// # Errors
    /// When the file cannot be read there.
    pub fn read_f64(&mut self, index: u64, out: &mut [f64]) -> Result<()> {
        use std::io::Seek;
        let mut bytes = vec![0u8; out.len() * 8];
        self.file
            .seek(std::io::SeekFrom::Start(index * 8))
            .and_then(|_| self.file.read_exact(&mut bytes))
            .with_context(|| format!("{}: cannot read", self.path.display()))?;
        for (v, b) in out.iter_mut().zip(bytes.chunks_exact(8)) {
            *v = f64::from_le_bytes(b.try_into().expect("8 bytes"));
        }
        Ok(())
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// Write `values` as little-endian f64 (what [`Scratch::read_f64`] reads).
///
/// # Errors
/// When `out` cannot be written.
pub fn write_f64(out: &mut impl Write, values: &[f64]) -> std::io::Result<()> {
    let mut bytes = Vec::with_capacity(values.len() * 8);
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    out.write_all(&bytes)
}

impl Write for StreamedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let Some(out) = &mut self.out else {
            return Err(std::io::Error::other("the file was committed"));
        };
        let n = out.write(buf)?;
        self.hash.update(&buf[..n]);
        self.size += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.out {
            Some(out) => out.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for StreamedFile {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_file(&self.tmp_path);
        }
    }
}

/// Refuse `flag PATH` (an output file named on the command line) whose
/// folder does not exist, before any work.
///
/// # Errors
/// [`UsageError`] naming `flag` and the folder.
pub fn check_parent_folder(flag: &str, path: &Path) -> Result<()> {
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(UsageError(format!(
            "{flag} {}: the folder {} does not exist",
            path.display(),
            parent.display()
        ))
        .into());
    }
    Ok(())
}

/// Write `bytes` to `target` through a temporary file in the same folder
/// (`.NAME.trackride-tmp-PID`), synced, then renamed into place.
///
/// # Errors
/// When the temporary file cannot be written, synced or renamed; the
/// temporary file is removed on failure.
pub fn write_atomic(target: &Path, bytes: &[u8]) -> Result<PathBuf> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    remove_stale_temporaries(dir, &name);
    let tmp = dir.join(format!(".{name}{TMP_TAG}{}", std::process::id()));
    let result = (|| -> Result<()> {
        let mut f =
            fs::File::create(&tmp).with_context(|| format!("{}: cannot create", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("{}: cannot write", tmp.display()))?;
        f.sync_all()
            .with_context(|| format!("{}: cannot sync", tmp.display()))?;
        fs::rename(&tmp, target)
            .with_context(|| format!("{}: cannot rename into place", target.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map(|()| target.to_path_buf())
}

/// Remove the temporary files an earlier [`write_atomic`] of `name` in
/// `dir` left behind when it was killed: regular files named exactly
/// `.NAME.trackride-tmp-PID` whose process is gone (trackride's own by
/// their name; anything else is left alone). Best effort: a file that
/// cannot be removed stays.
fn remove_stale_temporaries(dir: &Path, name: &str) {
    let prefix = format!(".{name}{TMP_TAG}");
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(file_name) = file_name.to_str() else {
            continue;
        };
        let is_ours = file_name
            .strip_prefix(&prefix)
            .is_some_and(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()));
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_ours && is_file && !pid_alive(file_name) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_atomic_removes_only_its_own_stale_temporaries() {
        let p = tmpdir("stale");
        fs::create_dir_all(&p).unwrap();
        // PID 4294967295 is never a live process; the others are not ours.
        let stale = p.join(".plot.svg.trackride-tmp-4294967295");
        let live = p.join(format!(".plot.svg.trackride-tmp-{}", std::process::id()));
        let other_name = p.join(".other.svg.trackride-tmp-4294967295");
        let not_a_pid = p.join(".plot.svg.trackride-tmp-4294967295x");
        for f in [&stale, &other_name, &not_a_pid] {
            fs::write(f, b"x").unwrap();
        }
        let dir_named_so = p.join(".plot.svg.trackride-tmp-4294967294");
        fs::create_dir(&dir_named_so).unwrap();
        write_atomic(&p.join("plot.svg"), b"<svg/>").unwrap();
        assert!(!stale.exists());
        assert!(!live.exists(), "its own temporary is renamed into place");
        assert!(other_name.exists() && not_a_pid.exists() && dir_named_so.is_dir());
        assert_eq!(fs::read(p.join("plot.svg")).unwrap(), b"<svg/>");
        fs::remove_dir_all(&p).unwrap();
    }

    fn tmpdir(tag: &str) -> PathBuf {
        let p = std::env::temp_dir().join(format!(
            "trackride-output-test-{tag}-{}",
            std::process::id()
        ));
        let _ = fs::remove_dir_all(&p);
        p
    }

    fn names(p: &Path) -> BTreeSet<String> {
        fs::read_dir(p)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    }

    #[test]
    fn creates_marks_and_rewrites_its_own_folder() {
        let p = tmpdir("own");
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write("a.txt", b"one").unwrap();
        d.finish().unwrap();
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write("a.txt", b"two").unwrap();
        assert!(d.finish().unwrap().is_empty());
        assert_eq!(fs::read(p.join("a.txt")).unwrap(), b"two");
        assert!(names(&p).iter().all(|n| !n.contains(TMP_TAG)));
        let rec: Record =
            serde_json::from_str(&fs::read_to_string(p.join(MARKER)).unwrap()).unwrap();
        assert_eq!(rec.files["a.txt"], Entry::of(b"two"));
        assert!(rec.pending.is_empty());
        fs::remove_dir_all(&p).unwrap();
    }

    #[test]
    fn refuses_a_foreign_folder_without_force() {
        let p = tmpdir("foreign");
        fs::create_dir_all(&p).unwrap();
        fs::write(p.join("precious.txt"), b"keep").unwrap();
        let e = OutputDir::prepare(&p, false).err().unwrap().to_string();
        assert!(e.contains("--force"), "{e}");
        assert!(!p.join(MARKER).exists());
        let mut d = OutputDir::prepare(&p, true).unwrap();
        // --force writes beside the user's files but never replaces one; a
        // refused write leaves the folder as it was, no marker added.
        let e = d.write("precious.txt", b"new").unwrap_err().to_string();
        assert!(e.contains("not written by trackride"), "{e}");
        assert!(!p.join(MARKER).exists());
        d.write("ours.txt", b"x").unwrap();
        d.finish().unwrap();
        assert_eq!(fs::read(p.join("precious.txt")).unwrap(), b"keep");
        // A second forced run: the user's file is still not ours.
        let mut d = OutputDir::prepare(&p, true).unwrap();
        d.finish().unwrap();
        assert_eq!(fs::read(p.join("precious.txt")).unwrap(), b"keep");
        assert!(!p.join("ours.txt").exists(), "unchanged stale file removed");
        fs::remove_dir_all(&p).unwrap();
    }

    #[test]
    fn refuses_a_file_as_folder() {
        let p = tmpdir("file");
        fs::write(&p, b"x").unwrap();
        assert!(OutputDir::prepare(&p, true).is_err());
        fs::remove_file(&p).unwrap();
    }

    #[test]
    fn stale_files_are_removed_only_when_unchanged() {
        let p = tmpdir("stale");
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write_all(&[("a.csv", b"a"), ("b.csv", b"b"), ("t/c.csv", b"c")])
            .unwrap();
        d.finish().unwrap();
        fs::write(p.join("b.csv"), b"edited by the user").unwrap();
        fs::write(p.join("user.csv"), b"mine").unwrap();
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write("a.csv", b"a2").unwrap();
        // A changed file is neither replaced...
        assert!(d.write("b.csv", b"b2").is_err());
        // ...nor deleted, and the user's own file is left alone.
        let kept = d.finish().unwrap();
        assert_eq!(kept.len(), 1, "{kept:?}");
        assert!(kept[0].contains("b.csv") && kept[0].contains("changed"));
        assert_eq!(fs::read(p.join("b.csv")).unwrap(), b"edited by the user");
        assert_eq!(fs::read(p.join("user.csv")).unwrap(), b"mine");
        assert!(!p.join("t/c.csv").exists());
        // Once kept, the changed file is the user's: not recorded any more.
        let rec: Record =
            serde_json::from_str(&fs::read_to_string(p.join(MARKER)).unwrap()).unwrap();
        assert_eq!(rec.files.keys().collect::<Vec<_>>(), ["a.csv"]);
        fs::remove_dir_all(&p).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn never_writes_or_deletes_through_a_link() {
        let p = tmpdir("link");
        let elsewhere = tmpdir("link-target");
        fs::create_dir_all(&elsewhere).unwrap();
        fs::write(elsewhere.join("x.csv"), b"theirs").unwrap();
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write("tables/x.csv", b"ours").unwrap();
        d.finish().unwrap();
        // The user swaps the subfolder for a link to another folder.
        fs::remove_dir_all(p.join("tables")).unwrap();
        std::os::unix::fs::symlink(&elsewhere, p.join("tables")).unwrap();
        let mut d = OutputDir::prepare(&p, false).unwrap();
        let e = d.write("tables/y.csv", b"y").unwrap_err().to_string();
        assert!(e.contains("symbolic link"), "{e}");
        let kept = d.finish().unwrap();
        assert_eq!(kept.len(), 1, "{kept:?}");
        assert_eq!(fs::read(elsewhere.join("x.csv")).unwrap(), b"theirs");
        // A link in place of a file is not replaced either.
        std::os::unix::fs::symlink(elsewhere.join("x.csv"), p.join("l.csv")).unwrap();
        let mut d = OutputDir::prepare(&p, false).unwrap();
        assert!(d.write("l.csv", b"z").is_err());
        assert_eq!(fs::read(elsewhere.join("x.csv")).unwrap(), b"theirs");
        fs::remove_dir_all(&p).unwrap();
        fs::remove_dir_all(&elsewhere).unwrap();
    }

    #[test]
    fn a_killed_runs_temporaries_are_cleaned_and_its_files_adopted() {
        let p = tmpdir("killed");
        let mut d = OutputDir::prepare(&p, false).unwrap();
        d.write("done.csv", b"done").unwrap();
        // Simulate a run killed while writing: pending entries recorded, one
        // temporary left behind, one file renamed into place but not recorded.
        let dead_pid = 999_999_999u32;
        let tmp_big = format!(".channels.csv{TMP_TAG}{dead_pid}");
        fs::write(p.join(&tmp_big), b"half a file").unwrap();
        fs::write(p.join("psd.csv"), b"psd").unwrap();
        d.record.pending = vec![
            Pending {
                file: "channels.csv".into(),
                temporary: tmp_big.clone(),
                entry: Entry::of(b"the whole file"),
            },
            Pending {
                file: "psd.csv".into(),
                temporary: format!(".psd.csv{TMP_TAG}{dead_pid}"),
                entry: Entry::of(b"psd"),
            },
        ];
        d.save().unwrap();
        let marker_tmp = format!(".{MARKER}{TMP_TAG}{dead_pid}");
        fs::write(p.join(&marker_tmp), b"{").unwrap();
        let user_tmp = ".notes.tmp-123";
        fs::write(p.join(user_tmp), b"user's").unwrap();
        drop(d);
        let mut d = OutputDir::prepare(&p, false).unwrap();
        let left = names(&p);
        assert!(!left.contains(&tmp_big), "{left:?}");
        assert!(!left.contains(&marker_tmp), "{left:?}");
        assert!(left.contains(user_tmp), "a user's file is not a temporary");
        // psd.csv reached its place with the recorded content: ours.
        d.write("psd.csv", b"psd2").unwrap();
        d.finish().unwrap();
        fs::remove_dir_all(&p).unwrap();
    }

    #[test]
    fn names_must_be_plain_and_relative() {
        let p = tmpdir("names");
        let mut d = OutputDir::prepare(&p, false).unwrap();
        for bad in ["../x", "/etc/x", "a/../../x", "", "a//b"] {
            assert!(d.write(bad, b"x").is_err(), "{bad}");
        }
        fs::remove_dir_all(&p).unwrap();
    }
}
