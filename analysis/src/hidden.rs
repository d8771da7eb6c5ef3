//! Events a tracking step's ends cannot show: det ZᵀBZ changing sign twice inside one step
//! (its ends then have the same sign), or a margin dipping below its threshold and back.
//! Where the margins at a step's ends leave room for that under a bound on their slope,
//! the step is halved, its left half first, until they do not.

/// The bound assumed on how fast a margin (σ_min/σ_max of J, or min |κ| / σ_max(BZ)) can
/// change with θ, per radian: what the paper's arm and the 4R–6R test arms show along
/// their runs is 0.4–5 away from the singular regions, where the margins are small
/// anyway and the steps short.
pub(crate) const MARGIN_SLOPE: f64 = 4.0;

/// Most halvings of one step: 2⁻¹⁰ of it.
const MAX_DEPTH: u32 = 10;

/// One point inside a step: how far along (the step's length, from its start), what the
/// caller keeps of it, the distance the step has covered there in θ, and its room: the
/// margins' total excess over their thresholds, or `None` where an event holds there.
pub(crate) struct Probe<S> {
    pub along: f64,
    pub state: S,
    pub theta: f64,
    pub room: Option<f64>,
}

/// The first point found inside (0, `end.along`) where an event holds, by halving from
/// `start` and `end` (both without one) while their rooms sum to less than
/// [`MARGIN_SLOPE`] times the distance between them; `probe` gives the point at a length
/// along the step (`None` where it cannot be evaluated: that half is given up).
pub(crate) fn first_hidden<S: Clone>(
    start: Probe<S>,
    end: Probe<S>,
    mut probe: impl FnMut(f64) -> Option<Probe<S>>,
) -> Option<Probe<S>> {
    // depth first, left halves first: the first event found is the first along the step
    let mut stack = vec![(start, end, 0)];
    while let Some((a, b, depth)) = stack.pop() {
        let (ra, rb) = (a.room.unwrap_or(0.0), b.room.unwrap_or(0.0));
        if ra + rb >= MARGIN_SLOPE * (b.theta - a.theta).abs() || depth >= MAX_DEPTH {
            continue;
        }
        let Some(mid) = probe(0.5 * (a.along + b.along)) else {
            continue;
        };
        if mid.room.is_none() {
            return Some(mid);
        }
        let right = Probe {
            along: mid.along,
            state: mid.state.clone(),
            theta: mid.theta,
            room: mid.room,
        };
        stack.push((right, b, depth + 1));
        stack.push((a, mid, depth + 1));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quantity 4 (s − 0.41)(s − 0.43) over a step of length 1 covering 1 rad: two roots
    /// 0.02 apart, positive at both ends; the search finds a point between them.
    fn twice(s: f64) -> Probe<f64> {
        let v = 4.0 * (s - 0.41) * (s - 0.43);
        Probe {
            along: s,
            state: v,
            theta: s,
            room: (v > 0.0).then_some(v.abs()),
        }
    }

    #[test]
    fn two_sign_changes_inside_one_step_are_found() {
        let hit = first_hidden(twice(0.0), twice(1.0), |s| Some(twice(s))).unwrap();
        assert!((0.41..0.43).contains(&hit.along), "{}", hit.along);
        assert!(hit.state < 0.0);
    }

    #[test]
    fn margins_with_room_are_not_halved() {
        // the same ends, a margin that stays positive: no probe may report an event
        let mut probes = 0;
        let calm = |s: f64| Probe {
            along: s,
            state: 1.0,
            theta: 0.1 * s,
            room: Some(1.0),
        };
        let hit = first_hidden(calm(0.0), calm(1.0), |s| {
            probes += 1;
            Some(calm(s))
        });
        assert!(hit.is_none());
        // ends of room 1 + 1 over 0.1 rad: nothing to look at
        assert_eq!(probes, 0);
    }

    #[test]
    fn a_slope_beyond_the_bound_can_hide_a_pair() {
        // what the bound assumes: two roots 1e-6 apart, so narrow a dip that the depth
        // limit (2⁻¹⁰ of the step) passes over them
        let narrow = |s: f64| {
            let v = (s - 0.3) * (s - 0.300001);
            Probe {
                along: s,
                state: v,
                theta: 1e3 * s,
                room: (v > 0.0).then_some(v.abs()),
            }
        };
        assert!(first_hidden(narrow(0.0), narrow(1.0), |s| Some(narrow(s))).is_none());
    }
}
