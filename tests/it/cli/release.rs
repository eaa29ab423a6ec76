//! A release as a student unpacks it: the binary with README.md, LICENSE and opengl.md in a folder of
//! their own, as dist lays out the archive (docs/ci.md, "Release archives"), run from an empty
//! folder with no cargo on the PATH and a HOME of its own. The binary embeds its shaders,
//! scripts, textures and the lab's checks, so it draws the repository's frame and writes a
//! workspace. The binary here is the test build's, not dist's release build; the Wine check
//! (.ci/windows-wine.sh) does the same for relief.exe.

use super::*;

fn unpacked(dir: &Path) -> PathBuf {
    let folder = dir.join("relief-release");
    std::fs::create_dir_all(&folder).unwrap();
    let bin = folder.join("relief");
    std::fs::copy(env!("CARGO_BIN_EXE_relief"), &bin).unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    for file in ["README.md", "LICENSE", "docs/opengl.md"] {
        let name = Path::new(file).file_name().unwrap();
        std::fs::copy(repo.join(file), folder.join(name)).unwrap();
    }
    bin
}

fn run_in(bin: &Path, cwd: &Path, home: &Path, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(cwd)
        .env_clear()
        .env("PATH", "/usr/bin:/bin")
        .env("HOME", home)
        .output()
        .expect("run the unpacked relief")
}

#[test]
fn an_unpacked_release_draws_the_repositorys_frame_from_an_empty_folder() {
    let dir = temp("release");
    let bin = unpacked(&dir);
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = run_in(&bin, &empty, &dir, &["shot", "-o", "x.png"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let listed: Vec<_> = std::fs::read_dir(&empty)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        listed,
        ["x.png"],
        "the shot writes its PNG and nothing else"
    );
    // The same shot in the repository, whose shaders/, scripts/ and textures/ it reads.
    let repo_png = dir.join("repo.png");
    let o = relief(&["shot", "-o", repo_png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read(empty.join("x.png")).unwrap() == std::fs::read(&repo_png).unwrap(),
        "the embedded files draw the repository's frame"
    );
    let o = run_in(&bin, &empty, &dir, &["init", "lab"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for file in ["shaders/surface.frag", "scripts/surfaces.rhai", "textures"] {
        assert!(empty.join("lab").join(file).exists(), "init wrote {file}");
    }
    let o = run_in(&bin, &empty, &dir, &["--version"]);
    let version = String::from_utf8_lossy(&o.stdout);
    assert!(
        version.starts_with(&format!("relief {} (", env!("CARGO_PKG_VERSION"))),
        "{version}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The completions and the man page that the archives ship (share/) are what this relief
/// prints, so they cannot drift from its options; and bash's completes a verb from its
/// first letters.
#[test]
fn the_shipped_completions_and_man_page_are_what_relief_prints() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = [
        (vec!["completions", "bash"], "share/completions/relief.bash"),
        (vec!["completions", "zsh"], "share/completions/_relief"),
        (vec!["completions", "fish"], "share/completions/relief.fish"),
        (
            vec!["completions", "powershell"],
            "share/completions/_relief.ps1",
        ),
        (vec!["man"], "share/man/man1/relief.1"),
    ];
    for (args, file) in shipped {
        let o = relief(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let on_disk = std::fs::read(repo.join(file)).unwrap();
        assert!(
            o.stdout == on_disk,
            "{file} is not what `relief {}` prints: run it again into the file",
            args.join(" ")
        );
    }
    // bash, given `relief sh` and asked to complete the second word: shot.
    let script = format!(
        "source {}; COMP_WORDS=(relief sh); COMP_CWORD=1; _relief relief sh relief; echo \"${{COMPREPLY[@]}}\"",
        repo.join("share/completions/relief.bash").display()
    );
    let o = Command::new("bash").args(["-c", &script]).output().unwrap();
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "shot",
        "{}",
        stderr(&o)
    );
    // A shell relief does not know is one line.
    let o = relief(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("relief: invalid value 'tcsh' for '<SHELL>'"),
        "{}",
        stderr(&o)
    );
}
