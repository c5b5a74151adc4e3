//! The least friction coefficient with which a hand's whole task plans: a bisection over
//! untraced plans ([`plan_rotation`]), and the lost-grasp error filled in with it.

use super::data::HandData;
use super::plan_rotation::{plan_rotation, HandSystems};
use super::settings::PlanSettings;
use super::Task;
use crate::hand::{HandError, HandModel};

/// The least friction coefficient with which the hand's task plans, to 4 significant digits
/// rounded up (re-planned with it, it plans; with 1 % less it does not), or `None` if it does
/// not plan with μ = 10. Found by bisection over whole untraced plans (about twenty) with
/// `settings`' safety factor, from `settings.mu` up: where the planner meets a lost grasp it
/// halves its step and tries other motions, so the answer is a property of the planner's
/// search, not of one motion. μ* is memoised in `data` (it does not depend on μ).
pub fn least_friction_for_task(
    model: &HandModel,
    sys: HandSystems<'_>,
    task: &Task,
    settings: &PlanSettings,
    data: &mut HandData,
) -> Result<Option<f64>, HandError> {
    let mut plans = |mu: f64| -> Result<bool, HandError> {
        let at = settings.clone().with_mu(mu).traced(false);
        match plan_rotation(model, sys, task, None, &at, data, &mut |_, _| {}) {
            Ok(_) => Ok(true),
            Err(HandError::Friction { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    };
    let (mut lo, mut hi) = (settings.mu, settings.mu);
    loop {
        hi = (hi * 1.25).max(hi + 0.01);
        if hi > 10.0 {
            return Ok(None);
        }
        if plans(hi)? {
            break;
        }
        lo = hi;
    }
    while hi - lo > 1e-5 * hi {
        let m = 0.5 * (lo + hi);
        if plans(m)? {
            hi = m;
        } else {
            lo = m;
        }
    }
    // 4 significant digits, rounded up, as the user will type it, and checked
    let decimals = (3 - hi.log10().floor() as i32).max(0) as usize;
    let unit = 10f64.powi(-(decimals as i32));
    let rounded: f64 = format!("{:.*}", decimals, (hi / unit).ceil() * unit)
        .parse()
        .unwrap_or(hi);
    Ok(Some(if plans(rounded)? { rounded } else { hi }))
}

/// `err` with the least μ with which `task` plans filled in where it is a lost grasp
/// ([`HandError::Friction`]; the search of [`least_friction_for_task`], called here explicitly
/// by the front doors that report it); any other error as it is.
pub fn with_least_friction(
    err: HandError,
    model: &HandModel,
    sys: HandSystems<'_>,
    task: &Task,
    settings: &PlanSettings,
    data: &mut HandData,
) -> HandError {
    match err {
        HandError::Friction {
            when,
            seen,
            mu,
            safety,
            least: None,
        } => match least_friction_for_task(model, sys, task, settings, data) {
            Ok(least) => HandError::Friction {
                when,
                seen,
                mu,
                safety,
                least,
            },
            Err(e) => e,
        },
        e => e,
    }
}
