//! Checkpoint files, each written to a temporary file and renamed, so that a kill never leaves
//! a torn file: the weights in safetensors with PyTorch's `[out, in]` layout, metadata as JSON,
//! and for resuming, the model with its parameter ids and the optimiser's state (burnpack).

use crate::error::{Error, Result};
use burn::module::Module;
use burn::optim::{ModuleOptimizer, OptimizerRecord};
use burn::store::{BurnToPyTorchAdapter, ModuleSnapshot, PyTorchToBurnAdapter, SafetensorsStore};
use serde::{de::DeserializeOwned, Serialize};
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

/// Writes `path` through a temporary file that `write` fills, then renames it into place.
pub fn atomically(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| output(dir, format!("cannot create: {e}")))?;
    }
    let tmp = temporary(path);
    write(&tmp)?;
    std::fs::rename(&tmp, path).map_err(|e| output(path, format!("cannot rename into place: {e}")))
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
    let mut store = store.with_from_adapter(PyTorchToBurnAdapter);
    let applied = model
        .load_from(&mut store)
        .map_err(|e| Error::config(path, format!("cannot load the weights: {e}")))?;
    if let Some((name, _)) = applied.missing.first() {
        return Err(Error::config(path, format!("no weights for `{name}`")));
    }
    if !applied.errors.is_empty() {
        return Err(Error::config(
            path,
            format!("weights of the wrong shape: {:?}", applied.errors[0]),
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
    let model_path = stem.with_extension("state.bpk");
    let model = model
        .try_load_file(&model_path)
        .map_err(|e| Error::config(&model_path, format!("cannot resume from it: {e}")))?;
    let optim_path = stem.with_extension("optim.bpk");
    let record = OptimizerRecord::load(&optim_path)
        .map_err(|e| Error::config(&optim_path, format!("cannot resume from it: {e}")))?;
    Ok((model, optim.load_record(record)))
}
