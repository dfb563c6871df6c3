//! `xnav robots`: the named robots with their figures.

use xnav::config::WheelConfig;
use xnav::embodiment::{named, names, RANDOM_WHEELED};

pub fn run() -> anyhow::Result<()> {
    let sim = &WheelConfig::shipped().sensors.camera;
    println!(
        "{:<15} {:<8} {:>7} {:>20} {:>9} {:>9} {:>9} {:>10}  camera (simulated: {:.0}° {}x{}; native)",
        "robot", "type", "mass kg", "footprint l×w×h m", "v m/s", "ω rad/s", "a m/s²", "α rad/s²",
        sim.hfov_deg, sim.width, sim.height
    );
    for name in names() {
        if name == RANDOM_WHEELED {
            let r = &WheelConfig::shipped().embodiment;
            println!(
                "{:<15} {:<8} {:>7} {:>20} {:>9} {:>9} {:>9} {:>10}  training distribution (configs/wheel.toml), held-out seeds",
                name,
                "wheeled",
                format!("{}–{}", r.mass[0], r.mass[1]),
                format!("{}–{} × {}–{}", r.length[0], r.length[1], r.width[0], r.width[1]),
                format!("{}–{}", r.max_lin_vel[0], r.max_lin_vel[1]),
                format!("{}–{}", r.max_ang_vel[0], r.max_ang_vel[1]),
                format!("{}–{}", r.max_lin_acc[0], r.max_lin_acc[1]),
                format!("{}–{}", r.max_ang_acc[0], r.max_ang_acc[1]),
            );
            continue;
        }
        let robot = named(name)?;
        let b = &robot.body;
        let m = &robot.config.camera;
        let native = robot
            .config
            .native_camera
            .as_ref()
            .map_or("none".to_string(), |n| {
                format!("{} {:.0}° {}x{}", n.name, n.hfov_deg, n.width, n.height)
            });
        println!(
            "{:<15} {:<8} {:>7.2} {:>20} {:>9.2} {:>9.2} {:>9.2} {:>10.2}  at ({:.3}, {:.3}, {:.3}); native: {native}",
            name,
            format!("wheeled {}", if b.shape == xnav::embodiment::WheeledShape::Cylinder { "○" } else { "□" }),
            b.mass,
            format!("{:.3}×{:.3}×{:.3}", b.length, b.width, b.height),
            b.max_lin_vel,
            b.max_ang_vel,
            b.max_lin_acc,
            b.max_ang_acc,
            m.x,
            m.y,
            m.z,
        );
    }
    Ok(())
}
