//! Every relative link of README.md, ARCHITECTURE.md and docs/*.md leads somewhere: the file
//! exists (relative to the page), and a `#anchor` names a heading of its page as GitHub
//! makes its ids (lower case, punctuation dropped, spaces to hyphens, `-1`, `-2`… for
//! repeats). Links to the web are left alone: nothing here can reach them.

use pulldown_cmark::{Event, HeadingLevel, Parser, Tag, TagEnd};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// GitHub's id for a heading's text.
fn slug(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The links of a page (with their line) and the ids of its headings.
struct Page {
    links: Vec<(usize, String)>,
    ids: Vec<String>,
}

fn page(path: &Path) -> Page {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let line_of = |offset: usize| text[..offset].matches('\n').count() + 1;
    let mut links = Vec::new();
    let mut ids = Vec::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut heading: Option<String> = None;
    for (event, range) in Parser::new(&text).into_offset_iter() {
        match event {
            Event::Start(Tag::Link { dest_url, .. })
            | Event::Start(Tag::Image { dest_url, .. }) => {
                links.push((line_of(range.start), dest_url.to_string()))
            }
            Event::Start(Tag::Heading { level, .. }) if level <= HeadingLevel::H6 => {
                heading = Some(String::new())
            }
            Event::Text(t) | Event::Code(t) => {
                if let Some(h) = &mut heading {
                    h.push_str(&t);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                let base = slug(&heading.take().unwrap_or_default());
                let n = seen.entry(base.clone()).or_insert(0);
                ids.push(if *n == 0 {
                    base.clone()
                } else {
                    format!("{base}-{n}")
                });
                *n += 1;
            }
            _ => {}
        }
    }
    Page { links, ids }
}

fn pages(root: &Path) -> Vec<PathBuf> {
    let mut out = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

/// What is wrong with `link` on the page at `from`, if anything.
fn broken(from: &Path, link: &str, cache: &mut BTreeMap<PathBuf, Page>) -> Option<String> {
    if link.contains("://") || link.starts_with("mailto:") {
        return None;
    }
    let (file, anchor) = match link.split_once('#') {
        Some((f, a)) => (f, Some(a)),
        None => (link, None),
    };
    let target = if file.is_empty() {
        from.to_path_buf()
    } else {
        from.parent().unwrap().join(file)
    };
    if !target.exists() {
        return Some(format!("{}: no such file", target.display()));
    }
    let anchor = anchor?;
    if target.extension().is_none_or(|x| x != "md") {
        return Some(format!("#{anchor} on a file that is not Markdown"));
    }
    let key = target.canonicalize().unwrap();
    let ids = &cache.entry(key.clone()).or_insert_with(|| page(&key)).ids;
    (!ids.iter().any(|id| id == anchor)).then(|| {
        format!(
            "no heading with the id #{anchor} in {} (its ids: {})",
            target.display(),
            ids.join(" ")
        )
    })
}

#[test]
fn every_relative_link_and_anchor_leads_somewhere() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cache = BTreeMap::new();
    let mut bad = Vec::new();
    let mut checked = 0;
    for from in pages(root) {
        for (line, link) in page(&from).links {
            checked += 1;
            if let Some(why) = broken(&from, &link, &mut cache) {
                let shown = from
                    .strip_prefix(root)
                    .unwrap_or(&from)
                    .display()
                    .to_string();
                bad.push(format!("{shown}:{line}: ({link}): {why}"));
            }
        }
    }
    assert!(
        checked > 10,
        "only {checked} links found: is the parser reading the pages?"
    );
    assert!(
        bad.is_empty(),
        "{} broken links:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn ids_are_githubs() {
    assert_eq!(slug("The checklist (F2)"), "the-checklist-f2");
    assert_eq!(
        slug("Running the Windows build under Wine"),
        "running-the-windows-build-under-wine"
    );
    assert_eq!(
        slug("Scripts: surfaces in Rhai"),
        "scripts-surfaces-in-rhai"
    );
    assert_eq!(slug("E1 – E12"), "e1--e12");
}
