//! Tensor files: named `f32` tensors and string metadata in a safetensors file (what
//! `checkpoint.safetensors` is).
//!
//! The format is Hugging Face's safetensors (`safetensors.torch.load_file` opens it; with
//! the names of [`rlpath_agents::tensors`] the state dict loads into an `nn.Sequential`).
//! On top of it, [`save_tensors`]
//! * writes atomically: a temporary file in the same directory, `fsync`, rename, `fsync` of
//!   the directory, so a crash leaves the old checkpoint or the new one, never half of one;
//! * stores a checksum of every name, shape, value and metadata entry under the reserved
//!   metadata key [`CHECKSUM_KEY`], which [`load_tensors`] verifies (files without it, as
//!   written by PyTorch, load unverified), so a flipped bit is an error, not a silently
//!   different network.

use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::path::{Path, PathBuf};

use rlpath_core::{Fnv1a, Tensor, TensorMap};
use safetensors::tensor::TensorView;
use safetensors::{Dtype, SafeTensors};

/// Metadata key holding the checksum (64-bit FNV-1a, hex) of a checkpoint's contents.
/// Reserved: a caller's entry under this key is replaced on save and dropped on load.
pub const CHECKSUM_KEY: &str = "rlpath.checksum.fnv1a64";

/// Why a tensor file could not be written or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TensorFileError {
    /// Reading, writing or renaming the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file is not a valid safetensors file of `f32` tensors (truncated, corrupted,
    /// another dtype, a checksum that does not match, ...).
    #[error("{}: not a valid checkpoint: {reason}", path.display())]
    Format { path: PathBuf, reason: String },
    /// A tensor to save whose values do not fill its shape.
    #[error("tensor '{name}': expected shape {expected:?}, found {found:?}")]
    Shape {
        name: String,
        expected: Vec<usize>,
        found: Vec<usize>,
    },
    /// Two tensors given to save have the same name.
    #[error("tensor '{name}' is given twice")]
    DuplicateTensor { name: String },
}

impl TensorFileError {
    fn format(path: &Path, reason: impl Into<String>) -> Self {
        TensorFileError::Format {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    /// The file it names, if any.
    pub fn path(&self) -> Option<&Path> {
        match self {
            TensorFileError::Io { path, .. } | TensorFileError::Format { path, .. } => Some(path),
            _ => None,
        }
    }

    /// What is wrong, without the file's name (for messages that name it already).
    pub fn reason(&self) -> String {
        match self {
            TensorFileError::Io { source, .. } => source.to_string(),
            TensorFileError::Format { reason, .. } => format!("not a valid checkpoint: {reason}"),
            other => other.to_string(),
        }
    }
}

/// Writes `tensors` (name, shape, row-major values) and `metadata` to `path` as a
/// safetensors file of little-endian `f32`, atomically (see the module docs).
///
/// # Errors
/// A tensor whose value count does not match its shape, a repeated name, or an I/O error
/// (naming the file). On error an existing file at `path` is untouched.
pub fn save_tensors(
    path: &Path,
    tensors: &[Tensor],
    metadata: &BTreeMap<String, String>,
) -> Result<(), TensorFileError> {
    let buffer = serialize_tensors(path, tensors, metadata)?;
    rlpath_core::write_atomic(path, &buffer).map_err(|source| TensorFileError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The bytes [`save_tensors`] writes (`path` only names the file in errors).
pub fn serialize_tensors(
    path: &Path,
    tensors: &[Tensor],
    metadata: &BTreeMap<String, String>,
) -> Result<Vec<u8>, TensorFileError> {
    let mut by_name: BTreeMap<&str, (&[usize], &[f32])> = BTreeMap::new();
    for t in tensors {
        if !t.fits_shape() {
            return Err(TensorFileError::Shape {
                name: t.name.clone(),
                expected: t.shape.clone(),
                found: vec![t.data.len()],
            });
        }
        if by_name.insert(&t.name, (&t.shape, &t.data)).is_some() {
            return Err(TensorFileError::DuplicateTensor {
                name: t.name.clone(),
            });
        }
    }
    let mut meta: BTreeMap<String, String> = metadata.clone();
    meta.remove(CHECKSUM_KEY);
    let sum = checksum(by_name.iter().map(|(n, (s, d))| (*n, *s, *d)), &meta);
    meta.insert(CHECKSUM_KEY.to_owned(), format!("{sum:016x}"));

    let bytes: Vec<(&str, Vec<usize>, Vec<u8>)> = by_name
        .iter()
        .map(|(n, (s, d))| {
            (
                *n,
                s.to_vec(),
                d.iter().flat_map(|x| x.to_le_bytes()).collect(),
            )
        })
        .collect();
    let mut views = Vec::with_capacity(bytes.len());
    for (name, shape, data) in &bytes {
        let view = TensorView::new(Dtype::F32, shape.clone(), data)
            .map_err(|e| TensorFileError::format(path, format!("tensor '{name}': {e:?}")))?;
        views.push((*name, view));
    }
    let header_meta: HashMap<String, String> = meta.into_iter().collect();
    let mut buf = safetensors::serialize(views, &Some(header_meta))
        .map_err(|e| TensorFileError::format(path, format!("cannot serialise: {e:?}")))?;
    canonical_header(&mut buf);
    Ok(buf)
}

/// safetensors writes the metadata from a `HashMap`, so its keys come out in a different
/// order each time; this rewrites the JSON header with every object's keys sorted, so the
/// same tensors and metadata always give the same bytes. The content and so the length are
/// unchanged (the header stays padded with spaces to a multiple of 8); anything unexpected
/// leaves the buffer as it was.
fn canonical_header(buf: &mut [u8]) {
    fn sorted(v: serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => {
                let by_key: BTreeMap<String, serde_json::Value> =
                    m.into_iter().map(|(k, v)| (k, sorted(v))).collect();
                serde_json::Value::Object(by_key.into_iter().collect())
            }
            serde_json::Value::Array(a) => {
                serde_json::Value::Array(a.into_iter().map(sorted).collect())
            }
            other => other,
        }
    }
    let Some(len) = buf.get(..8).and_then(|b| <[u8; 8]>::try_from(b).ok()) else {
        return;
    };
    let Ok(n) = usize::try_from(u64::from_le_bytes(len)) else {
        return;
    };
    let Some(header) = buf.get(8..8usize.saturating_add(n)) else {
        return;
    };
    let used = header.iter().rposition(|&b| b != b' ').map_or(0, |i| i + 1);
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&header[..used]) else {
        return;
    };
    let Ok(text) = serde_json::to_vec(&sorted(v)) else {
        return;
    };
    if text.len() == used {
        buf[8..8 + used].copy_from_slice(&text);
    }
}

/// Reads a file written by [`save_tensors`] (or any safetensors file of `f32` tensors).
/// Returns the tensors by name and the metadata (without [`CHECKSUM_KEY`]).
///
/// A file without a checksum (as PyTorch writes them) loads unverified: use
/// [`load_tensors_verified`] for files that must be rlpath's own.
///
/// # Errors
/// An unreadable file; a truncated or corrupted one; a tensor of another dtype than `f32`;
/// a checksum mismatch. Every error names the path and what is wrong; none panics.
pub fn load_tensors(path: &Path) -> Result<(TensorMap, BTreeMap<String, String>), TensorFileError> {
    load(path, false)
}

/// [`load_tensors`] for checkpoints rlpath wrote: a file without its checksum is an error
/// too (a damaged header could otherwise drop the checksum entry and let corrupted values
/// through unverified).
pub fn load_tensors_verified(
    path: &Path,
) -> Result<(TensorMap, BTreeMap<String, String>), TensorFileError> {
    load(path, true)
}

fn load(
    path: &Path,
    require_checksum: bool,
) -> Result<(TensorMap, BTreeMap<String, String>), TensorFileError> {
    let buffer = fs::read(path).map_err(|source| TensorFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_tensors(&buffer, path, require_checksum)
}

/// [`load_tensors`] (or, with `require_checksum`, [`load_tensors_verified`]) of a file's
/// bytes; `path` names it in errors.
pub fn parse_tensors(
    buffer: &[u8],
    path: &Path,
    require_checksum: bool,
) -> Result<(TensorMap, BTreeMap<String, String>), TensorFileError> {
    let st = SafeTensors::deserialize(buffer)
        .map_err(|e| TensorFileError::format(path, describe(&e, buffer.len())))?;
    let (_, header) = SafeTensors::read_metadata(buffer)
        .map_err(|e| TensorFileError::format(path, describe(&e, buffer.len())))?;
    let mut meta: BTreeMap<String, String> = header
        .metadata()
        .clone()
        .unwrap_or_default()
        .into_iter()
        .collect();
    let stored_sum = meta.remove(CHECKSUM_KEY);
    if require_checksum && stored_sum.is_none() {
        return Err(TensorFileError::format(
            path,
            format!(
                "no `{CHECKSUM_KEY}` entry: not a checkpoint written by rlpath, or its header is \
                 corrupted"
            ),
        ));
    }

    let mut tensors = TensorMap::new();
    for (name, view) in st.tensors() {
        if view.dtype() != Dtype::F32 {
            return Err(TensorFileError::format(
                path,
                format!("tensor '{name}' has dtype {:?}, expected F32", view.dtype()),
            ));
        }
        let values: Vec<f32> = view
            .data()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let shape = view.shape().to_vec();
        let tensor = Tensor::new(name, shape, values);
        if !tensor.fits_shape() {
            return Err(TensorFileError::format(
                path,
                format!(
                    "tensor '{}': data does not match shape {:?}",
                    tensor.name, tensor.shape
                ),
            ));
        }
        tensors.insert(tensor);
    }
    if let Some(stored) = stored_sum {
        let sum = checksum(
            tensors
                .iter()
                .map(|t| (t.name.as_str(), t.shape.as_slice(), t.data.as_slice())),
            &meta,
        );
        if stored != format!("{sum:016x}") {
            return Err(TensorFileError::format(
                path,
                format!("checksum mismatch (stored {stored}, computed {sum:016x}): the file is corrupted"),
            ));
        }
    }
    Ok((tensors, meta))
}

/// A readable reason for a safetensors parse error.
fn describe(e: &safetensors::SafeTensorError, len: usize) -> String {
    use safetensors::SafeTensorError as E;
    match e {
        E::HeaderTooSmall => format!("file of {len} bytes is too short for a header (truncated?)"),
        E::InvalidHeaderLength => {
            format!("header length runs past the end of the {len}-byte file (truncated?)")
        }
        E::MetadataIncompleteBuffer => {
            format!(
                "tensor data does not fill the {len}-byte file exactly (truncated or extended?)"
            )
        }
        E::HeaderTooLarge => "header length is implausibly large (corrupted?)".to_owned(),
        E::InvalidHeader => "header is not valid UTF-8 (corrupted?)".to_owned(),
        E::InvalidHeaderStart | E::InvalidHeaderDeserialization => {
            "header is not valid safetensors JSON (corrupted?)".to_owned()
        }
        E::InvalidOffset(name) => format!("tensor '{name}' has invalid data offsets (corrupted?)"),
        other => format!("{other:?}"),
    }
}

/// 64-bit FNV-1a over names, shapes, values and metadata, in name order.
fn checksum<'a>(
    tensors: impl Iterator<Item = (&'a str, &'a [usize], &'a [f32])>,
    meta: &BTreeMap<String, String>,
) -> u64 {
    let mut h = Fnv1a::new();
    for (name, shape, data) in tensors {
        h.write(name.as_bytes());
        h.write(&[0]);
        h.write(&(shape.len() as u64).to_le_bytes());
        for &d in shape {
            h.write(&(d as u64).to_le_bytes());
        }
        for x in data {
            h.write(&x.to_le_bytes());
        }
    }
    for (k, v) in meta {
        h.write(k.as_bytes());
        h.write(&[0]);
        h.write(v.as_bytes());
        h.write(&[0]);
    }
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    type Sample = (Vec<Tensor>, BTreeMap<String, String>);

    fn sample() -> Sample {
        let tensors = vec![
            Tensor::new(
                "actor.0.weight",
                vec![3, 2],
                vec![1.0, -2.5, f32::MIN_POSITIVE, 1e-45, -0.0, 7.0],
            ),
            Tensor::new("actor.0.bias", vec![3], vec![0.1, 0.2, f32::MAX]),
            Tensor::new("scalar", vec![], vec![42.0]),
        ];
        let meta = BTreeMap::from([
            ("step".to_owned(), "1234".to_owned()),
            ("algo".to_owned(), "sac".to_owned()),
        ]);
        (tensors, meta)
    }

    fn saved() -> (tempfile::TempDir, PathBuf, Vec<u8>) {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("ckpt.safetensors");
        let (t, m) = sample();
        save_tensors(&path, &t, &m).expect("save");
        let bytes = fs::read(&path).expect("read back");
        (dir, path, bytes)
    }

    fn format_reason<T: std::fmt::Debug>(r: Result<T, TensorFileError>, path: &Path) -> String {
        let e = r.expect_err("must be an error");
        let text = e.to_string();
        assert!(
            text.contains(&path.display().to_string()),
            "error names the path: {text}"
        );
        text
    }

    #[test]
    fn checkpoint_roundtrip_is_bit_exact() {
        let (_dir, path, _) = saved();
        let (t, m) = sample();
        let (loaded, meta) = load_tensors(&path).expect("load");
        assert_eq!(meta, m);
        assert_eq!(loaded.len(), t.len());
        for want in &t {
            let got = loaded.get(&want.name).expect("loaded");
            assert_eq!(got.shape, want.shape);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got.data), bits(&want.data), "{}", want.name);
        }
        // No temporary file is left behind.
        let names: Vec<_> = fs::read_dir(path.parent().expect("dir"))
            .expect("ls")
            .collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn the_same_tensors_and_metadata_always_give_the_same_bytes() {
        // Many metadata keys: a HashMap's order would differ between serialisations.
        let (t, _) = sample();
        let meta: BTreeMap<String, String> = (0..24)
            .map(|i| (format!("key{i}"), format!("value {i}")))
            .collect();
        let path = Path::new("x.safetensors");
        let first = serialize_tensors(path, &t, &meta).expect("serialise");
        for _ in 0..20 {
            assert_eq!(serialize_tensors(path, &t, &meta).expect("again"), first);
        }
        let (loaded, back) = parse_tensors(&first, path, true).expect("parses");
        assert_eq!(back, meta);
        assert_eq!(loaded.len(), t.len());
    }

    #[test]
    fn checkpoint_overwrite_replaces() {
        let (_dir, path, _) = saved();
        let t = vec![Tensor::scalar("x", 5.0)];
        save_tensors(&path, &t, &BTreeMap::new()).expect("overwrite");
        let (loaded, meta) = load_tensors(&path).expect("load");
        assert_eq!(loaded.get("x"), Some(&Tensor::scalar("x", 5.0)));
        assert!(meta.is_empty());
    }

    #[test]
    fn checkpoint_truncated_is_error() {
        let (_dir, path, bytes) = saved();
        for cut in [
            0,
            4,
            7,
            8,
            20,
            bytes.len() / 2,
            bytes.len() - 4,
            bytes.len() - 1,
        ] {
            fs::write(&path, &bytes[..cut]).expect("write");
            let text = format_reason(load_tensors(&path), &path);
            assert!(text.contains("not a valid checkpoint"), "cut {cut}: {text}");
        }
    }

    #[test]
    fn checkpoint_bit_flips_are_errors() {
        let (_dir, path, bytes) = saved();
        let header_len = u64::from_le_bytes(bytes[..8].try_into().expect("8 bytes")) as usize;
        let header = std::str::from_utf8(&bytes[8..8 + header_len]).expect("utf8");
        // Flip a bit in: a tensor name, a dtype, a shape digit, an offset digit, a metadata
        // value, the checksum, the header length, and the data section.
        let at = |pat: &str| {
            8 + header
                .find(pat)
                .unwrap_or_else(|| panic!("{pat} in {header}"))
        };
        let targets = [
            (at("actor.0.bias") + 6, 0x01),
            (at("F32") + 2, 0x01),
            (at("[3,2]") + 1, 0x02),
            (at("data_offsets") + 16, 0x01),
            (at("1234"), 0x04),
            (at(CHECKSUM_KEY) + CHECKSUM_KEY.len() + 5, 0x01),
            (0, 0x10),
            (bytes.len() - 3, 0x20),
            (8 + header_len + 1, 0x01),
        ];
        for (pos, bit) in targets {
            let mut b = bytes.clone();
            b[pos] ^= bit;
            fs::write(&path, &b).expect("write");
            let r = load_tensors(&path);
            assert!(
                r.is_err(),
                "flip at byte {pos} (of {}) went unnoticed",
                bytes.len()
            );
            format_reason(r, &path);
        }
    }

    /// Found by `fuzz_checkpoint_mutated_real_checkpoint`: one flip in the checksum's key
    /// and one in the data loaded the changed values unverified.
    #[test]
    fn regression_flipped_checksum_key_and_data_bit_is_an_error_when_verified() {
        let (_dir, path, bytes) = saved();
        let header_len = u64::from_le_bytes(bytes[..8].try_into().expect("8 bytes")) as usize;
        let header = std::str::from_utf8(&bytes[8..8 + header_len]).expect("utf8");
        let key = 8 + header.find(CHECKSUM_KEY).expect("checksum key");
        let mut b = bytes.clone();
        b[key] ^= 0x01;
        let last = b.len() - 1;
        b[last] ^= 0x01;
        fs::write(&path, &b).expect("write");
        let text = format_reason(load_tensors_verified(&path), &path);
        assert!(
            text.contains("no `rlpath.checksum.fnv1a64` entry"),
            "{text}"
        );
        // The lenient loader (for PyTorch's files) takes it, unverified, without panicking.
        assert!(load_tensors(&path).is_ok());
    }

    #[test]
    fn checkpoint_wrong_dtype_is_error() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("f64.safetensors");
        let data: Vec<u8> = [1.0f64, 2.0].iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = TensorView::new(Dtype::F64, vec![2], &data).expect("view");
        let buf = safetensors::serialize([("w", view)], &None).expect("serialise");
        fs::write(&path, buf).expect("write");
        let text = format_reason(load_tensors(&path), &path);
        assert!(text.contains("'w' has dtype F64, expected F32"), "{text}");
    }

    #[test]
    fn checkpoint_without_checksum_loads() {
        // As written by safetensors.torch.save_file.
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("torch.safetensors");
        let data: Vec<u8> = [1.5f32, -2.0]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let view = TensorView::new(Dtype::F32, vec![1, 2], &data).expect("view");
        fs::write(
            &path,
            safetensors::serialize([("w", view)], &None).expect("ser"),
        )
        .expect("write");
        let (t, m) = load_tensors(&path).expect("load");
        assert_eq!(
            t.get("w"),
            Some(&Tensor::new("w", vec![1, 2], vec![1.5, -2.0]))
        );
        assert!(m.is_empty());
    }

    #[test]
    fn checkpoint_save_rejects_bad_input() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("x.safetensors");
        let bad = vec![Tensor::new("w", vec![2, 2], vec![1.0f32; 3])];
        let e = save_tensors(&path, &bad, &BTreeMap::new()).expect_err("shape");
        assert!(matches!(e, TensorFileError::Shape { .. }), "{e}");
        let dup = vec![Tensor::scalar("w", 1.0), Tensor::scalar("w", 2.0)];
        let e = save_tensors(&path, &dup, &BTreeMap::new()).expect_err("dup");
        assert!(matches!(e, TensorFileError::DuplicateTensor { .. }), "{e}");
        assert!(!path.exists());
        let missing = dir.path().join("no/such/dir/x.safetensors");
        let e = save_tensors(&missing, &[], &BTreeMap::new()).expect_err("io");
        assert!(matches!(e, TensorFileError::Io { .. }), "{e}");
        let e = load_tensors(&missing).expect_err("io");
        assert!(e.to_string().contains("no/such/dir"), "{e}");
    }
}
