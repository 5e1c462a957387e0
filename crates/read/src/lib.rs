//! Reading an input file whole: only a regular file is opened, and it is read from the one
//! open file.
//!
//! A path is asked what it is first (`stat`, following links): a folder is told apart, and a
//! FIFO, device or socket is refused without being opened, since opening one has effects (a
//! FIFO's writer is released and its data thrown away, a serial port resets the board on
//! it, a watchdog starts) or blocks, and reading `/dev/zero` never ends. A regular file is
//! then opened without blocking and without taking a terminal (should the path have been
//! swapped meanwhile) and read with the size the `stat` gave: one read fills the buffer and
//! a second finds the end, where `std::fs::read` asks the size again. A batch reads two small
//! files a robot, and on a virtual machine every call costs microseconds (`open` 2.6 µs here).
//!
//! ```
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("robot.urdf");
//! std::fs::write(&path, "<robot name=\"r\"/>").unwrap();
//! assert_eq!(dhx_read::read_text(&path).unwrap(), "<robot name=\"r\"/>");
//! assert!(matches!(dhx_read::open_text(dir.path()), Ok(dhx_read::Opened::Folder)));
//! let e = dhx_read::read_bytes(std::path::Path::new("/dev/null")).unwrap_err();
//! assert!(e.to_string().contains("not a regular file"));
//! ```

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// What a path held.
#[derive(Debug)]
pub enum Opened {
    /// A folder (a CAD assembly's, or a package given for its URDF).
    Folder,
    /// A regular file's whole text.
    Text(String),
}

/// Files at least this large are read in pieces on every core.
const PARALLEL_READ_FROM: u64 = 32 << 20;

/// The error for a path that is neither a regular file nor a folder.
fn not_a_file() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        "not a regular file (a device, FIFO or socket): dhx reads only files",
    )
}

/// A regular file, opened, with its size; a folder is `None`.
fn open_regular(path: &Path) -> std::io::Result<Option<(File, u64)>> {
    let meta = std::fs::metadata(path)?;
    if meta.is_dir() {
        return Ok(None);
    }
    if !meta.is_file() {
        return Err(not_a_file());
    }
    Ok(Some((open_unblocked(path)?, meta.len())))
}

/// A folder, or a regular file's whole text.
///
/// # Errors
/// The path cannot be asked, opened or read, is neither a regular file nor a folder, or its
/// text is not UTF-8 (in the words of [`std::fs::read_to_string`]).
pub fn open_text(path: &Path) -> std::io::Result<Opened> {
    match open_regular(path)? {
        None => Ok(Opened::Folder),
        Some((file, len)) => utf8(read_whole(file, len, PARALLEL_READ_FROM)?).map(Opened::Text),
    }
}

/// A regular file's whole text; a folder is an error ([`std::io::ErrorKind::IsADirectory`])
/// and a missing file [`std::io::ErrorKind::NotFound`], so a caller for which absence is an
/// answer (an expected table not yet written) needs no `stat` of its own.
///
/// # Errors
/// As [`open_text`], and for a folder.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    utf8(read_bytes(path)?)
}

/// A regular file's whole bytes (a mesh, a glTF binary); a folder is an error
/// ([`std::io::ErrorKind::IsADirectory`]).
///
/// # Errors
/// The path cannot be asked, opened or read, or is not a regular file.
pub fn read_bytes(path: &Path) -> std::io::Result<Vec<u8>> {
    match open_regular(path)? {
        None => Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "a folder, where a file is wanted",
        )),
        Some((file, len)) => read_whole(file, len, PARALLEL_READ_FROM),
    }
}

#[cfg(unix)]
fn open_unblocked(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
}

#[cfg(not(unix))]
fn open_unblocked(path: &Path) -> std::io::Result<File> {
    File::open(path)
}

/// The open file's bytes. Its size comes from the `stat` already made (`len`): the buffer
/// has one byte more, so one read fills it and a second finds the end, where
/// `File::read_to_string` would ask the size again and the position (two more calls). A file
/// that is longer than `len` (written while read) is read on to its end. Everything is read
/// from the file already open: opening the path again could find another file there.
///
/// A large one (a tracker's 10-million-row log, 806 MB) is read in as many pieces as there
/// are cores (at most 16), each thread copying its own from the page cache: one thread took
/// 0.9 s of the 5.5 s such a file costs; one that is then shorter or longer than `len` is
/// read again in one go.
fn read_whole(file: File, len: u64, parallel_from: u64) -> std::io::Result<Vec<u8>> {
    let oom = || std::io::Error::from(std::io::ErrorKind::OutOfMemory);
    let size = usize::try_from(len).map_err(|_| oom())?;
    if len >= parallel_from && size > 0 {
        // asked only now: it reads the cgroup's files (13 system calls), once for every
        // robot of a batch when it came first
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(16));
        if threads >= 2 {
            blocking(&file)?;
            if let Some(bytes) = read_in_pieces(&file, len, size, threads)? {
                return Ok(bytes);
            }
        }
    }
    read_from_start(file, size.checked_add(1).ok_or_else(oom)?)
}

/// The file from its start (its position: it was just opened, and pieces are read at
/// offsets) to its end, into `capacity` bytes first.
fn read_from_start(mut file: File, capacity: usize) -> std::io::Result<Vec<u8>> {
    let mut bytes = zeroed(capacity.max(1))?;
    let mut filled = 0;
    loop {
        if filled == bytes.len() {
            // longer than it was: on to the end, in doubling steps
            bytes.resize(bytes.len().saturating_mul(2), 0);
        }
        match file.read(&mut bytes[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            // a file system that honours the open's O_NONBLOCK on a regular file
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => blocking(&file)?,
            Err(e) => return Err(e),
        }
    }
    bytes.truncate(filled);
    Ok(bytes)
}

/// The open file without `O_NONBLOCK` (which kept its open from blocking on a FIFO).
#[cfg(unix)]
fn blocking(file: &File) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let fd = file.as_raw_fd();
    // SAFETY: fcntl on a descriptor this function's caller owns, with plain integer flags
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFL) };
    // SAFETY: as above
    if flags < 0 || unsafe { libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK) } < 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

#[cfg(not(unix))]
fn blocking(_: &File) -> std::io::Result<()> {
    Ok(())
}

/// The words of `std::fs::read_to_string` for text that is not UTF-8.
fn utf8(bytes: Vec<u8>) -> std::io::Result<String> {
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// `size` zero bytes, or an out-of-memory error where the system has not got them (a
/// sparse file of a terabyte). Zeroed memory comes from the system untouched, so each
/// reading thread faults in its own pages; `vec![0; size]` would abort where this fails,
/// and `Vec::try_reserve` then `resize` would write every page on one thread first.
fn zeroed(size: usize) -> std::io::Result<Vec<u8>> {
    let oom = || std::io::Error::from(std::io::ErrorKind::OutOfMemory);
    let layout = std::alloc::Layout::array::<u8>(size).map_err(|_| oom())?;
    if size == 0 {
        return Ok(Vec::new());
    }
    // SAFETY: the layout has a non-zero size; a null result is handled as a failure
    let block = unsafe { std::alloc::alloc_zeroed(layout) };
    if block.is_null() {
        return Err(oom());
    }
    // SAFETY: `block` comes from the global allocator with the layout of `size` bytes (a
    // `Vec<u8>`'s of capacity `size`), and all of them are initialised (zero)
    Ok(unsafe { Vec::from_raw_parts(block, size, size) })
}

#[cfg(not(unix))]
fn read_in_pieces(_: &File, _: u64, _: usize, _: usize) -> std::io::Result<Option<Vec<u8>>> {
    Ok(None)
}

/// The file's `size` bytes read in `threads` pieces at their offsets, or `None` where it
/// turns out not to be `len` long any more (or a piece fails): then it is read again whole.
#[cfg(unix)]
fn read_in_pieces(
    file: &File,
    len: u64,
    size: usize,
    threads: usize,
) -> std::io::Result<Option<Vec<u8>>> {
    use std::os::unix::fs::FileExt;
    let mut bytes = zeroed(size)?;
    let piece = size.div_ceil(threads);
    let whole = std::thread::scope(|scope| {
        let readers: Vec<_> = bytes
            .chunks_mut(piece)
            .enumerate()
            .map(|(i, part)| scope.spawn(move || file.read_exact_at(part, (i * piece) as u64)))
            .collect();
        // the scope joins every reader; the first failure is enough to read again whole
        readers.into_iter().try_for_each(|r| {
            r.join()
                .unwrap_or_else(|_| Err(std::io::ErrorKind::Other.into()))
        })
    });
    let mut probe = [0u8; 1];
    if whole.is_err() || file.read_at(&mut probe, len)? != 0 {
        return Ok(None);
    }
    Ok(Some(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn whole(path: &Path, len: u64, parallel_from: u64) -> std::io::Result<String> {
        utf8(read_whole(File::open(path)?, len, parallel_from)?)
    }

    #[test]
    fn a_file_read_in_pieces_or_at_once_is_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        // two-byte characters everywhere, so the pieces' ends fall inside characters
        let text: String = (0..20_011).map(|i| format!("é{i},ü\n")).collect();
        std::fs::write(&path, &text).unwrap();
        let len = text.len() as u64;
        for parallel_from in [0, u64::MAX] {
            assert_eq!(whole(&path, len, parallel_from).unwrap(), text);
            // a size that is no longer the file's (written while read): still all of it
            assert_eq!(whole(&path, len - 7, parallel_from).unwrap(), text);
            assert_eq!(whole(&path, len + 7, parallel_from).unwrap(), text);
            assert_eq!(whole(&path, 0, parallel_from).unwrap(), text);
        }
        let mut bad = text.into_bytes();
        bad[30_001] = 0xff;
        std::fs::write(&path, &bad).unwrap();
        let read_whole = std::fs::read_to_string(&path).unwrap_err();
        for parallel_from in [0, u64::MAX] {
            let e = whole(&path, bad.len() as u64, parallel_from).unwrap_err();
            assert_eq!(e.kind(), std::io::ErrorKind::InvalidData);
            assert_eq!(
                e.to_string(),
                read_whole.to_string(),
                "a whole read's words"
            );
        }
    }

    #[test]
    fn folders_missing_files_and_fifos_are_told_apart_without_reading() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(open_text(dir.path()), Ok(Opened::Folder)));
        let e = read_text(dir.path()).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::IsADirectory);
        let e = read_text(&dir.path().join("none.json")).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        let empty = dir.path().join("empty.urdf");
        std::fs::write(&empty, "").unwrap();
        assert_eq!(read_text(&empty).unwrap(), "");
        #[cfg(unix)]
        {
            // a FIFO nobody writes: a blocking open would wait here for ever
            let fifo = dir.path().join("pipe.urdf");
            use std::os::unix::ffi::OsStrExt;
            let name = std::ffi::CString::new(fifo.as_os_str().as_bytes()).unwrap();
            // SAFETY: a NUL-terminated path; mkfifo reads nothing else
            assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
            // a writer waiting on it: refused unopened, so the writer still waits (an open
            // would have released it, its data thrown away)
            let writer = {
                let fifo = fifo.clone();
                std::thread::spawn(move || std::fs::write(fifo, "<robot/>"))
            };
            let e = read_text(&fifo).unwrap_err();
            assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
            assert!(e.to_string().contains("not a regular file"), "{e}");
            std::thread::sleep(std::time::Duration::from_millis(50));
            assert!(!writer.is_finished(), "the FIFO was opened");
            let mut drain = File::open(&fifo).unwrap();
            let mut got = String::new();
            drain.read_to_string(&mut got).unwrap();
            assert_eq!(
                (got.as_str(), writer.join().unwrap().is_ok()),
                ("<robot/>", true)
            );
            // devices, directly or through a link: never opened, never read
            let zero = dir.path().join("zero.csv");
            std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
            for device in [Path::new("/dev/null"), &zero] {
                let e = read_bytes(device).unwrap_err();
                assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
            }
            // the open's O_NONBLOCK is taken off before a read could see it
            use std::os::fd::AsRawFd;
            let file = open_unblocked(&empty).unwrap();
            // SAFETY: F_GETFL on a descriptor the test holds open
            let flags = || unsafe { libc::fcntl(file.as_raw_fd(), libc::F_GETFL) };
            assert_ne!(flags() & libc::O_NONBLOCK, 0);
            blocking(&file).unwrap();
            assert_eq!(flags() & libc::O_NONBLOCK, 0);
        }
    }
}
