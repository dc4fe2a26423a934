//! The iceoryx2 configuration of a run ([`run_config`]: defaults plus the
//! run's prefix) and of the process ([`settle_global_config`]: iceoryx2's
//! global config set to its defaults, so it never looks for a file).

use super::TransportError;
use iceoryx2::prelude::*;

/// The iceoryx2 configuration of a run: defaults plus the run's prefix.
/// Before the first one, iceoryx2's global config is set to its defaults
/// ([`settle_global_config`]), so iceoryx2 never looks for a config file.
pub fn run_config(prefix: &str) -> Result<Config, TransportError> {
    settle_global_config();
    let mut config = Config::default();
    config.global.prefix =
        FileName::new(prefix.as_bytes()).map_err(|e| TransportError::Ipc(format!("invalid iceoryx2 prefix: {e:?}")))?;
    Ok(config)
}

/// Set iceoryx2's process-wide config to its defaults, once. Every node of
/// a run has the run's own config, but iceoryx2's dead-node cleanup (on
/// node creation and drop, on opening a service) reads a dead node's config
/// from its details file, and when the node died before writing it (a child
/// killed during start-up) falls back to `Config::global_config()`: that
/// looks for `config/iceoryx2.toml` in the working directory, the user's
/// and the system's, and warns "No config file was loaded" when there is
/// none. Setting the global config from a file of our own (empty: every
/// default) first means that lookup never happens. A file that cannot be
/// written leaves iceoryx2 to its lookup (and its warning), nothing worse.
pub fn settle_global_config() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let path = std::env::temp_dir().join(format!("finepoint-iceoryx2-{}.toml", std::process::id()));
        let text = "# finepoint: iceoryx2's defaults as its global config (each run sets its own prefix)\n";
        if std::fs::write(&path, text).is_ok() {
            if let Ok(file) = FilePath::new(path.to_string_lossy().as_bytes()) {
                let _ = Config::setup_global_config_from_file(&file);
            }
            let _ = std::fs::remove_file(&path);
        }
    });
}
