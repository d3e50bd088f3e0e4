//! `vpm run SCENE.toml`: load a scene, run it, print the report.
use rust_vpm::scene::config::{OutputConfig, SceneConfig};
use rust_vpm::{run_scene, Result, VpmError};
use std::path::PathBuf;

/// Arguments of `vpm run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// SCENE.toml: the scene file (see docs/vpm-physics.md for its keys).
    #[arg(value_name = "SCENE.toml")]
    pub scene: PathBuf,

    /// Do not show a progress bar (it is never shown when stderr is not a terminal).
    #[arg(long)]
    pub no_progress: bool,

    /// Write particle files here instead of the scene's `output.dir`. Unlike `output.dir`
    /// (relative to the scene file), a relative path here is relative to the current
    /// directory. Enables output with default settings if the scene has no [output].
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
}

/// Run the subcommand.
pub fn run(args: RunArgs) -> Result<()> {
    let mut cfg = SceneConfig::from_file(&args.scene)?;
    if let Some(dir) = args.out_dir {
        // Made absolute so that run_scene does not re-base it on the scene's directory.
        let dir =
            if dir.is_absolute() { dir } else { std::env::current_dir().map_err(|e| VpmError::io(".", e))?.join(dir) };
        cfg.output.get_or_insert_with(OutputConfig::default).dir = dir;
    }
    let report = run_scene(&cfg, !args.no_progress)?;
    print!("{report}");
    Ok(())
}
