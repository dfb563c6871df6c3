//! `xnav robots`: the named robots with their figures.

use xnav::config::{QuadrupedConfig, WheelConfig};
use xnav::embodiment::{named, named_quadruped, names, quadruped_names, LegLayout, RANDOM_WHEELED};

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
    quadrupeds()
}

/// The named quadrupeds, then the two procedural size classes.
fn quadrupeds() -> anyhow::Result<()> {
    let hfov = xnav::obs::RAY_FOV.to_degrees();
    println!();
    println!(
        "{:<15} {:<14} {:>7} {:>17} {:>13} {:>9} {:>11} {:>11}  camera (simulated {hfov:.0}°, base frame)",
        "robot", "type", "mass kg", "base l×w×h m", "thigh/calf m", "stand m", "Kp / Kd", "τ max N·m"
    );
    for name in quadruped_names() {
        let r = named_quadruped(name)?;
        let b = &r.body;
        let layout = match b.layout {
            LegLayout::Fe => "quadruped FE",
            LegLayout::Febk => "quadruped FEBK",
        };
        let tau = b.torque_limit.iter().cloned().fold(0.0, f32::max);
        println!(
            "{:<15} {:<14} {:>7.2} {:>17} {:>13} {:>9.3} {:>11} {:>11.1}  at ({:.3}, {:.3}, {:.3}), pitch {:.0}°",
            name,
            layout,
            b.mass(),
            format!("{:.3}×{:.3}×{:.3}", b.base_size.x, b.base_size.y, b.base_size.z),
            format!("{:.3}/{:.3}", b.legs[0].thigh_length(), b.legs[0].calf_length()),
            b.standing_height(),
            format!("{} / {}", b.kp, b.kd),
            tau,
            r.camera.x,
            r.camera.y,
            r.camera.z,
            r.camera.pitch_deg,
        );
    }
    let cfg = QuadrupedConfig::shipped();
    for (class, r) in [("small", &cfg.small), ("large", &cfg.large)] {
        println!(
            "{:<15} {:<14} {:>7} {:>17} {:>13} {:>9} {:>11} {:>11}  procedural (configs/quadruped.toml [{class}]), FE and FEBK",
            format!("random-{class}"),
            "quadruped",
            format!("{}–{}", r.total_mass[0], r.total_mass[1]),
            format!("scale {}–{}", r.scale[0], r.scale[1]),
            format!("calf {}–{}", r.calf[0], r.calf[1]),
            "",
            format!("{}/{} ×mℓ", r.kp, r.kd),
            "",
        );
    }
    Ok(())
}
