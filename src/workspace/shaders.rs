//! Where a workspace's shader files come from, for the preprocessor (`shader_pp::Loader`):
//! the workspace's shaders/ (confined to the workspace), the scripts' generated surfaces, and
//! the embedded defaults, which stand in for a workspace without shaders/ and for the files
//! relief added after an older `relief init` ([`ADDED_SHADERS`]).

use super::{display, Workspace, ADDED_SHADERS, GENERATED_SURFACES, SHADERS};
use crate::shader_pp::{Loader, PpError};

/// See [`Workspace::default_shaders`].
pub struct DefaultShaders<'a>(pub(super) &'a Workspace);

impl Loader for DefaultShaders<'_> {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        if name == GENERATED_SURFACES {
            return self.0.load(name);
        }
        SHADERS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| (text.to_string(), format!("<embedded>/shaders/{n}")))
            .ok_or_else(|| PpError::Read {
                file: format!("<embedded>/shaders/{name}"),
                reason: "no such embedded shader".to_string(),
            })
    }
}

impl Loader for Workspace {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        if name == GENERATED_SURFACES {
            return self
                .generated
                .clone()
                .map(|text| (text, "<generated from scripts>".to_string()))
                .ok_or_else(|| PpError::Read {
                    file: name.to_string(),
                    reason: "the scripts were not loaded".to_string(),
                });
        }
        match self.shader_dir() {
            Some(dir) => {
                let path = dir.join(name);
                let shown = display(&path);
                // An absolute path, a `..` or a link that leaves the workspace.
                if !crate::confine::within(&path, &self.root) {
                    return Err(PpError::Read {
                        file: shown,
                        reason: "outside the workspace".to_string(),
                    });
                }
                if let Some(text) = self.overrides.as_ref().and_then(|o| o.get(name)) {
                    return Ok((text.clone(), shown));
                }
                let missing = !path.exists() && ADDED_SHADERS.contains(&name);
                if missing {
                    warn_once(&shown);
                    return self.default_shaders().load(name);
                }
                std::fs::read_to_string(&path)
                    .map(|text| (text, shown.clone()))
                    .map_err(|e| {
                        let mut reason = e.to_string();
                        // A workspace made by an older relief lacks the files added since.
                        if e.kind() == std::io::ErrorKind::NotFound
                            && SHADERS.iter().any(|(n, _)| *n == name)
                        {
                            reason.push_str(
                                "; relief ships this file: relief init on the workspace \
                                 writes the missing defaults and keeps yours",
                            );
                        }
                        PpError::Read {
                            file: shown,
                            reason,
                        }
                    })
            }
            None => self.default_shaders().load(name),
        }
    }
}

/// Says once per process that `shown` (an added shader the workspace lacks) comes from the
/// embedded defaults.
fn warn_once(shown: &str) {
    static WARNED: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let mut warned = WARNED.lock().unwrap_or_else(|e| e.into_inner());
    if !warned.iter().any(|w| w == shown) {
        warned.push(shown.to_string());
        log::warn!(
            "{shown}: not in this workspace (made by an older relief), using relief's own; \
             relief init on the workspace writes it and keeps your files"
        );
    }
}
