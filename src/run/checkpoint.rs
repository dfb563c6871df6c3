//! Checkpoint files, each written to a temporary file, synced and renamed, so that a kill never
//! leaves a torn file: the weights in safetensors with PyTorch's `[out, in]` layout, metadata
//! as JSON, and for resuming, the model with its parameter ids and the optimiser's state
//! (burnpack). A manifest written after them (`seal`) makes the set whole: a kill between two
//! files of one checkpoint leaves it unsealed or not matching its manifest (`verify`).

use crate::config::{Check, Validate};
use crate::error::{Error, Result};
use burn::module::Module;
use burn::optim::{ModuleOptimizer, OptimizerRecord};
use burn::store::{BurnToPyTorchAdapter, ModuleSnapshot, PyTorchToBurnAdapter, SafetensorsStore};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::path::{Path, PathBuf};

fn output(file: &Path, e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: file.to_path_buf(),
        message: e.to_string(),
    }
}

fn temporary(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `path` through a temporary file that `write` fills: the file is synced, renamed into
/// place and its folder synced, so that after a crash `path` holds the old contents or the new,
/// never part of them.
pub fn atomically(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| output(dir, format!("cannot create: {e}")))?;
    let tmp = temporary(path);
    write(&tmp)?;
    std::fs::File::open(&tmp)
        .and_then(|f| f.sync_all())
        .map_err(|e| output(&tmp, format!("cannot sync: {e}")))?;
    std::fs::rename(&tmp, path)
        .map_err(|e| output(path, format!("cannot rename into place: {e}")))?;
    sync_folder(dir)
}

/// Syncs the folder `dir`, so that a rename or removal in it survives a crash.
fn sync_folder(dir: &Path) -> Result<()> {
    std::fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(|e| output(dir, format!("cannot sync the folder: {e}")))
}

/// The files of a checkpoint `stem.*`, as every job writes them.
const PARTS: [&str; 5] = [
    "safetensors",
    "state.bpk",
    "optim.bpk",
    "json",
    "train.json",
];

/// `stem.manifest.json`: what a complete checkpoint holds.
#[derive(Debug, Serialize, Deserialize)]
struct Manifest {
    iteration: usize,
    files: Vec<Part>,
}

/// One file of a checkpoint: its name, length and 64-bit FNV-1a hash.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Part {
    name: String,
    bytes: u64,
    fnv1a: u64,
}

fn manifest_path(stem: &Path) -> PathBuf {
    stem.with_extension("manifest.json")
}

fn part(path: &Path) -> std::io::Result<Part> {
    let data = std::fs::read(path)?;
    let fnv1a = data.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    Ok(Part {
        name: path
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
        bytes: data.len() as u64,
        fnv1a,
    })
}

/// Removes the seal of `stem.*` before its files are written again (`latest.*`), so that a kill
/// while they are rewritten leaves them unsealed rather than sealed by the old manifest.
pub fn unseal(stem: &Path) -> Result<()> {
    let path = manifest_path(stem);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(output(&path, format!("cannot remove: {e}")))
        }
        _ => {}
    }
    sync_folder(path.parent().unwrap_or(Path::new(".")))
}

/// Seals the checkpoint `stem.*` of `iteration` once all its files are written.
pub fn seal(stem: &Path, iteration: usize) -> Result<()> {
    let files = PARTS
        .iter()
        .map(|ext| {
            let p = stem.with_extension(ext);
            part(&p).map_err(|e| output(&p, format!("cannot read it back: {e}")))
        })
        .collect::<Result<Vec<_>>>()?;
    save_json(&Manifest { iteration, files }, &manifest_path(stem))
}

/// The iteration of the complete checkpoint `stem.*`, or which of its files is missing or
/// differs from its manifest (a run killed while writing it).
pub fn verify(stem: &Path) -> Result<usize> {
    let path = manifest_path(stem);
    let weights = stem.with_extension("safetensors");
    if !path.exists() {
        return Err(Error::config(
            &weights,
            format!(
                "not a complete checkpoint: {} is missing (the run stopped while writing it, \
                 or it is not a training checkpoint)",
                path.display()
            ),
        ));
    }
    let manifest: Manifest = load_json(&path)?;
    for (ext, want) in PARTS.iter().zip(&manifest.files) {
        let p = stem.with_extension(ext);
        match part(&p) {
            Ok(got) if got == *want => {}
            Ok(_) => {
                return Err(Error::config(
                    &p,
                    format!("does not match {} (a torn checkpoint)", path.display()),
                ))
            }
            Err(e) => return Err(Error::config(&p, format!("cannot read it: {e}"))),
        }
    }
    if manifest.files.len() != PARTS.len() {
        return Err(Error::config(&path, "lists the wrong files"));
    }
    Ok(manifest.iteration)
}

/// The newest complete checkpoint in `dir` (its weights' path), if there is one.
pub fn newest_complete(dir: &Path) -> Option<PathBuf> {
    let entries = std::fs::read_dir(dir).ok()?;
    entries
        .filter_map(|e| {
            let name = e.ok()?.file_name().to_string_lossy().into_owned();
            let stem = dir.join(name.strip_suffix(".manifest.json")?);
            Some((verify(&stem).ok()?, stem))
        })
        .max_by_key(|(iteration, _)| *iteration)
        .map(|(_, stem)| stem.with_extension("safetensors"))
}

pub fn save_json<T: Serialize>(value: &T, path: &Path) -> Result<()> {
    atomically(path, |tmp| {
        let text = serde_json::to_string_pretty(value).map_err(|e| output(path, e))?;
        std::fs::write(tmp, text).map_err(|e| output(tmp, format!("cannot write: {e}")))
    })
}

pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::config(path, format!("cannot read the file: {e}")))?;
    parse_meta(&text, path)
}

/// Checkpoint metadata from its text (a file's, or one compiled in); `path` names it in messages.
pub fn parse_meta<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    serde_json::from_str(text)
        .map_err(|e| Error::config(path, format!("not a checkpoint's metadata: {e}")))
}

/// Checks what a checkpoint's metadata at `path` says before weights are built from it: the
/// format tag `found` is `wanted`, its configuration's values are in range, and `fault` (what
/// the caller found wrong with its layout or normaliser) is none.
pub fn check_meta(
    path: &Path,
    (found, wanted): (&str, &str),
    config: &impl Validate,
    fault: Option<String>,
) -> Result<()> {
    if found != wanted {
        return Err(Error::config(
            path,
            format!("format `{found}` is not `{wanted}`"),
        ));
    }
    let mut check = Check::default();
    config.validate(&mut check);
    if let Some(m) = check.into_error() {
        return Err(Error::config(path, format!("its configuration: {m}")));
    }
    match fault {
        Some(m) => Err(Error::config(path, m)),
        None => Ok(()),
    }
}

/// The metadata `NAME.json` beside the checkpoint `NAME.safetensors`, its path, and the name
/// reports give the policy (the file's stem).
pub fn load_meta<T: DeserializeOwned>(weights: &Path) -> Result<(T, PathBuf, String)> {
    if !weights.exists() {
        return Err(Error::config(
            weights,
            "no such checkpoint; policies: xnav, wheel-expert, dwa, or a checkpoint's .safetensors file",
        ));
    }
    let meta_path = weights.with_extension("json");
    if !meta_path.exists() {
        return Err(Error::config(
            weights,
            format!("its metadata {} is missing", meta_path.display()),
        ));
    }
    let meta = load_json(&meta_path)?;
    let name = weights
        .file_stem()
        .map_or("policy".into(), |s| s.to_string_lossy().into_owned());
    Ok((meta, meta_path, name))
}

/// The weights in safetensors, named by module path (`actor.layers.0.weight`, …).
pub fn save_weights<M: Module>(model: &M, path: &Path) -> Result<()> {
    atomically(path, |tmp| {
        let mut store = SafetensorsStore::from_file(tmp)
            .overwrite(true)
            .with_to_adapter(BurnToPyTorchAdapter);
        model.save_into(&mut store).map_err(|e| output(tmp, e))
    })
}

/// Loads weights saved by `save_weights` into `model`, which must have the same shapes;
/// `bytes` holds the file's contents when it is compiled in, `path` names it in messages.
pub fn load_weights<M: Module>(mut model: M, path: &Path, bytes: Option<&[u8]>) -> Result<M> {
    let store = match bytes {
        Some(b) => SafetensorsStore::from_bytes(Some(b.to_vec())),
        None => SafetensorsStore::from_file(path),
    };
    // Missing tensors and shapes are checked below, to name the first that does not fit in
    // one line.
    let mut store = store
        .with_from_adapter(PyTorchToBurnAdapter)
        .validate(false)
        .allow_partial(true);
    let applied = model
        .load_from(&mut store)
        .map_err(|e| Error::config(path, format!("cannot load the weights: {e}")))?;
    if let Some((name, _)) = applied.missing.first() {
        return Err(Error::config(
            path,
            format!(
                "no weights for `{name}` ({} of the metadata's tensors missing): the weights and \
                 the metadata beside them are of different models",
                applied.missing.len()
            ),
        ));
    }
    if !applied.errors.is_empty() {
        return Err(Error::config(
            path,
            format!(
                "weights of the wrong shape for its metadata's sizes ({} tensors): {}",
                applied.errors.len(),
                applied.errors[0]
            ),
        ));
    }
    Ok(model)
}

/// The model with its parameter ids and the optimiser's state, for resuming.
pub fn save_state<M: Module>(model: &M, optim: &ModuleOptimizer, stem: &Path) -> Result<()> {
    let model_path = stem.with_extension("state.bpk");
    atomically(&model_path, |tmp| {
        model.clone().save_file(tmp).map_err(|e| output(tmp, e))
    })?;
    let optim_path = stem.with_extension("optim.bpk");
    atomically(&optim_path, |tmp| {
        optim.to_record().save(tmp).map_err(|e| output(tmp, e))
    })
}

/// Restores what `save_state` wrote onto a model of the same shapes.
pub fn load_state<M: Module>(
    model: M,
    optim: ModuleOptimizer,
    stem: &Path,
) -> Result<(M, ModuleOptimizer)> {
    let model = load_model_state(model, stem)?;
    let optim_path = stem.with_extension("optim.bpk");
    let record = OptimizerRecord::load(&optim_path)
        .map_err(|e| Error::config(&optim_path, format!("cannot resume from it: {e}")))?;
    Ok((model, optim.load_record(record)))
}

/// Restores the model half of what `save_state` wrote.
fn load_model_state<M: Module>(model: M, stem: &Path) -> Result<M> {
    let model_path = stem.with_extension("state.bpk");
    model
        .try_load_file(&model_path)
        .map_err(|e| Error::config(&model_path, format!("cannot load a model from it: {e}")))
}
