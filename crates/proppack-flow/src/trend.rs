//! How many steps a run still needs: the trend of its residual.
//!
//! Once the flow has set up, the residual (the relative change of the mean
//! flow over a check interval) decays about exponentially with the steps,
//! as the slowest mode of the flow relaxes. A least-squares line through
//! `ln(residual)` against the step, over the last few checks, gives the
//! decay rate, and with it the step at which the residual reaches the
//! tolerance (plus the checks it must then stay there). Progress bars take
//! their time estimate from it rather than from the step cap.

use std::collections::VecDeque;

use proppack_core::Real;

/// Checks in the fit: about the last 400 steps at one check every 50.
const WINDOW: usize = 8;

/// The residuals of the latest checks.
#[derive(Debug, Default)]
pub(crate) struct Trend {
    points: VecDeque<(Real, Real)>,
}

impl Trend {
    /// Adds the residual of the check at `step`.
    pub(crate) fn push(&mut self, step: usize, residual: Real) {
        if !(residual > 0.0 && residual.is_finite()) {
            return;
        }
        if self.points.len() == WINDOW {
            self.points.pop_front();
        }
        self.points.push_back((step as Real, residual.ln()));
    }

    /// The step at which the residual is expected below `tolerance` for
    /// `calm_steps` more steps, or `None` while there is no decay to go by
    /// (too few checks, or a residual that does not fall).
    pub(crate) fn expected_steps(&self, tolerance: Real, calm_steps: usize) -> Option<usize> {
        let n = self.points.len();
        if n < 3 {
            return None;
        }
        let count = n as Real;
        let (sx, sy) = self.points.iter().fold((0.0, 0.0), |(sx, sy), &(x, y)| (sx + x, sy + y));
        let (mx, my) = (sx / count, sy / count);
        let (sxx, sxy) = self
            .points
            .iter()
            .fold((0.0, 0.0), |(sxx, sxy), &(x, y)| (sxx + (x - mx) * (x - mx), sxy + (x - mx) * (y - my)));
        let slope = sxy / sxx;
        if !(slope < 0.0 && slope.is_finite()) {
            return None;
        }
        let &(last_step, _) = self.points.back()?;
        // The fitted line's value at the last check, not the noisy last point.
        let fitted = my + slope * (last_step - mx);
        let remaining = ((tolerance.ln() - fitted) / slope).max(0.0);
        let expected = last_step + remaining + calm_steps as Real;
        (expected.is_finite() && expected < usize::MAX as Real).then(|| expected.ceil() as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exponential_decay_gives_the_step_it_reaches_the_tolerance() {
        // residual = 1e-2 exp(-step / 100): 1e-5 at step 100 ln(1000) = 690.8.
        let mut trend = Trend::default();
        for check in 1..=6 {
            let step = 50 * check;
            trend.push(step, 1e-2 * (-(step as Real) / 100.0).exp());
        }
        assert_eq!(trend.expected_steps(1e-5, 0), Some(691));
        assert_eq!(trend.expected_steps(1e-5, 150), Some(841));
        // Already below: the checks it must still stay there.
        assert_eq!(trend.expected_steps(1.0, 100), Some(400));
    }

    #[test]
    fn no_estimate_without_a_decay() {
        let mut trend = Trend::default();
        assert_eq!(trend.expected_steps(1e-5, 0), None);
        for step in [50, 100, 150, 200] {
            trend.push(step, 1e-3);
        }
        assert_eq!(trend.expected_steps(1e-5, 0), None, "a flat residual says nothing");
        let mut rising = Trend::default();
        for step in [50, 100, 150] {
            rising.push(step, step as Real * 1e-6);
        }
        assert_eq!(rising.expected_steps(1e-5, 0), None);
        // Zero and undefined residuals are left out.
        rising.push(200, 0.0);
        rising.push(250, Real::NAN);
        assert_eq!(rising.points.len(), 3);
    }

    #[test]
    fn the_fit_follows_the_latest_checks() {
        // A slow decay, then a fast one (ln r = -step / 50): the window holds
        // only the fast one's checks, which reach 1e-12 at step 50 ln(1e12) = 1381.6.
        let mut trend = Trend::default();
        for check in 1..=20 {
            let step = 50 * check;
            let rate = if check <= 10 { 1000.0 } else { 50.0 };
            trend.push(step, (-(step as Real) / rate).exp());
        }
        assert_eq!(trend.expected_steps(1e-12, 0), Some(1382));
    }
}
