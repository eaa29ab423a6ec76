//! Keeping a workspace's files inside it. relief grades work it did not write
//! (`relief test --root` over a class), so an `#include` or a texture that resolves, after
//! symlinks, outside its folder is refused: no file the grader can read becomes shader
//! source, or an error line in a report a student sees (docs/errors.md).

use std::path::{Component, Path, PathBuf};

/// Whether `path` lies inside `root` once every symlink on the way is resolved. A path whose
/// end does not exist yet is judged by what exists of it, the rest taken as written.
pub fn within(path: &Path, root: &Path) -> bool {
    let Ok(root) = root.canonicalize() else {
        return false;
    };
    let Ok(absolute) = std::path::absolute(path) else {
        return false;
    };
    resolve(&absolute).starts_with(&root)
}

/// `path` (absolute) with its `.` and `..` applied and each existing prefix canonical, in
/// order: `shaders/link/../x` goes up from where `link` leads, as the file system does.
fn resolve(path: &Path) -> PathBuf {
    let mut resolved = PathBuf::new();
    for part in path.components() {
        match part {
            Component::Prefix(_) | Component::RootDir => resolved.push(part.as_os_str()),
            Component::CurDir => {}
            Component::ParentDir => {
                resolved.pop();
            }
            Component::Normal(name) => {
                resolved.push(name);
                if let Ok(real) = resolved.canonicalize() {
                    resolved = real;
                }
            }
        }
    }
    resolved
}

#[cfg(test)]
mod tests {
    use super::within;

    #[test]
    fn includes_stay_in_the_workspace_whatever_the_path_or_links_say() {
        let ws = std::env::temp_dir().join(format!("relief-confine-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&ws);
        std::fs::create_dir_all(ws.join("shaders/lib")).unwrap();
        std::fs::create_dir_all(ws.join("lib")).unwrap();
        let outside = ws.with_extension("outside");
        std::fs::create_dir_all(&outside).unwrap();
        let shaders = ws.join("shaders");
        assert!(within(&shaders.join("surface.frag"), &ws));
        assert!(within(&shaders.join("lib/noise.glsl"), &ws));
        assert!(
            within(&shaders.join("../lib/noise.glsl"), &ws),
            "the workspace's lib/"
        );
        assert!(
            within(&shaders.join("not-yet.glsl"), &ws),
            "a file not made yet"
        );
        // What `shaders/.join("/etc/hostname")` gives: the absolute path itself.
        assert!(!within(std::path::Path::new("/etc/hostname"), &ws));
        assert!(!within(
            &shaders.join("../../../../../../etc/hostname"),
            &ws
        ));
        assert!(!within(&shaders.join("../../x.glsl"), &ws));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&outside, shaders.join("away")).unwrap();
            std::os::unix::fs::symlink("/etc/hostname", shaders.join("host.glsl")).unwrap();
            std::os::unix::fs::symlink(ws.join("lib"), shaders.join("shared")).unwrap();
            assert!(
                !within(&shaders.join("away/x.glsl"), &ws),
                "a folder linked outside"
            );
            assert!(
                !within(&shaders.join("host.glsl"), &ws),
                "a file linked outside"
            );
            assert!(
                within(&shaders.join("shared/x.glsl"), &ws),
                "a link inside stays in"
            );
            // `..` after a link goes up from where the link leads.
            assert!(!within(&shaders.join("away/../relief/x"), &ws));
        }
        let _ = std::fs::remove_dir_all(&ws);
        let _ = std::fs::remove_dir_all(&outside);
    }
}
