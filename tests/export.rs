//! `xnav export`: the ONNX files, run by a pure-Rust ONNX runtime (tract), compute what xnav's
//! own networks compute on random observations, and the contract names the layout they read.

mod common;

use burn::tensor::{Tensor, TensorData};
use tract_onnx::prelude::*;
use xnav::nn::{device, matrix, values, Normalizer};
use xnav::policy::{Expert, NavActPolicy};

/// Observations around the normaliser's mean, within two of its standard deviations.
fn observations(n: &Normalizer, rows: usize, seed: u32) -> Vec<f32> {
    let mut state = seed.wrapping_mul(2_654_435_761).max(1);
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32
    };
    let d = n.mean.len();
    (0..rows * d)
        .map(|k| {
            let (m, v) = (n.mean[k % d], n.var[k % d]);
            m + (v.sqrt() + 0.1) * (4.0 * uniform() - 2.0)
        })
        .collect()
}

/// The ONNX model `bytes` run by tract on `input` of `shape`.
fn tract_run(bytes: &[u8], shape: &[usize], input: Vec<f32>) -> Vec<f32> {
    let model = tract_onnx::onnx()
        .model_for_read(&mut std::io::Cursor::new(bytes))
        .unwrap()
        .with_input_fact(0, f32::fact(shape).into())
        .unwrap()
        .into_optimized()
        .unwrap()
        .into_runnable()
        .unwrap();
    let input = tract_ndarray::ArrayD::from_shape_vec(shape.to_vec(), input).unwrap();
    let out = model.run(tvec!(input.into_tensor().into())).unwrap();
    out[0]
        .to_array_view::<f32>()
        .unwrap()
        .iter()
        .copied()
        .collect()
}

fn assert_close(a: &[f32], b: &[f32], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: sizes");
    let worst = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(worst <= 1e-5, "{what}: ONNX and xnav differ by {worst}");
}

#[test]
fn the_wheeled_expert_in_onnx_computes_its_actions() {
    let (name, bytes, contract) = xnav::export::build("wheel-expert").unwrap();
    assert_eq!(name, "wheel-expert");
    let expert = Expert::shipped().unwrap();
    let meta = &expert.meta;
    let (rows, d) = (5, meta.layout.len);
    let obs = observations(&meta.normalizer, rows, 7);
    let ours = {
        let mut x = obs.clone();
        meta.normalizer.apply(&mut x);
        values(expert.network().policy(matrix(x, rows, d, &device())).mean)
    };
    let theirs = tract_run(&bytes, &[rows, d], obs);
    assert_close(&theirs, &ours, "wheel-expert");
    let layout = &contract["inputs"][0]["layout"];
    assert_eq!(
        layout["height_scan"]["offset"],
        meta.layout.height_scan.start
    );
    assert_eq!(layout["height_scan"]["len"], meta.layout.height_scan.len());
    assert_eq!(contract["inputs"][0]["shape"][1], d);
}

#[test]
fn nav_act_in_onnx_computes_its_chunks() {
    let (_, bytes, contract) = xnav::export::build("xnav").unwrap();
    let policy = NavActPolicy::shipped().unwrap();
    let meta = &policy.meta;
    let (n, s_o, d) = (3, meta.config.nav_act.obs_frames, meta.layout.len);
    let window = observations(&meta.normalizer, n * s_o, 11);
    let ours = {
        let mut x = window.clone();
        meta.normalizer.apply(&mut x);
        let t = Tensor::from_data(TensorData::new(x, [n, s_o, d]), &device());
        values(policy.model.forward(t))
    };
    let theirs = tract_run(&bytes, &[n, s_o, d], window);
    assert_close(&theirs, &ours, "xnav");
    let layout = &contract["inputs"][0]["layout"];
    assert_eq!(layout["rays"]["offset"], meta.layout.rays.start);
    assert_eq!(layout["rays"]["len"], 128);
    assert_eq!(
        contract["outputs"][0]["shape"][1],
        meta.config.nav_act.chunk
    );
}

#[test]
fn export_writes_both_files_and_rejects_an_unknown_policy() {
    let dir = common::scratch("export", "files");
    let out = dir.to_str().unwrap();
    let (code, stdout, stderr) =
        common::xnav(&["export", "--policy", "wheel-expert", "--out", out]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wheel-expert.onnx"), "{stdout}");
    let contract: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("wheel-expert.contract.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(contract["format"], xnav::export::CONTRACT_FORMAT);
    assert!(dir.join("wheel-expert.onnx").metadata().unwrap().len() > 10_000);
    let (code, _, stderr) =
        common::xnav(&["export", "--policy", "no_such.safetensors", "--out", out]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("no_such.safetensors"), "{stderr}");
}
