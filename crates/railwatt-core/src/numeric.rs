//! Root finding shared by the chain solver (catenary receptivity, braking the DC link can absorb,
//! inverse of a block) and the planner (timetable fits, feasible speeds).

/// Regula falsi, Illinois variant, for a root of `g` between `a` and `b`, where `ga = g(a)` and
/// `gb = g(b)` have opposite signs (either end may be the larger). When the same end is kept twice
/// in a row, the other end's value is halved (Illinois); when it is kept three times, the next
/// point is the midpoint, so that a bad curvature costs a few evaluations, not many. Stops when
/// `|g| <= tol`, when the bracket is no wider than `width`, or after `max_iter` evaluations, and
/// returns the last point evaluated; callers that want another (the closest, the best on one side)
/// keep it from the evaluations they see. An error from `g` ends the search.
#[allow(clippy::too_many_arguments)] // a search's bracket, values, tolerances and limits
pub fn illinois<E>(
    mut a: f64,
    mut ga: f64,
    mut b: f64,
    mut gb: f64,
    tol: f64,
    width: f64,
    max_iter: usize,
    mut g: impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    // > 0: `a` kept that many times in a row; < 0: `b`
    let mut kept = 0i32;
    let mut x = b;
    for _ in 0..max_iter {
        x = b - gb * (b - a) / (gb - ga);
        if !(x > a.min(b) && x < a.max(b)) || kept.abs() >= 3 {
            x = 0.5 * (a + b);
            kept = 0;
        }
        let gx = g(x)?;
        if gx.abs() <= tol {
            break;
        }
        if (gx > 0.0) == (ga > 0.0) {
            // `a` is replaced, `b` kept
            (a, ga) = (x, gx);
            if kept < 0 {
                gb *= 0.5;
            }
            kept = if kept < 0 { kept - 1 } else { -1 };
        } else {
            (b, gb) = (x, gx);
            if kept > 0 {
                ga *= 0.5;
            }
            kept = if kept > 0 { kept + 1 } else { 1 };
        }
        if (b - a).abs() <= width {
            break;
        }
    }
    Ok(x)
}

/// Bisection between `good`, where `ok` holds, and `bad`, where it does not (either may be the
/// larger): halves the interval until it is no wider than `width`, or `max_iter` times, and returns
/// the end where `ok` holds.
pub fn bisect(mut good: f64, mut bad: f64, width: f64, max_iter: usize, mut ok: impl FnMut(f64) -> bool) -> f64 {
    for _ in 0..max_iter {
        if (good - bad).abs() <= width {
            break;
        }
        let m = 0.5 * (good + bad);
        if ok(m) {
            good = m;
        } else {
            bad = m;
        }
    }
    good
}

#[cfg(test)]
mod tests {
    use super::{bisect, illinois};

    #[test]
    fn bisection_ends_on_the_side_that_holds() {
        // the largest x with x^2 <= 2, from either side
        let x = bisect(0.0, 2.0, 1e-12, 100, |x| x * x <= 2.0);
        assert!(x * x <= 2.0 && (x - 2f64.sqrt()).abs() < 1e-11);
        let y = bisect(2.0, 0.0, 1e-12, 100, |x| x * x >= 2.0);
        assert!(y * y >= 2.0 && (y - 2f64.sqrt()).abs() < 1e-11);
        // the iteration limit: 4 halvings of [0, 1]
        assert_eq!(bisect(0.0, 1.0, 0.0, 4, |_| true), 0.9375);
    }

    #[test]
    fn finds_roots_of_curved_functions() {
        // a convex and a concave function, each end kept often by plain regula falsi
        for (f, root) in [(&(|x: f64| x.powi(5) - 0.5) as &dyn Fn(f64) -> f64, 0.5f64.powf(0.2)), (&|x: f64| 1.0 - (3.0 * x).exp() / 10.0, (10f64).ln() / 3.0)]
        {
            let mut n = 0;
            let x = illinois::<()>(0.0, f(0.0), 1.0, f(1.0), 1e-12, 0.0, 100, |x| {
                n += 1;
                Ok(f(x))
            })
            .unwrap();
            assert!((x - root).abs() < 1e-9, "{x} for {root}");
            assert!(n < 20, "{n} evaluations");
        }
    }

    #[test]
    fn stops_at_the_bracket_width_and_passes_errors() {
        let x = illinois::<()>(-1.0, -1.0, 1.0, 1.0, 0.0, 0.5, 100, |x| Ok(if x < 0.2 { -1.0 } else { 1.0 })).unwrap();
        assert!((-1.0..=1.0).contains(&x));
        let e = illinois(0.0, 1.0, 1.0, -1.0, 1e-9, 0.0, 10, |_| Err("stop"));
        assert_eq!(e, Err("stop"));
    }
}
