//! `xnav export`: a policy's network as an ONNX file (`NAME.onnx`, opset 17, the observation
//! normaliser inside the graph) and its contract (`NAME.contract.json`): every input's layout
//! with offsets and units, the normaliser, the output's layout, and what the caller does with
//! the output (the temporal ensemble of Nav-ACT, the expert's command mapping).

mod graphs;
mod onnx;

pub use graphs::BATCH;

use crate::config::InferenceMode;
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, Normalizer};
use crate::obs::ExpertSpec;
use crate::policy::expert::ExpertMeta;
use crate::policy::expert::SHIPPED as WHEEL_EXPERT;
use crate::policy::nav_act::{self, SHIPPED as XNAV};
use crate::policy::{Expert, LocoPolicy, NavActPolicy};
use crate::run::checkpoint::atomically;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The format tag of the contract.
pub const CONTRACT_FORMAT: &str = "xnav-onnx-contract/1";

/// Units of the observation fields, by the layouts' field names (`obs::UnifiedLayout`,
/// `obs::ExpertLayout`, `obs::QuadLayout`).
const UNITS: &[(&str, &str)] = &[
    ("goal", "m, base frame (x forward, y left; REP 103)"),
    ("v_ref", "m/s"),
    ("size", "m (base length, width)"),
    (
        "proprio",
        "wheeled: v m/s, ω rad/s, zero-padded to 30; quadruped: base angular velocity rad/s, projected gravity, joint positions rad relative to the default pose, joint velocities rad/s",
    ),
    (
        "history",
        "frames of [a^uni (14), o^uni_prio (30)], newest first",
    ),
    (
        "rays",
        "m, horizontal distance per bearing, clamped to 0.2–8; ray i at −45° + 90°·(i + ½)/128 (ray 0 looks right)",
    ),
    ("last_action", "the previous action, shares of the limits"),
    ("time_left", "1 − t/T, dimensionless"),
    ("embodiment", "mass kg, base length, width, height m"),
    (
        "height_scan",
        "m, terrain height under each scan point relative to the base's floor",
    ),
    (
        "route",
        "remaining geodesic m, then the route's unit direction in the base frame",
    ),
    (
        "limits",
        "top speed m/s, top yaw rate rad/s, linear and angular acceleration",
    ),
    ("command", "v_x m/s, v_y m/s, ω_z rad/s in the base frame"),
    ("gait", "sin and cos of the gait clock's phase"),
    ("body", "the 12 body parameters of o_embod"),
    ("action", "the previous 12 joint actions"),
    (
        "nav",
        "goal m (base frame), v_ref m/s, λ_t, route hint (geodesic m, direction)",
    ),
];

/// The layout `layout` (serialised with `start..end` ranges) as named fields with offsets,
/// lengths and units.
fn fields(layout: &Value) -> Value {
    let mut out = serde_json::Map::new();
    for (name, v) in layout.as_object().into_iter().flatten() {
        let unit = UNITS.iter().find(|(n, _)| n == name).map(|(_, u)| *u);
        let (offset, len) = match v {
            Value::Object(r) => match (r["start"].as_u64(), r["end"].as_u64()) {
                (Some(s), Some(e)) => (s, e - s),
                _ => continue,
            },
            Value::Number(n) if name != "len" && name != "history_frames" => {
                (n.as_u64().unwrap_or(0), 1)
            }
            _ => continue,
        };
        if len == 0 {
            continue;
        }
        out.insert(
            name.clone(),
            json!({"offset": offset, "len": len, "unit": unit.unwrap_or("")}),
        );
    }
    Value::Object(out)
}

/// A contract: its head (format, policy, model file, opset, the checkpoint's format,
/// iteration and commit), then `body`'s fields.
fn contract(name: &str, (format, iteration, commit): (&str, usize, &str), body: Value) -> Value {
    let mut c = json!({
        "format": CONTRACT_FORMAT,
        "policy": name,
        "model": format!("{name}.onnx"),
        "opset": onnx::OPSET,
        "source": {"format": format, "iteration": iteration, "commit": commit},
    });
    if let (Some(c), Value::Object(body)) = (c.as_object_mut(), body) {
        c.extend(body);
    }
    c
}

fn normalizer(n: &Normalizer) -> Value {
    json!({
        "applied": "inside the graph: (o − mean) / (sqrt(var) + 0.01), per value",
        "mean": n.mean,
        "var": n.var,
    })
}

/// What was written.
pub struct Exported {
    pub onnx: PathBuf,
    pub contract: PathBuf,
    pub bytes: usize,
}

/// The policy `policy` (a shipped name or a checkpoint) exported into `out`.
pub fn export(policy: &str, out: &Path) -> Result<Exported> {
    let (name, model, contract) = build(policy)?;
    std::fs::create_dir_all(out).map_err(|e| Error::Output {
        file: out.to_path_buf(),
        message: e.to_string(),
    })?;
    let onnx = out.join(format!("{name}.onnx"));
    let contract_path = out.join(format!("{name}.contract.json"));
    let text = serde_json::to_string_pretty(&contract).expect("JSON values serialise");
    write_file(&onnx, &model)?;
    write_file(&contract_path, text.as_bytes())?;
    Ok(Exported {
        onnx,
        contract: contract_path,
        bytes: model.len(),
    })
}

/// Writes `bytes` to `path` through a temporary file (`run::checkpoint::atomically`).
fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    atomically(path, |tmp| {
        std::fs::write(tmp, bytes).map_err(|e| Error::Output {
            file: tmp.to_path_buf(),
            message: e.to_string(),
        })
    })
}

/// The serialised ONNX model of `policy` and its contract, with the name to file them under.
pub fn build(policy: &str) -> Result<(String, Vec<u8>, Value)> {
    let path = Path::new(policy);
    if policy == XNAV {
        return nav_act_model(NavActPolicy::shipped()?, XNAV);
    }
    if policy == WHEEL_EXPERT {
        return expert_model(Expert::shipped()?, WHEEL_EXPERT);
    }
    let name = path
        .file_stem()
        .map_or("policy".into(), |s| s.to_string_lossy().into_owned());
    let format = std::fs::read_to_string(path.with_extension("json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["format"].as_str().map(String::from));
    match format.as_deref() {
        Some(nav_act::FORMAT) => nav_act_model(NavActPolicy::load(path)?, &name),
        Some(f) if f.starts_with("xnav-quadruped") => loco_model(LocoPolicy::load(path)?, &name),
        // The wheeled expert's loader reports a missing or foreign file in one line.
        _ => expert_model(Expert::load(path)?, &name),
    }
}

fn nav_act_model(p: NavActPolicy, name: &str) -> Result<(String, Vec<u8>, Value)> {
    let g = graphs::nav_act(&p.model, &p.meta.normalizer)?;
    let m = &p.meta;
    let n = &m.config.nav_act;
    let inference = &m.config.inference;
    let doc = "Nav-ACT (X-Nav, Wang et al. RA-L 2025, §IV-B2): the last S_o unified observations in, one chunk of S_a unified actions out";
    let mode = match inference.wheeled {
        InferenceMode::Te => format!(
            "temporal ensemble (paper eq. 6): predict a chunk every step; the action at step t averages every stored chunk's prediction for t with weights exp(−{}·i), i = 0 the oldest; clear the stored chunks when an episode starts",
            inference.ensemble_k
        ),
        InferenceMode::First => "execute the chunk's first action; predict every step".into(),
        InferenceMode::Chunk => format!(
            "execute the chunk's {} actions open-loop, then predict the next",
            n.chunk
        ),
    };
    let contract = contract(
        name,
        (&m.format, m.iteration, &m.commit),
        json!({
            "inputs": [{
                "name": "window",
                "shape": [BATCH, n.obs_frames, m.layout.len],
                "dtype": "float32",
                "meaning": "the robot's last S_o unified observations (paper eq. 4), oldest first; the first observation of an episode fills all S_o tokens",
                "layout": fields(&serde_json::to_value(&m.layout).expect("layouts serialise")),
            }],
            "normalizer": normalizer(&m.normalizer),
            "outputs": [{
                "name": "chunk",
                "shape": [BATCH, n.chunk, crate::obs::UNIFIED_ACTION],
                "dtype": "float32",
                "meaning": "S_a unified actions for this step and the next S_a − 1: [v m/s, ω rad/s, 12 joint targets rad] each",
            }],
            "postprocess": {
                "inference": mode,
                "wheeled": format!("v and ω: a component within {} of the body's limit of zero is zero, else clamped to ±the limit", inference.deadband),
                "history": "after acting, push [the executed a^uni, this observation's o^uni_prio] onto the history (newest first)",
            },
        }),
    );
    Ok((name.into(), g.encode(name, doc), contract))
}

/// What an MLP policy's contract says besides its layout: the ONNX file's documentation, what
/// the input and the output are, and what the caller does with the output.
struct MlpText {
    doc: &'static str,
    input: &'static str,
    output: &'static str,
    postprocess: Value,
}

/// The actor MLP of `meta`'s policy `net` as ONNX, with its contract.
fn mlp_model<C: ExpertSpec>(
    net: &ActorCritic,
    meta: &ExpertMeta<C>,
    name: &str,
    text: MlpText,
) -> Result<(String, Vec<u8>, Value)> {
    let m = meta;
    let (g, actions) = graphs::actor(net.actor(), &m.normalizer)?;
    let contract = contract(
        name,
        (&m.format, m.iteration, &m.commit),
        json!({
            "inputs": [{
                "name": "obs",
                "shape": [BATCH, C::row_len(&m.layout)],
                "dtype": "float32",
                "meaning": text.input,
                "layout": fields(&serde_json::to_value(&m.layout).expect("layouts serialise")),
            }],
            "normalizer": normalizer(&m.normalizer),
            "outputs": [{
                "name": "action_mean",
                "shape": [BATCH, actions],
                "dtype": "float32",
                "meaning": text.output,
            }],
            "postprocess": text.postprocess,
        }),
    );
    Ok((name.into(), g.encode(name, text.doc), contract))
}

fn expert_model(p: Expert, name: &str) -> Result<(String, Vec<u8>, Value)> {
    let net = &p.meta.config.policy;
    let text = MlpText {
        doc: "X-Nav wheeled expert (§IV-A): the privileged observation in, the Gaussian policy's mean action out",
        input: "the expert's privileged observation (paper §IV-A1)",
        output: "(v, ω) as shares of the body's limits",
        postprocess: json!({
            "command": format!(
                "clamp each share to [−1, 1]; a share within {} of zero is zero; a backward v share is scaled by {}; then v × top speed, ω × top yaw rate",
                net.action_deadband, net.reverse_share
            ),
            "last_action": "the clamped shares are next step's last_action",
        }),
    };
    mlp_model(p.network(), &p.meta, name, text)
}

fn loco_model(p: LocoPolicy, name: &str) -> Result<(String, Vec<u8>, Value)> {
    let text = MlpText {
        doc: "xnav quadruped policy: the quadruped's observation row in, the Gaussian policy's mean joint actions out",
        input: "the quadruped's observation row",
        output: "12 joint actions, legs FL, FR, RL, RR, each hip abduction, hip flexion, knee",
        postprocess: json!({
            "joint_targets": format!(
                "q*_j = default_pose_j + {} × clamp(a_j, ±{}), with the robot's default pose (its sidecar, e.g. assets/robots/go2.toml), tracked by the joint PD controller",
                p.meta.config.action_scale(),
                p.meta.config.command.action_clip
            ),
        }),
    };
    mlp_model(p.network(), &p.meta, name, text)
}
