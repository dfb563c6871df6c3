fn main() {
    let mut cfg = xnav::config::WheelConfig::shipped();
    for n in [1usize, 64, 1024] {
        cfg.env.num_envs = n;
        let steps = if n == 1 { 2000 } else { 200 };
        let r = xnav::bench::sim(&cfg, steps, xnav::env::RaySource::Fast);
        println!("{}", serde_json::to_string(&r).unwrap());
    }
    cfg.env.num_envs = 64;
    let r = xnav::bench::sim(&cfg, 20, xnav::env::RaySource::Camera);
    println!("{}", serde_json::to_string(&r).unwrap());
}
