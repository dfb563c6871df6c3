use std::process::ExitCode;

fn main() -> ExitCode {
    xnav_cli::run()
}

mod xnav_cli {
    pub fn run() -> std::process::ExitCode {
        std::process::ExitCode::SUCCESS
    }
}
