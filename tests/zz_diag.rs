use std::sync::Arc;
use xnav::config::WheelConfig;
use xnav::env::RaySource;
use xnav::eval::{CameraChoice, Protocol, RobotChoice, LAYOUTS, MAX_STEPS};
use xnav::policy::Expert;

#[test]
#[ignore]
fn diag() {
    let cfg = WheelConfig::shipped();
    let p = Protocol {
        trials: 200,
        layouts: LAYOUTS,
        max_steps: MAX_STEPS,
        seed: 0,
        camera: CameraChoice::Sim,
    };
    let sim = p.sim_config(&cfg);
    let grid = Arc::new(p.layouts(&sim));
    let (trials, _) = p.trials(&sim, &grid, &RobotChoice::RandomWheeled);
    let path = std::env::var("CKPT").unwrap();
    let mut e = Expert::load(std::path::Path::new(&path)).unwrap();
    let bar = indicatif::ProgressBar::hidden();
    let (res, _) = xnav::eval::run::run(&sim, grid, &trials, RaySource::Off, &mut e, &bar);
    for r in res.iter() {
        let t = &trials[r.trial];
        println!("lvl {} succ {} geo {:.2} path {:.2} ratio {:.2} ttg {:?} end_s {:.1} fd {:.2} vref {:.2} vmax {:.2}",
          r.level, r.success, r.geodesic, r.path_length, r.path_length / r.geodesic, r.time_to_goal, r.steps as f32 * 0.02, r.final_distance, t.episode.v_ref, t.body.max_lin_vel);
    }
}
