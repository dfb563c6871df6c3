//! The ONNX graphs of xnav's two networks, operator for operator what their burn modules
//! compute: the expert's actor MLP (rsl_rl's `ActorCritic.act_inference`) and Nav-ACT's one
//! forward pass (burn's post-norm `TransformerDecoder`: self-attention, cross-attention to the
//! memory, feed-forward, each followed by its layer norm). The observation normaliser is the
//! graph's first two operators, so both graphs read raw observations.

use super::onnx::{Attr, Dim, Graph};
use crate::error::{Error, Result};
use crate::nn::{values, Mlp, NavAct, Normalizer};
use crate::obs::UNIFIED_ACTION;
use burn::nn::activation::Activation;
use burn::nn::attention::MultiHeadAttention;
use burn::nn::{LayerNorm, Linear};

/// burn's `LayerNormConfig` default, which `TransformerDecoderConfig` passes on.
const LAYER_NORM_EPS: f32 = 1e-5;

/// The name of the batch dimension in the graphs' inputs and outputs.
pub const BATCH: &str = "batch";

fn unsupported(what: &str) -> Error {
    Error::Flag {
        flag: "--policy".into(),
        message: format!("its network uses {what}, which the ONNX export does not write"),
    }
}

/// (o − μ)/(σ + ε) over the last axis.
fn normalise(g: &mut Graph, x: &str, n: &Normalizer) -> String {
    let d = n.mean.len();
    let mean = g.constant("obs_mean", &[d], &n.mean);
    let scale = g.constant("obs_std", &[d], &n.scale());
    let centred = g.op("Sub", &[x, &mean], &[]);
    g.op("Div", &[&centred, &scale], &[])
}

/// x·W + b (burn stores W as `[in, out]`).
fn linear(g: &mut Graph, x: &str, l: &Linear) -> String {
    let [i, o] = l.weight.val().dims();
    let w = g.constant("weight", &[i, o], &values(l.weight.val()));
    let y = g.op("MatMul", &[x, &w], &[]);
    match &l.bias {
        Some(b) => {
            let b = g.constant("bias", &[o], &values(b.val()));
            g.op("Add", &[&y, &b], &[])
        }
        None => y,
    }
}

fn activation(g: &mut Graph, x: &str, a: &Activation) -> Result<String> {
    Ok(match a {
        Activation::Relu(_) => g.op("Relu", &[x], &[]),
        Activation::Elu(e) => g.op("Elu", &[x], &[Attr::Float("alpha", e.alpha as f32)]),
        _ => return Err(unsupported("an activation other than ReLU and ELU")),
    })
}

/// The actor MLP on raw observations `[batch, obs]`: the action means `[batch, actions]`.
pub fn actor(net: &Mlp, normalizer: &Normalizer) -> Result<(Graph, usize)> {
    let mut g = Graph::default();
    let d = normalizer.mean.len();
    let obs = g.input("obs", &[Dim::Named(BATCH), Dim::Fixed(d)]);
    let mut x = normalise(&mut g, &obs, normalizer);
    let (layers, act) = net.parts();
    for (k, l) in layers.iter().enumerate() {
        x = linear(&mut g, &x, l);
        if k + 1 < layers.len() {
            x = activation(&mut g, &x, act)?;
        }
    }
    let actions = layers
        .last()
        .expect("an MLP has layers")
        .weight
        .val()
        .dims()[1];
    g.output(&x, "action_mean", &[Dim::Named(BATCH), Dim::Fixed(actions)]);
    Ok((g, actions))
}

/// (x − mean)/√(var + ε)·γ + β over the last axis.
fn layer_norm(g: &mut Graph, x: &str, n: &LayerNorm) -> String {
    let axes = [Attr::Ints("axes", vec![-1]), Attr::Int("keepdims", 1)];
    let mean = g.op("ReduceMean", &[x], &axes);
    let centred = g.op("Sub", &[x, &mean], &[]);
    let square = g.op("Mul", &[&centred, &centred], &[]);
    let var = g.op("ReduceMean", &[&square], &axes);
    let eps = g.constant("eps", &[], &[LAYER_NORM_EPS]);
    let var = g.op("Add", &[&var, &eps], &[]);
    let sd = g.op("Sqrt", &[&var], &[]);
    let y = g.op("Div", &[&centred, &sd], &[]);
    let d = n.gamma.val().dims()[0];
    let gamma = g.constant("gamma", &[d], &values(n.gamma.val()));
    let y = g.op("Mul", &[&y, &gamma], &[]);
    match &n.beta {
        Some(b) => {
            let b = g.constant("beta", &[d], &values(b.val()));
            g.op("Add", &[&y, &b], &[])
        }
        None => y,
    }
}

/// Multi-head attention of `query` `[n, Lq, d]` over `memory` `[n, Lk, d]`:
/// softmax(Q·Kᵀ/√d_k)·V per head, the heads concatenated, then the output projection.
fn attention(g: &mut Graph, query: &str, memory: &str, m: &MultiHeadAttention) -> String {
    let (h, dk) = (m.n_heads as i64, m.d_k as i64);
    let heads = g.ints("heads", &[0, 0, h, dk]);
    let split = |g: &mut Graph, x: &str, perm: Vec<i64>| {
        let x = g.op("Reshape", &[x, &heads], &[]);
        g.op("Transpose", &[&x], &[Attr::Ints("perm", perm)])
    };
    let q = linear(g, query, &m.query);
    let k = linear(g, memory, &m.key);
    let v = linear(g, memory, &m.value);
    let q = split(g, &q, vec![0, 2, 1, 3]);
    let k = split(g, &k, vec![0, 2, 3, 1]);
    let v = split(g, &v, vec![0, 2, 1, 3]);
    let scores = g.op("MatMul", &[&q, &k], &[]);
    let root = g.constant("sqrt_dk", &[], &[(m.d_k as f32).sqrt()]);
    let scores = g.op("Div", &[&scores, &root], &[]);
    let weights = g.op("Softmax", &[&scores], &[Attr::Int("axis", -1)]);
    let context = g.op("MatMul", &[&weights, &v], &[]);
    let context = g.op(
        "Transpose",
        &[&context],
        &[Attr::Ints("perm", vec![0, 2, 1, 3])],
    );
    let joined = g.ints("joined", &[0, 0, h * dk]);
    let context = g.op("Reshape", &[&context, &joined], &[]);
    linear(g, &context, &m.output)
}

/// Nav-ACT on a raw memory `[batch, S_o, obs]` (oldest observation first): the action chunk
/// `[batch, S_a, 14]`, one unified action per query.
pub fn nav_act(net: &NavAct, normalizer: &Normalizer) -> Result<Graph> {
    let mut g = Graph::default();
    let d_obs = normalizer.mean.len();
    let [_, s_o, d] = net.memory_pos.val().dims();
    let [_, s_a, _] = net.queries.val().dims();
    let window = g.input(
        "window",
        &[Dim::Named(BATCH), Dim::Fixed(s_o), Dim::Fixed(d_obs)],
    );
    let x = normalise(&mut g, &window, normalizer);
    let x = linear(&mut g, &x, &net.encoder);
    let pos = g.constant("memory_pos", &[1, s_o, d], &values(net.memory_pos.val()));
    let memory = g.op("Add", &[&x, &pos], &[]);
    // The queries, repeated over the batch: Expand to [batch, S_a, d].
    let shape = g.op("Shape", &[&window], &[]);
    let (zero, one) = (g.ints("start", &[0]), g.ints("end", &[1]));
    let batch = g.op("Slice", &[&shape, &zero, &one], &[]);
    let rest = g.ints("query_shape", &[s_a as i64, d as i64]);
    let target_shape = g.op("Concat", &[&batch, &rest], &[Attr::Int("axis", 0)]);
    let queries = g.constant("queries", &[1, s_a, d], &values(net.queries.val()));
    let mut t = g.op("Expand", &[&queries, &target_shape], &[]);
    for layer in &net.decoder.layers {
        if layer.norm_first {
            return Err(unsupported("pre-norm decoder layers"));
        }
        let a = attention(&mut g, &t, &t, &layer.self_attn);
        let x = g.op("Add", &[&t, &a], &[]);
        t = layer_norm(&mut g, &x, &layer.norm_1);
        let a = attention(&mut g, &t, &memory, &layer.cross_attn);
        let x = g.op("Add", &[&t, &a], &[]);
        t = layer_norm(&mut g, &x, &layer.norm_2);
        let f = linear(&mut g, &t, &layer.pwff.linear_inner);
        let f = activation(&mut g, &f, &layer.pwff.activation)?;
        let f = linear(&mut g, &f, &layer.pwff.linear_outer);
        let x = g.op("Add", &[&t, &f], &[]);
        t = layer_norm(&mut g, &x, &layer.norm_3);
    }
    let out = linear(&mut g, &t, &net.head);
    g.output(
        &out,
        "chunk",
        &[
            Dim::Named(BATCH),
            Dim::Fixed(s_a),
            Dim::Fixed(UNIFIED_ACTION),
        ],
    );
    Ok(g)
}
