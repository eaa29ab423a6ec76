//! relief runs on OpenGL 4.1 core (README), the newest GL macOS offers, and there only in a
//! forward-compatible context. This test lists every glow call and `glow::` constant in src/
//! and checks each against the 4.1 core profile computed from the Khronos registry's gl.xml
//! (the `khronos_api` crate), so a call from a later version or from the compatibility
//! profile fails here instead of on a Mac.
//!
//! A call counts as a glow call when it is made on a binding named `gl` (`gl.x(`,
//! `self.gl.x(`, `gpu.gl.x(`) in a file that brings `glow::HasContext` into scope, or is
//! spelled `HasContext::x(`. The glow method's GL command is its name in glCamelCase
//! (`bind_vertex_array` -> glBindVertexArray) unless [`IRREGULAR`] says otherwise; a name
//! that maps to no command of gl.xml fails the test until it is added to the table.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// glow methods whose GL commands are not the glCamelCase of their name (checked against
/// glow 0.17's native.rs: the commands each method's body calls).
const IRREGULAR: &[(&str, &[&str])] = &[
    ("buffer_data_size", &["glBufferData"]),
    ("buffer_data_u8_slice", &["glBufferData"]),
    ("create_buffer", &["glGenBuffers"]),
    ("create_framebuffer", &["glGenFramebuffers"]),
    ("create_query", &["glGenQueries"]),
    ("create_renderbuffer", &["glGenRenderbuffers"]),
    ("create_texture", &["glGenTextures"]),
    ("create_vertex_array", &["glGenVertexArrays"]),
    ("delete_buffer", &["glDeleteBuffers"]),
    ("delete_framebuffer", &["glDeleteFramebuffers"]),
    ("delete_query", &["glDeleteQueries"]),
    // glow 0.17's get_query_parameter_u32/u64 call glGetQueryBufferObjectiv's presence (4.5)
    // into the decision; src/gpu/query.rs uses this one, which checks the 3.3 function.
    (
        "get_query_parameter_u64_with_offset",
        &["glGetQueryObjectui64v"],
    ),
    ("delete_renderbuffer", &["glDeleteRenderbuffers"]),
    ("delete_texture", &["glDeleteTextures"]),
    ("framebuffer_texture_2d", &["glFramebufferTexture2D"]),
    ("delete_vertex_array", &["glDeleteVertexArrays"]),
    ("get_parameter_i32", &["glGetIntegerv"]),
    ("get_parameter_texture", &["glGetIntegerv"]),
    ("get_parameter_string", &["glGetString"]),
    (
        "get_program_info_log",
        &["glGetProgramiv", "glGetProgramInfoLog"],
    ),
    ("get_program_link_status", &["glGetProgramiv"]),
    ("get_shader_compile_status", &["glGetShaderiv"]),
    (
        "get_shader_info_log",
        &["glGetShaderiv", "glGetShaderInfoLog"],
    ),
    ("patch_parameter_i32", &["glPatchParameteri"]),
    ("pixel_store_i32", &["glPixelStorei"]),
    ("tex_image_2d", &["glTexImage2D"]),
    ("tex_parameter_i32", &["glTexParameteri"]),
    ("tex_storage_2d", &["glTexStorage2D"]),
    ("uniform_1_f32", &["glUniform1f"]),
    ("uniform_1_i32", &["glUniform1i"]),
    ("uniform_2_f32", &["glUniform2f"]),
    ("uniform_3_f32", &["glUniform3f"]),
    ("uniform_4_f32", &["glUniform4f"]),
    ("uniform_matrix_4_f32_slice", &["glUniformMatrix4fv"]),
    ("vertex_attrib_pointer_f32", &["glVertexAttribPointer"]),
    // Methods of the `Arc<glow::Context>` itself, not of the GL API.
    ("clone", &[]),
];

/// The 4.1 core profile and where everything else in gl.xml comes from.
struct Registry {
    commands: BTreeSet<String>,
    enums: BTreeSet<String>,
    /// Every command and enum of gl.xml -> the version or extensions that bring it.
    origin: BTreeMap<String, String>,
}

fn version(number: &str) -> (u32, u32) {
    let (major, minor) = number
        .split_once('.')
        .expect("feature number is major.minor");
    (major.parse().unwrap(), minor.parse().unwrap())
}

fn registry() -> Registry {
    let text = std::str::from_utf8(khronos_api::GL_XML).expect("gl.xml is UTF-8");
    let doc = roxmltree::Document::parse(text).expect("gl.xml parses");
    let (mut commands, mut enums) = (BTreeSet::new(), BTreeSet::new());
    let mut removed = BTreeSet::new();
    let mut origin = BTreeMap::new();
    let named = |n: roxmltree::Node| {
        n.children()
            .filter(|c| c.has_tag_name("command") || c.has_tag_name("enum"))
            .filter_map(|c| Some((c.has_tag_name("command"), c.attribute("name")?.to_string())))
            .collect::<Vec<_>>()
    };
    let features = doc
        .descendants()
        .filter(|n| n.has_tag_name("feature") && n.attribute("api") == Some("gl"));
    for feature in features {
        let number = feature.attribute("number").unwrap();
        let core41 = version(number) <= (4, 1);
        for block in feature.children().filter(|n| n.is_element()) {
            let profile = block.attribute("profile");
            for (is_command, name) in named(block) {
                if block.has_tag_name("require") {
                    origin
                        .entry(name.clone())
                        .or_insert_with(|| format!("OpenGL {number}"));
                    if core41 && profile != Some("compatibility") {
                        let set = if is_command {
                            &mut commands
                        } else {
                            &mut enums
                        };
                        set.insert(name);
                    }
                } else if block.has_tag_name("remove") && core41 && profile == Some("core") {
                    removed.insert(name);
                }
            }
        }
    }
    for name in &removed {
        commands.remove(name);
        enums.remove(name);
        let first = origin.get(name).cloned().unwrap_or_default();
        origin.insert(
            name.clone(),
            format!("{first}, compatibility profile only (removed from core in 3.2)"),
        );
    }
    // Extensions, for names no version brings and to name the alternative to a version.
    let mut extensions: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for ext in doc.descendants().filter(|n| n.has_tag_name("extension")) {
        let supported = ext.attribute("supported").unwrap_or("");
        if !supported.split('|').any(|s| s == "gl" || s == "glcore") {
            continue;
        }
        let ext_name = ext.attribute("name").unwrap().to_string();
        for block in ext.children().filter(|n| n.has_tag_name("require")) {
            for (_, name) in named(block) {
                extensions.entry(name).or_default().push(ext_name.clone());
            }
        }
    }
    for (name, exts) in extensions {
        let exts = exts[..exts.len().min(2)].join(" or ");
        match origin.get_mut(&name) {
            Some(o) => *o = format!("{o}, or {exts}"),
            None => {
                origin.insert(name, exts);
            }
        }
    }
    Registry {
        commands,
        enums,
        origin,
    }
}

/// `bind_vertex_array` -> `glBindVertexArray`.
fn camel(method: &str) -> String {
    let mut out = String::from("gl");
    for part in method.split('_').filter(|p| !p.is_empty()) {
        let mut chars = part.chars();
        out.extend(chars.next().map(|c| c.to_ascii_uppercase()));
        out.push_str(chars.as_str());
    }
    out
}

/// The source with comments and string literals blanked (newlines kept, so lines stay).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, c: u8| out.push(if c == b'\n' { b'\n' } else { b' ' });
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                blank(&mut out, b[i]);
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    out.extend(b"  ");
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    out.extend(b"  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, b[i]);
                    i += 1;
                }
            }
        } else if b[i] == b'"' {
            out.push(b'"');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                let n = if b[i] == b'\\' { 2 } else { 1 };
                for &c in &b[i..(i + n).min(b.len())] {
                    blank(&mut out, c);
                }
                i += n;
            }
            out.push(b'"');
            i += 1;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

struct Use {
    /// The glow method, or `glow::NAME` for a constant.
    what: String,
    at: String,
}

fn ident_at(b: &[u8], i: usize) -> &str {
    let end = (i..b.len())
        .find(|&j| !(b[j].is_ascii_alphanumeric() || b[j] == b'_'))
        .unwrap_or(b.len());
    std::str::from_utf8(&b[i..end]).unwrap()
}

fn skip_space(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// Every glow call and `glow::` constant in one file's code.
fn scan(shown: &str, text: &str) -> (Vec<Use>, Vec<Use>) {
    let code = code_only(text);
    let b = code.as_bytes();
    let line = |i: usize| 1 + b[..i].iter().filter(|&&c| c == b'\n').count();
    let word_start = |i: usize| i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
    let has_context = code.contains("HasContext");
    let (mut calls, mut constants) = (Vec::new(), Vec::new());
    for i in 0..b.len() {
        if !word_start(i) {
            continue;
        }
        let word = ident_at(b, i);
        let after = skip_space(b, i + word.len());
        let sep = &code[after..];
        let method_at = match word {
            "gl" if has_context && sep.starts_with('.') => Some(skip_space(b, after + 1)),
            "HasContext" if sep.starts_with("::") => Some(skip_space(b, after + 2)),
            "glow" if sep.starts_with("::") => {
                let name = ident_at(b, skip_space(b, after + 2));
                let caps = |c: char| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_';
                if name.starts_with(|c: char| c.is_ascii_uppercase()) && name.chars().all(caps) {
                    constants.push(Use {
                        what: format!("glow::{name}"),
                        at: format!("{shown}:{}", line(i)),
                    });
                }
                None
            }
            _ => None,
        };
        if let Some(m) = method_at {
            let method = ident_at(b, m);
            let open = skip_space(b, m + method.len());
            if !method.is_empty()
                && (code[open..].starts_with('(') || code[open..].starts_with("::<"))
            {
                calls.push(Use {
                    what: method.to_string(),
                    at: format!("{shown}:{}", line(m)),
                });
            }
        }
    }
    (calls, constants)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every glow call and constant under src/, in file order.
fn uses() -> (Vec<Use>, Vec<Use>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    files.sort();
    let (mut calls, mut constants) = (Vec::new(), Vec::new());
    for path in files {
        let shown = path.strip_prefix(root).unwrap().display().to_string();
        let (c, k) = scan(&shown, &std::fs::read_to_string(&path).unwrap());
        calls.extend(c);
        constants.extend(k);
    }
    (calls, constants)
}

/// Where a name that is not 4.1 core comes from, for the failure message.
fn needs(registry: &Registry, name: &str) -> String {
    registry
        .origin
        .get(name)
        .cloned()
        .unwrap_or_else(|| "not in gl.xml at all".to_string())
}

#[test]
fn every_gl_call_and_constant_is_in_the_4_1_core_profile() {
    let registry = registry();
    let (calls, constants) = uses();
    assert!(
        calls.len() > 100,
        "the scan found only {} glow calls",
        calls.len()
    );
    let table: BTreeMap<&str, &[&str]> = IRREGULAR.iter().copied().collect();
    let mut problems = Vec::new();
    let mut used = BTreeSet::new();
    for call in &calls {
        let commands: Vec<String> = match table.get(call.what.as_str()) {
            Some(commands) => commands.iter().map(|c| c.to_string()).collect(),
            None => {
                let guess = camel(&call.what);
                if !registry.origin.contains_key(&guess) {
                    problems.push(format!(
                        "{}: glow's `{}` maps to no GL command (`{guess}` is not in gl.xml): \
                         add it to IRREGULAR in tests/it/gl41.rs with the command(s) glow calls",
                        call.at, call.what
                    ));
                    continue;
                }
                vec![guess]
            }
        };
        for command in commands {
            if !registry.commands.contains(&command) {
                problems.push(format!(
                    "{}: `{}` calls {command}, which is not OpenGL 4.1 core: it needs {}",
                    call.at,
                    call.what,
                    needs(&registry, &command)
                ));
            }
            used.insert(command);
        }
    }
    for constant in &constants {
        let name = format!("GL_{}", constant.what.trim_start_matches("glow::"));
        if !registry.enums.contains(&name) {
            problems.push(format!(
                "{}: {} ({name}) is not OpenGL 4.1 core: it needs {}",
                constant.at,
                constant.what,
                needs(&registry, &name)
            ));
        }
    }
    eprintln!(
        "{} glow calls ({} GL commands) and {} constants checked against OpenGL 4.1 core",
        calls.len(),
        used.len(),
        constants.len()
    );
    assert!(problems.is_empty(), "\n{}\n", problems.join("\n"));
}

#[test]
fn the_registry_reading_knows_4_1_core() {
    let r = registry();
    for inside in [
        "glPatchParameteri",
        "glLineWidth",
        "glGetStringi",
        "glProgramUniform1f",
    ] {
        assert!(r.commands.contains(inside), "{inside} is 4.1 core");
    }
    for (outside, why) in [
        ("glTexStorage2D", "OpenGL 4.2"),
        ("glDebugMessageCallback", "OpenGL 4.3"),
        ("glBegin", "removed from core in 3.2"),
        ("glCreateBuffers", "OpenGL 4.5"),
    ] {
        assert!(!r.commands.contains(outside), "{outside} is not 4.1 core");
        assert!(
            needs(&r, outside).contains(why),
            "{outside}: {}",
            needs(&r, outside)
        );
    }
    assert!(r.enums.contains("GL_PATCHES") && !r.enums.contains("GL_QUADS"));
    assert!(!r.enums.contains("GL_LUMINANCE") && r.enums.contains("GL_RED"));
}

#[test]
fn the_scan_finds_calls_across_lines_and_skips_comments() {
    let text = "use glow::HasContext;\n// gl.tex_storage_2d(x)\nfn f() {\n    self.gl\n        \
                .clear(glow::COLOR_BUFFER_BIT);\n    let s = \"gl.begin(\";\n    \
                HasContext::get_error(&gl);\n}\n";
    let (calls, constants) = scan("x.rs", text);
    let found: Vec<String> = calls
        .iter()
        .map(|c| format!("{} {}", c.what, c.at))
        .collect();
    assert_eq!(found, ["clear x.rs:5", "get_error x.rs:7"]);
    assert_eq!(constants.len(), 1);
    assert_eq!(constants[0].what, "glow::COLOR_BUFFER_BIT");
    // Without HasContext in scope, `gl.` is some other type (the window's surface).
    assert!(scan("y.rs", "gl.size();").0.is_empty());
}
