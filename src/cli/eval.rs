//! `xnav eval --robot jackal,dingo --policy xnav,wheel-expert,dwa,oracle [--trials N]
//! [--json FILE] [--plot FILE.png]`

use super::{config_or, ConfigArg};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use xnav::config::{DwaConfig, InferenceMode, SizeClass, WheelConfig};
use xnav::embodiment::{
    from_urdf, named, named_quadruped, quadruped_from_files, quadruped_names, RANDOM_WHEELED,
};
use xnav::env::RaySource;
use xnav::eval::{
    evaluate, evaluate_legs, kind_table, level_table, size_class, table, CameraChoice, LegPolicy,
    LegRobot, Oracle, PathPlot, Protocol, RobotChoice, Summary,
};
use xnav::policy::expert::SHIPPED;
use xnav::policy::{nav_act, Dwa, Expert, LocoPolicy, NavActPolicy, Policy, SHIPPED_EXPERT};
use xnav::Error;

/// The random quadrupeds of each size class, as `--robot` names them.
const RANDOM_QUADRUPEDS: [(&str, SizeClass); 2] = [
    ("random-quadruped-small", SizeClass::Small),
    ("random-quadruped-large", SizeClass::Large),
];

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Robots, comma-separated: jackal, dingo, create3, turtlebot2, random-wheeled; the
    /// quadrupeds go2, a1, anymal_b, random-quadruped-small, random-quadruped-large (see
    /// `xnav robots`). Quadrupeds run the legs' protocol (rough obstacle fields and hard
    /// terrains, at the physics step and calf colliders of configs/quadruped.toml whatever the
    /// policy trained at) with `--policy dwa` or `oracle` walked by the locomotion policy of
    /// their size class, or with `--policy quad-expert` or a navigation expert's checkpoint.
    #[arg(long, value_delimiter = ',', default_value = "jackal")]
    robot: Vec<String>,
    /// Evaluate a robot described by this URDF instead of named robots: a differential-drive
    /// robot, or a 12-joint quadruped when its `--robot-config` is a quadruped's sidecar (the
    /// schema of assets/robots/go2.toml, with a leg `layout`).
    #[arg(long, value_name = "URDF", conflicts_with = "robot")]
    urdf: Option<PathBuf>,
    /// The URDF robot's limits and camera mount (the schema of assets/robots/jackal.toml), or a
    /// quadruped's layout, default pose, gains and camera (assets/robots/go2.toml).
    #[arg(long, value_name = "TOML", requires = "urdf")]
    robot_config: Option<PathBuf>,
    /// Policies, comma-separated: `xnav` (the shipped Nav-ACT, distilled here and compiled in),
    /// `wheel-expert` (the shipped PPO expert, compiled in), `dwa` (the classical baseline),
    /// `oracle` (A* on the true map and pure pursuit from the true pose: the layouts' ceiling),
    /// `quad-expert` (the shipped quadruped navigation experts: each size class's, and on the hard terrains its terrain expert where one is shipped), or a
    /// checkpoint (`NAME.safetensors` beside its `NAME.json`) of an expert (wheeled, or a
    /// quadruped navigation expert of `configs/quad_*.toml`) or of Nav-ACT (`xnav distill`). An expert reads the height scan and its body's
    /// parameters (privileged, simulation only), so it casts no rays; Nav-ACT and DWA read rays.
    #[arg(long, value_delimiter = ',', default_value = "xnav")]
    policy: Vec<String>,
    /// Locomotion checkpoints that walk the quadrupeds' commands, one per size class
    /// (default: the shipped assets/policies/quad_loco_{small,large}).
    #[arg(long, value_name = "CKPT", value_delimiter = ',')]
    loco: Vec<PathBuf>,
    /// DWA weights and sampling (default: the shipped configs/dwa.toml).
    #[arg(long, value_name = "TOML")]
    dwa_config: Option<PathBuf>,
    /// Trials per robot, spread over the 100 held-out layouts.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    trials: u32,
    /// Seed of the held-out layouts and trials (disjoint from every training seed).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robots' simulated 90° cameras, or their own.
    #[arg(long, value_enum, default_value = "sim")]
    camera: CameraChoice,
    /// Rays from the depth camera (as on the robot) or the fast raster rays (quicker).
    #[arg(long, value_enum, default_value = "camera")]
    rays: Rays,
    /// How Nav-ACT turns chunks into actions (default: its configuration's, `te` for wheels).
    #[arg(long, value_enum)]
    inference: Option<InferenceMode>,
    /// Nav-ACT's command deadband: a component within this share (0..=0.5) of the body's limit
    /// of zero is zero (default: its configuration's `inference.deadband`).
    #[arg(long, value_name = "SHARE", value_parser = deadband_share)]
    deadband: Option<f32>,
    /// Write every figure and the settings as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Draw each robot's first three trials from above, every policy's path overlaid, with a legend.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Rays {
    /// The robot's depth camera, its rays computed on the true map's raster as §IV-B1 would
    /// convert its image
    Camera,
    /// The same camera rendered in rapier and converted by §IV-B1 (the reference; slower)
    RenderedCamera,
    /// Rays traced on the raster from the camera's position over the full 90° (training's)
    Fast,
}

/// A quadruped `--robot` name: a named one or a random one of a size class.
fn leg_robot(name: &str) -> xnav::Result<Option<LegRobot>> {
    if let Some((_, class)) = RANDOM_QUADRUPEDS.iter().find(|r| r.0 == name) {
        return Ok(Some(LegRobot::Random(*class)));
    }
    if quadruped_names().contains(&name) {
        return Ok(Some(LegRobot::Named(Arc::new(named_quadruped(name)?.body))));
    }
    Ok(None)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = config_or(args.config.config.as_deref(), WheelConfig::shipped)?;
    let mut robots: Vec<(String, RobotChoice)> = Vec::new();
    let mut legs: Vec<(String, LegRobot)> = Vec::new();
    match &args.urdf {
        Some(path) => {
            let quadruped = match args.robot_config.as_deref() {
                Some(sidecar) => quadruped_from_files(path, sidecar)?,
                None => None,
            };
            if let Some(body) = quadruped {
                legs.push((body.name.clone(), LegRobot::Named(Arc::new(body))));
            } else {
                let r = from_urdf(path, args.robot_config.as_deref())?;
                robots.push((r.name.clone(), RobotChoice::Named(r)));
            }
        }
        None => {
            for name in &args.robot {
                if let Some(leg) = leg_robot(name)? {
                    legs.push((name.clone(), leg));
                } else {
                    robots.push(wheeled_robot(name)?);
                }
            }
        }
    }
    let dwa_cfg = match &args.dwa_config {
        Some(p) => xnav::config::load(p)?,
        None => DwaConfig::shipped(),
    };
    let protocol = Protocol::new(args.trials as usize, args.seed, args.camera);
    let mut summaries = Vec::new();
    let mut rays_used = Vec::new();
    let mut plot = args.plot.as_ref().map(|_| PathPlot::new(&cfg));
    if !legs.is_empty() {
        let mut locos = None;
        for name in &args.policy {
            if MODULAR.contains(&name.as_str()) {
                let locos = match &mut locos {
                    Some(l) => l,
                    None => locos.insert(locomotion_policies(&args.loco, &legs)?),
                };
                let mut policy = load_policy(name, &cfg, &dwa_cfg, None, None)?;
                let policy = LegPolicy::Modular(policy.as_mut());
                summaries.extend(evaluate_legs(
                    &cfg.task,
                    &protocol,
                    &legs,
                    policy,
                    locos,
                    plot.as_mut(),
                )?);
            } else {
                let (label, mut experts) = leg_experts(name, &legs)?;
                let policy = LegPolicy::Experts(label);
                summaries.extend(evaluate_legs(
                    &cfg.task,
                    &protocol,
                    &legs,
                    policy,
                    &mut experts,
                    plot.as_mut(),
                )?);
            }
        }
    }
    let mut policies = args
        .policy
        .iter()
        .filter(|_| !robots.is_empty())
        .map(|name| load_policy(name, &cfg, &dwa_cfg, args.inference, args.deadband))
        .collect::<anyhow::Result<Vec<_>>>()?;
    for policy in policies.iter_mut().filter(|_| !robots.is_empty()) {
        let rays = match args.rays {
            _ if !policy.reads_rays() => RaySource::Off,
            Rays::Camera => RaySource::Camera,
            Rays::RenderedCamera => RaySource::RenderedCamera,
            Rays::Fast => RaySource::Fast,
        };
        rays_used.push(rays.name());
        summaries.extend(evaluate(
            &cfg,
            &protocol,
            &robots,
            policy.as_mut(),
            rays,
            plot.as_mut(),
        )?);
    }
    print_summaries(&summaries);
    if let Some(path) = &args.json {
        let doc = json!({
            "settings": {
                "protocol": protocol,
                "rays": rays_used,
                "policy": args.policy,
                "dwa": dwa_cfg,
                "config": cfg,
                "threads": rayon::current_num_threads(),
                "xnav": env!("CARGO_PKG_VERSION"),
            },
            "results": summaries,
        });
        let text = serde_json::to_string_pretty(&doc)?;
        std::fs::write(path, text).map_err(|e| Error::Output {
            file: path.clone(),
            message: format!("cannot write the JSON: {e}"),
        })?;
    }
    if let (Some(p), Some(plot)) = (&args.plot, &plot) {
        plot.draw(p)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

/// The table, one line per policy and robot, and the per-level and per-kind tables.
pub(super) fn print_summaries(summaries: &[Summary]) {
    print!("{}", table(summaries));
    for s in summaries {
        println!(
            "{} on {}: {} trials, SR {:.3}, SPL {:.3}, collisions/trial {:.2}, {} out of bounds, fall rate {:.3}{}, {} infeasible, {:.0} s",
            s.policy, s.robot, s.trials, s.sr, s.spl, s.collisions_per_trial, s.out_of_bounds, s.fall_rate,
            s.time_to_fall_s.map_or(String::new(), |t| format!(
                " (median {t:.1} s in; {:.3} after reaching the goal)",
                s.fell_after_arrival
            )),
            s.infeasible, s.wall_s
        );
    }
    for s in summaries {
        print!("\n{}", level_table(s));
        print!("{}", kind_table(s));
    }
}

/// The wheeled robot a `--robot` name means: a named one or random-wheeled.
pub(super) fn wheeled_robot(name: &str) -> anyhow::Result<(String, RobotChoice)> {
    if name == RANDOM_WHEELED {
        return Ok((name.into(), RobotChoice::RandomWheeled));
    }
    Ok((name.into(), RobotChoice::Named(named(name)?)))
}

/// The size classes of `legs`, each once.
fn classes(legs: &[(String, LegRobot)]) -> Vec<SizeClass> {
    let mut classes: Vec<SizeClass> = Vec::new();
    for (_, robot) in legs {
        let class = match robot {
            LegRobot::Named(b) => size_class(b),
            LegRobot::Random(c) => *c,
        };
        if !classes.contains(&class) {
            classes.push(class);
        }
    }
    classes
}

/// The (v, ω) policies a quadruped runs walked by a locomotion policy.
const MODULAR: [&str; 2] = ["dwa", "oracle"];

/// The navigation experts that `--policy name` means on the quadrupeds of `legs`, and the name
/// reports give them: the shipped one of each size class (`quad-expert`), or one checkpoint.
fn leg_experts(
    name: &str,
    legs: &[(String, LegRobot)],
) -> anyhow::Result<(String, Vec<LocoPolicy>)> {
    if name == SHIPPED_EXPERT {
        let mut experts = Vec::new();
        for class in classes(legs) {
            experts.extend(LocoPolicy::shipped_experts(class)?);
        }
        return Ok((name.into(), experts));
    }
    let path = Path::new(name);
    if path.extension().is_some_and(|e| e == "safetensors") {
        let expert = LocoPolicy::load(path)?;
        if !expert.navigates() {
            return Err(Error::config(
                path,
                "a locomotion policy walks velocity commands, not to goals: pass it as `--loco` with `--policy dwa`",
            )
            .into());
        }
        let label = path
            .file_stem()
            .map_or(name.into(), |s| s.to_string_lossy().into_owned());
        return Ok((label, vec![expert]));
    }
    Err(Error::Flag {
        flag: format!("--policy {name}"),
        message: format!(
            "xnav has no general navigation policy for quadrupeds ({}) yet; run `--policy quad-expert` (the navigation experts), `--policy dwa` or `oracle` (walked by the locomotion policy of the robot's size class), or a navigation expert's checkpoint",
            legs.iter().map(|l| l.0.as_str()).collect::<Vec<_>>().join(", ")
        ),
    }
    .into())
}

/// The locomotion policies the quadrupeds of `legs` walk with: those of `given`, else the
/// shipped one of each size class they need.
fn locomotion_policies(
    given: &[PathBuf],
    legs: &[(String, LegRobot)],
) -> xnav::Result<Vec<LocoPolicy>> {
    if !given.is_empty() {
        return given.iter().map(|p| LocoPolicy::load(p)).collect();
    }
    classes(legs).into_iter().map(LocoPolicy::shipped).collect()
}

/// `dwa`, `oracle`, the shipped expert, or a checkpoint (an expert's, whose height scan must match
/// `cfg`'s, or Nav-ACT's, told apart by the format in its metadata).
fn load_policy(
    name: &str,
    cfg: &WheelConfig,
    dwa_cfg: &DwaConfig,
    inference: Option<InferenceMode>,
    deadband: Option<f32>,
) -> anyhow::Result<Box<dyn Policy>> {
    if name == "dwa" {
        return Ok(Box::new(Dwa::new(dwa_cfg.clone())));
    }
    if name == "oracle" {
        return Ok(Box::new(Oracle::new()));
    }
    if name == SHIPPED_EXPERT {
        return Err(Error::Flag {
            flag: format!("--policy {name}"),
            message: "the quadruped navigation experts walk quadrupeds only: pass go2, a1, anymal_b or random-quadruped-small|large as --robot".into(),
        }
        .into());
    }
    if name == nav_act::SHIPPED || (name != SHIPPED && is_nav_act(Path::new(name))) {
        let mut policy = if name == nav_act::SHIPPED {
            NavActPolicy::shipped()?
        } else {
            NavActPolicy::load(Path::new(name))?
        };
        if let Some(mode) = inference {
            policy.mode = mode;
        }
        if let Some(share) = deadband {
            policy.deadband = share;
        }
        return Ok(Box::new(policy));
    }
    let expert = if name == SHIPPED {
        Expert::shipped()?
    } else {
        Expert::load(Path::new(name))?
    };
    let scan = cfg.sensors.height_scan.grid();
    if expert.scan_points() != scan.0 * scan.1 {
        return Err(Error::config(
            name,
            format!(
                "it reads a height scan of {} points; this configuration's has {}",
                expert.scan_points(),
                scan.0 * scan.1
            ),
        )
        .into());
    }
    Ok(Box::new(expert))
}

/// `--deadband`: a share of the limits, 0..=0.5.
fn deadband_share(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if (0.0..=0.5).contains(&v) => Ok(v),
        _ => Err(format!("`{text}` is not a share of the limits in 0..=0.5")),
    }
}

/// Whether the checkpoint's metadata says it is Nav-ACT's.
fn is_nav_act(weights: &Path) -> bool {
    std::fs::read_to_string(weights.with_extension("json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["format"] == nav_act::FORMAT)
}
