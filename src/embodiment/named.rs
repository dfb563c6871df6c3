//! The named robots: each a URDF the project wrote from `../shared/robot-facts/`, and a TOML
//! beside it with what URDF does not hold. Both are compiled into the binary.

use super::quadruped_urdf::quadruped_from_urdf;
use super::urdf::UrdfBody;
use super::{QuadrupedBody, WheeledBody};
use crate::config::{MountConfig, QuadrupedSidecar, RobotConfig};
use crate::error::{Error, Result};
use std::path::Path;

/// One robot: its body, and the sidecar's limits and cameras.
#[derive(Clone, Debug)]
pub struct NamedRobot {
    pub name: String,
    pub body: WheeledBody,
    pub config: RobotConfig,
}

/// Stands for fresh bodies of the training distribution, one per trial.
pub const RANDOM_WHEELED: &str = "random-wheeled";

const ROBOTS: [(&str, &str, &str); 4] = [
    (
        "jackal",
        include_str!("../../assets/robots/jackal.urdf"),
        include_str!("../../assets/robots/jackal.toml"),
    ),
    (
        "dingo",
        include_str!("../../assets/robots/dingo.urdf"),
        include_str!("../../assets/robots/dingo.toml"),
    ),
    (
        "create3",
        include_str!("../../assets/robots/create3.urdf"),
        include_str!("../../assets/robots/create3.toml"),
    ),
    (
        "turtlebot2",
        include_str!("../../assets/robots/turtlebot2.urdf"),
        include_str!("../../assets/robots/turtlebot2.toml"),
    ),
];

/// A named quadruped: its body and where its simulated camera sits.
#[derive(Clone, Debug)]
pub struct NamedQuadruped {
    pub name: String,
    pub body: QuadrupedBody,
    pub camera: MountConfig,
}

const QUADRUPEDS: [(&str, &str, &str); 3] = [
    (
        "go2",
        include_str!("../../assets/robots/go2.urdf"),
        include_str!("../../assets/robots/go2.toml"),
    ),
    (
        "a1",
        include_str!("../../assets/robots/a1.urdf"),
        include_str!("../../assets/robots/a1.toml"),
    ),
    (
        "anymal_b",
        include_str!("../../assets/robots/anymal_b.urdf"),
        include_str!("../../assets/robots/anymal_b.toml"),
    ),
];

/// The named quadrupeds.
pub fn quadruped_names() -> Vec<&'static str> {
    QUADRUPEDS.iter().map(|r| r.0).collect()
}

/// A named quadruped, built from its URDF through the same body type as the random ones.
pub fn named_quadruped(name: &str) -> Result<NamedQuadruped> {
    let Some(&(name, urdf, toml)) = QUADRUPEDS.iter().find(|r| r.0 == name) else {
        return Err(Error::Robot {
            source_name: format!("--robot {name}"),
            message: format!("unknown quadruped; known: {}", quadruped_names().join(", ")),
        });
    };
    let sidecar: QuadrupedSidecar =
        crate::config::parse(toml, Path::new(&format!("assets/robots/{name}.toml")))?;
    let body = quadruped_from_urdf(urdf, &format!("assets/robots/{name}.urdf"), &sidecar)?;
    Ok(NamedQuadruped {
        name: name.to_string(),
        body,
        camera: sidecar.camera,
    })
}

/// A quadruped from a user's URDF and its sidecar (the schema of `assets/robots/go2.toml`),
/// or `None` when the sidecar is not a quadruped's (it names no leg `layout`).
pub fn quadruped_from_files(urdf: &Path, sidecar: &Path) -> Result<Option<QuadrupedBody>> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| Error::Robot {
            source_name: p.display().to_string(),
            message: format!("cannot read the file: {e}"),
        })
    };
    let table: Option<toml::Table> = toml::from_str(&read(sidecar)?).ok();
    if !table.is_some_and(|t| t.contains_key("layout")) {
        return Ok(None);
    }
    let config: QuadrupedSidecar = crate::config::load(sidecar)?;
    let source = urdf.display().to_string();
    quadruped_from_urdf(&read(urdf)?, &source, &config).map(Some)
}

/// The names `--robot` takes.
pub fn names() -> Vec<&'static str> {
    ROBOTS
        .iter()
        .map(|r| r.0)
        .chain(std::iter::once(RANDOM_WHEELED))
        .collect()
}

/// A named robot (not `random-wheeled`).
pub fn named(name: &str) -> Result<NamedRobot> {
    let Some(&(name, urdf, toml)) = ROBOTS.iter().find(|r| r.0 == name) else {
        let message = if quadruped_names().contains(&name) {
            format!(
                "a quadruped, not a wheeled robot ({}); `xnav eval --robot {name} --policy dwa` \
                 evaluates it, and `xnav preview --robot {name} --side` draws it",
                names().join(", ")
            )
        } else {
            format!("unknown robot; known: {}", names().join(", "))
        };
        return Err(Error::Robot {
            source_name: format!("--robot {name}"),
            message,
        });
    };
    let source = format!("assets/robots/{name}.urdf");
    let urdf = UrdfBody::parse(urdf, &source)?;
    let config: RobotConfig =
        crate::config::parse(toml, Path::new(&format!("assets/robots/{name}.toml")))?;
    Ok(NamedRobot {
        name: name.to_string(),
        body: urdf.body(&config),
        config,
    })
}

/// A robot from a user's URDF and, if given, its sidecar TOML.
pub fn from_urdf(urdf: &Path, sidecar: Option<&Path>) -> Result<NamedRobot> {
    let source = urdf.display().to_string();
    let text = std::fs::read_to_string(urdf).map_err(|e| Error::Robot {
        source_name: source.clone(),
        message: format!("cannot read the file: {e}"),
    })?;
    let parsed = UrdfBody::parse(&text, &source)?;
    let config = match sidecar {
        Some(p) => crate::config::load(p)?,
        None => RobotConfig::default_for(parsed.length, parsed.height),
    };
    Ok(NamedRobot {
        name: parsed.name.clone(),
        body: parsed.body(&config),
        config,
    })
}
