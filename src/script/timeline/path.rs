//! Camera paths and easing: the pure maths a timeline plays (Catmull-Rom through a path's
//! keys, theta the short way around; how a tween or a path moves between its ends).

use super::TimelineError;

/// How a camera path or a tween moves between its ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Easing {
    Linear,
    EaseIn,
    EaseOut,
    EaseInOut,
}

impl Easing {
    pub const NAMES: &'static str = "linear, ease_in, ease_out, ease_in_out";

    pub fn parse(name: &str) -> Option<Easing> {
        Some(match name {
            "linear" => Easing::Linear,
            "ease_in" => Easing::EaseIn,
            "ease_out" => Easing::EaseOut,
            "ease_in_out" | "smooth" => Easing::EaseInOut,
            _ => return None,
        })
    }

    /// Maps progress `u` in [0, 1] to eased progress in [0, 1].
    pub fn apply(self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match self {
            Easing::Linear => u,
            Easing::EaseIn => u * u * u,
            Easing::EaseOut => 1.0 - (1.0 - u).powi(3),
            Easing::EaseInOut => u * u * (3.0 - 2.0 * u),
        }
    }
}

/// One key of a camera path: angles in degrees, as the scene's camera holds them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    pub t: f64,
    pub theta: f64,
    pub phi: f64,
    pub dist: f64,
}

/// A camera path: Catmull-Rom through its keys (theta the short way around each step).
#[derive(Clone, Debug, PartialEq)]
pub struct CameraPath {
    /// Sorted by time, at least two, with theta unwrapped so that each step is the short way.
    keys: Vec<Keyframe>,
    pub easing: Easing,
}

impl CameraPath {
    /// Keys must have strictly increasing times; theta is unwrapped here.
    pub fn new(mut keys: Vec<Keyframe>, easing: Easing) -> Result<CameraPath, TimelineError> {
        if keys.len() < 2 {
            return Err(TimelineError::TooFewKeys);
        }
        for w in keys.windows(2) {
            if w[1].t <= w[0].t {
                return Err(TimelineError::KeyOrder(w[0].t, w[1].t));
            }
        }
        for i in 1..keys.len() {
            let step = (keys[i].theta - keys[i - 1].theta + 180.0).rem_euclid(360.0) - 180.0;
            keys[i].theta = keys[i - 1].theta + step;
        }
        Ok(CameraPath { keys, easing })
    }

    pub fn start(&self) -> f64 {
        self.keys[0].t
    }

    pub fn end(&self) -> f64 {
        self.keys[self.keys.len() - 1].t
    }

    /// (theta, phi, dist) at time `t`, or None outside the path's span.
    pub fn at(&self, t: f64) -> Option<(f64, f64, f64)> {
        let (t0, t1) = (self.start(), self.end());
        if t < t0 || t > t1 {
            return None;
        }
        // Easing reparametrises the whole path's time.
        let t = t0 + (t1 - t0) * self.easing.apply((t - t0) / (t1 - t0));
        let n = self.keys.len();
        let i = self
            .keys
            .windows(2)
            .position(|w| t <= w[1].t)
            .unwrap_or(n - 2);
        let k = |j: isize| self.keys[j.clamp(0, n as isize - 1) as usize];
        let (p0, p1, p2, p3) = (
            k(i as isize - 1),
            k(i as isize),
            k(i as isize + 1),
            k(i as isize + 2),
        );
        let u = (t - p1.t) / (p2.t - p1.t);
        let c = |a: f64, b: f64, c: f64, d: f64| catmull_rom(a, b, c, d, u);
        let theta = c(p0.theta, p1.theta, p2.theta, p3.theta);
        let theta = (theta + 180.0).rem_euclid(360.0) - 180.0;
        Some((
            theta,
            c(p0.phi, p1.phi, p2.phi, p3.phi),
            c(p0.dist, p1.dist, p2.dist, p3.dist),
        ))
    }
}

/// Uniform Catmull-Rom between `b` and `c` (the ends repeat at the path's ends).
fn catmull_rom(a: f64, b: f64, c: f64, d: f64, u: f64) -> f64 {
    let (u2, u3) = (u * u, u * u * u);
    0.5 * (2.0 * b
        + (c - a) * u
        + (2.0 * a - 5.0 * b + 4.0 * c - d) * u2
        + (3.0 * b - a - 3.0 * c + d) * u3)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(t: f64, theta: f64, phi: f64, dist: f64) -> Keyframe {
        Keyframe {
            t,
            theta,
            phi,
            dist,
        }
    }

    #[test]
    fn a_camera_path_passes_through_its_keys_and_is_smooth() {
        let p = CameraPath::new(
            vec![
                key(0.0, -90.0, 80.0, 10.0),
                key(1.0, 0.0, 60.0, 8.0),
                key(3.0, 90.0, 45.0, 12.0),
            ],
            Easing::Linear,
        )
        .unwrap();
        for (t, want) in [
            (0.0, (-90.0, 80.0, 10.0)),
            (1.0, (0.0, 60.0, 8.0)),
            (3.0, (90.0, 45.0, 12.0)),
        ] {
            let (a, b, c) = p.at(t).unwrap();
            assert!(
                (a - want.0).abs() < 1e-9 && (b - want.1).abs() < 1e-9 && (c - want.2).abs() < 1e-9,
                "{t}: {a} {b} {c}"
            );
        }
        assert_eq!(p.at(-0.1), None);
        assert_eq!(p.at(3.1), None);
        // Continuous across a key, and between the keys' values in the middle of a step.
        let (l, r) = (p.at(1.0 - 1e-6).unwrap().0, p.at(1.0 + 1e-6).unwrap().0);
        assert!((l - r).abs() < 1e-3, "{l} vs {r}");
        let mid = p.at(0.5).unwrap();
        assert!(
            mid.0 > -90.0 && mid.0 < 0.0 && mid.1 < 80.0 && mid.1 > 60.0,
            "{mid:?}"
        );
    }

    #[test]
    fn theta_goes_the_short_way_around() {
        let p = CameraPath::new(
            vec![key(0.0, 170.0, 80.0, 10.0), key(1.0, -170.0, 80.0, 10.0)],
            Easing::Linear,
        )
        .unwrap();
        let (theta, _, _) = p.at(0.5).unwrap();
        assert!(
            (theta.abs() - 180.0).abs() < 1e-6,
            "through 180, not 0: {theta}"
        );
        let (end, _, _) = p.at(1.0).unwrap();
        assert!((end + 170.0).abs() < 1e-9, "{end}");
    }

    #[test]
    fn easing_keeps_the_ends_and_shapes_the_middle() {
        for e in [
            Easing::Linear,
            Easing::EaseIn,
            Easing::EaseOut,
            Easing::EaseInOut,
        ] {
            assert_eq!((e.apply(0.0), e.apply(1.0)), (0.0, 1.0), "{e:?}");
        }
        assert!(Easing::EaseIn.apply(0.5) < 0.5 && Easing::EaseOut.apply(0.5) > 0.5);
        assert_eq!(Easing::EaseInOut.apply(0.5), 0.5);
        let p = CameraPath::new(
            vec![key(0.0, 0.0, 80.0, 10.0), key(2.0, 0.0, 80.0, 20.0)],
            Easing::EaseIn,
        )
        .unwrap();
        assert!(p.at(1.0).unwrap().2 < 15.0, "ease_in is slow at first");
        assert_eq!(Easing::parse("wobbly"), None);
    }

    #[test]
    fn bad_paths_are_refused() {
        assert!(CameraPath::new(vec![key(0.0, 0.0, 1.0, 1.0)], Easing::Linear).is_err());
        let e = CameraPath::new(
            vec![key(1.0, 0.0, 1.0, 1.0), key(1.0, 0.0, 1.0, 1.0)],
            Easing::Linear,
        )
        .unwrap_err();
        assert!(e.to_string().contains("increase"), "{e}");
    }
}
