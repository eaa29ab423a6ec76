//! `requirement(id, title, points)`: what a test script checks, for grading
//! (docs/scripting.md, "Grading"). A script may declare several; several scripts may check
//! one requirement, and its points are earned when all of them pass.

/// One declaration, with where it was made (1-based line, for errors).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Requirement {
    pub id: String,
    pub title: String,
    pub points: f64,
    pub line: usize,
}

/// A `requirement(id, title, points)` declaration with a value it may not have.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("requirement({id:?}, {title:?}, {points}): {problem}")]
pub struct RequirementError {
    pub id: String,
    pub title: String,
    pub points: f64,
    pub problem: Problem,
}

/// Which of a requirement's values is wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Problem {
    #[error("the id is a short name such as \"E3\" (letters, digits, _ . -)")]
    Id,
    #[error("the requirement needs a title")]
    Title,
    #[error("points are a number ≥ 0")]
    Points,
}

impl Requirement {
    /// Checks a declaration's values: an id of letters, digits, `_`, `.` or `-` that starts
    /// with a letter, a title, and whole or fractional points ≥ 0.
    pub fn new(
        id: &str,
        title: &str,
        points: f64,
        line: usize,
    ) -> Result<Requirement, RequirementError> {
        let refuse = |problem| {
            Err(RequirementError {
                id: id.to_string(),
                title: title.to_string(),
                points,
                problem,
            })
        };
        let good_id = id.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c));
        if !good_id {
            return refuse(Problem::Id);
        }
        if title.trim().is_empty() {
            return refuse(Problem::Title);
        }
        if !points.is_finite() || points < 0.0 {
            return refuse(Problem::Points);
        }
        Ok(Requirement {
            id: id.to_string(),
            title: title.trim().to_string(),
            points,
            line,
        })
    }

    /// Why `self` cannot stand beside `earlier` (declared at `where_`), if it cannot: one id
    /// has one title and one number of points in a run.
    pub fn conflict(&self, earlier: &Requirement, where_: &str) -> Option<String> {
        (self.id == earlier.id && (self.title != earlier.title || self.points != earlier.points))
            .then(|| {
                format!(
                    "requirement {}: declared as ({:?}, {}) here but as ({:?}, {}) at {where_}",
                    self.id, self.title, self.points, earlier.title, earlier.points
                )
            })
    }
}

/// Orders ids as people read them: E2 before E10.
pub fn id_order(a: &str, b: &str) -> std::cmp::Ordering {
    let split = |s: &str| {
        let digits = s.len() - s.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (head, tail) = s.split_at(s.len() - digits);
        (
            head.to_string(),
            tail.parse::<u64>().unwrap_or(0),
            s.to_string(),
        )
    };
    split(a).cmp(&split(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_are_checked() {
        assert!(Requirement::new("E3", "Displacement", 10.0, 1).is_ok());
        assert!(Requirement::new("bonus-1.a", "Extra", 0.0, 1).is_ok());
        for (id, title, points, what) in [
            ("", "t", 1.0, "id"),
            ("3E", "t", 1.0, "id"),
            ("E 3", "t", 1.0, "id"),
            ("E3", " ", 1.0, "title"),
            ("E3", "t", -1.0, "points"),
            ("E3", "t", f64::NAN, "points"),
        ] {
            let e = Requirement::new(id, title, points, 1)
                .unwrap_err()
                .to_string();
            assert!(e.contains(what), "{id:?} {title:?} {points}: {e}");
        }
    }

    #[test]
    fn one_id_has_one_title_and_one_points() {
        let a = Requirement::new("E3", "Displacement", 10.0, 1).unwrap();
        let same = Requirement::new("E3", "Displacement", 10.0, 7).unwrap();
        let other_points = Requirement::new("E3", "Displacement", 5.0, 2).unwrap();
        let other_title = Requirement::new("E3", "Heights", 10.0, 2).unwrap();
        let other_id = Requirement::new("E4", "Normals", 5.0, 2).unwrap();
        assert_eq!(same.conflict(&a, "a.rhai:1"), None);
        assert_eq!(other_id.conflict(&a, "a.rhai:1"), None);
        assert!(other_points
            .conflict(&a, "a.rhai:1")
            .unwrap()
            .contains("a.rhai:1"));
        assert!(other_title.conflict(&a, "a.rhai:1").is_some());
    }

    #[test]
    fn ids_sort_as_read() {
        let mut ids = vec!["E10", "E2", "E1", "B", "E12", "A3"];
        ids.sort_by(|a, b| id_order(a, b));
        assert_eq!(ids, ["A3", "B", "E1", "E2", "E10", "E12"]);
    }
}
