//! Placing the labels of marked points (the spectral lines of a spectrum) so that
//! every label sits by its own marker and none collides with another label, another
//! marker, a leader line or a region kept free (a corner note).
//!
//! Labels are placed in priority order (the strongest line first). Each tries the
//! spot straight above its marker, then beside it (right, then left, then a few
//! steps further out), then the same one row higher, and so on: the first spot whose box stays inside the plot and
//! clear of everything placed so far wins. A label more than [`LEADER_MIN_PX`] from
//! its marker gets a leader line from the marker to the nearest point of its box,
//! and that line must not cross another label either. A label that finds no spot is
//! left out (its marker stays): the weaker line yields, and nothing overlaps.

/// Height of a label row, px (a small label with its subscripts).
pub(crate) const ROW_PX: i32 = 18;
/// Centre of a label straight above its marker, above the marker's centre, px.
pub(crate) const RISE_PX: i32 = 14;
/// Clearance kept between a label and anything else, px.
pub(crate) const GAP_PX: i32 = 4;
/// Radius of a marker, px.
pub(crate) const MARKER_PX: i32 = 3;
/// A label farther than this from its marker gets a leader line, px.
pub const LEADER_MIN_PX: i32 = 8;
/// Rows tried above a marker.
const MAX_ROWS: i32 = 12;
/// Step of the sideways shifts tried beyond "just beside the marker", px.
const SHIFT_STEP_PX: i32 = 8;

/// A box in pixels (y down).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
}

impl Rect {
    fn grown(self, by: i32) -> Rect {
        Rect {
            left: self.left - by,
            top: self.top - by,
            right: self.right + by,
            bottom: self.bottom + by,
        }
    }

    /// Overlap of the interiors (touching edges do not overlap).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.left < o.right && o.left < self.right && self.top < o.bottom && o.top < self.bottom
    }

    fn contains(&self, (x, y): (i32, i32)) -> bool {
        self.left < x && x < self.right && self.top < y && y < self.bottom
    }

    /// Does the segment from `a` to `b` pass through the interior? Sampled at every
    /// pixel of its length: exact enough for boxes at least a pixel wide.
    pub(crate) fn crossed_by(&self, (a, b): Segment) -> bool {
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let n = dx.abs().max(dy.abs()).ceil().max(1.0) as i32;
        (0..=n).any(|k| {
            let t = f64::from(k) / f64::from(n);
            let p = (
                (f64::from(a.0) + t * dx).round() as i32,
                (f64::from(a.1) + t * dy).round() as i32,
            );
            self.contains(p)
        })
    }
}

/// A straight line between two pixels.
pub(crate) type Segment = ((i32, i32), (i32, i32));

/// Where a label went: its centre, its box, and its leader line if it has one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    pub centre: (i32, i32),
    pub rect: Rect,
    pub leader: Option<Segment>,
}

/// A label's box of width `w` centred at `(x, y)`.
fn label_box(x: i32, y: i32, w: i32) -> Rect {
    Rect {
        left: x - w / 2,
        top: y - ROW_PX / 2,
        right: x - w / 2 + w,
        bottom: y + ROW_PX / 2,
    }
}

/// The leader from marker `m` to the nearest point of `r`'s bottom edge, if `r` is
/// farther than [`LEADER_MIN_PX`] from the marker's rim.
fn leader(m: (i32, i32), r: &Rect) -> Option<Segment> {
    let end = (m.0.clamp(r.left + 2, r.right - 2), r.bottom);
    let start = (m.0, m.1 - MARKER_PX);
    let (dx, dy) = (f64::from(end.0 - start.0), f64::from(end.1 - start.1));
    (dx.hypot(dy) > f64::from(LEADER_MIN_PX)).then_some((start, end))
}

/// The box a marker occupies.
fn marker_box(m: (i32, i32)) -> Rect {
    Rect {
        left: m.0 - MARKER_PX,
        top: m.1 - MARKER_PX,
        right: m.0 + MARKER_PX,
        bottom: m.1 + MARKER_PX,
    }
}

/// Place one label per marker, in the given (priority) order: `markers[i]` is the
/// marker's pixel, `widths[i]` its label's width. Labels stay inside `bounds` and
/// out of `avoid`. `None`: no free spot, the label is left out.
pub fn place(
    markers: &[(i32, i32)],
    widths: &[i32],
    bounds: Rect,
    avoid: &[Rect],
) -> Vec<Option<Spot>> {
    let mut placed: Vec<Spot> = Vec::new();
    let mut out = Vec::with_capacity(markers.len());
    for (i, (&m, &w)) in markers.iter().zip(widths).enumerate() {
        let free = |s: &Spot| {
            let r = s.rect;
            let grown = r.grown(GAP_PX);
            let inside = r.left >= bounds.left
                && r.right <= bounds.right
                && r.top >= bounds.top
                && r.bottom <= bounds.bottom;
            let others_markers = markers
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .all(|(_, &o)| !grown.overlaps(&marker_box(o)));
            let clear_of_placed = placed
                .iter()
                .all(|p| !grown.overlaps(&p.rect) && p.leader.is_none_or(|l| !grown.crossed_by(l)));
            let own_leader_clear = s.leader.is_none_or(|l| {
                placed.iter().all(|p| !p.rect.grown(1).crossed_by(l))
                    && avoid.iter().all(|a| !a.crossed_by(l))
            });
            inside
                && others_markers
                && clear_of_placed
                && own_leader_clear
                && avoid.iter().all(|a| !grown.overlaps(a))
        };
        // Beside the marker, then up to four steps further out (past a neighbour's
        // label that stands straight above its own marker).
        let beside = w / 2 + MARKER_PX + GAP_PX;
        let shifts = std::iter::once(0).chain(
            (0..=4).flat_map(|k| [beside + k * SHIFT_STEP_PX, -(beside + k * SHIFT_STEP_PX)]),
        );
        let shifts: Vec<i32> = shifts.collect();
        let spot = (0..MAX_ROWS)
            .flat_map(|row| shifts.iter().map(move |&dx| (row, dx)))
            .map(|(row, dx)| {
                let centre = (m.0 + dx, m.1 - RISE_PX - row * ROW_PX);
                let rect = label_box(centre.0, centre.1, w);
                Spot {
                    centre,
                    rect,
                    leader: leader(m, &rect),
                }
            })
            .find(free);
        if let Some(s) = spot {
            placed.push(s);
        }
        out.push(spot);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLOT: Rect = Rect {
        left: 0,
        top: 0,
        right: 400,
        bottom: 300,
    };

    /// The invariants every placement keeps: inside the plot, no two labels (with
    /// their gap) overlapping, no label on another marker or across a leader, no
    /// leader through another label, and each label by its marker or led to it.
    fn check(markers: &[(i32, i32)], widths: &[i32], spots: &[Option<Spot>], avoid: &[Rect]) {
        let placed: Vec<(usize, Spot)> = spots
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.map(|s| (i, s)))
            .collect();
        for &(i, s) in &placed {
            let r = s.rect;
            assert_eq!(r.right - r.left, widths[i]);
            assert!(r.left >= PLOT.left && r.right <= PLOT.right && r.top >= PLOT.top);
            assert!(
                avoid.iter().all(|a| !r.overlaps(a)),
                "label {i} in a kept-free box"
            );
            for (j, &m) in markers.iter().enumerate() {
                if j != i {
                    assert!(!r.overlaps(&marker_box(m)), "label {i} covers marker {j}");
                }
            }
            for &(j, o) in &placed {
                if j == i {
                    continue;
                }
                assert!(
                    !r.grown(GAP_PX).overlaps(&o.rect),
                    "labels {i} and {j} collide"
                );
                if let Some(l) = o.leader {
                    assert!(!r.crossed_by(l), "label {i} lies across leader {j}");
                }
            }
            match s.leader {
                Some((a, b)) => {
                    assert_eq!(a, (markers[i].0, markers[i].1 - MARKER_PX));
                    assert_eq!(b.1, r.bottom, "leader {i} ends on its label");
                }
                None => {
                    // by its marker: the box within LEADER_MIN_PX of the marker's rim
                    let near = (markers[i].0.clamp(r.left, r.right), r.bottom);
                    let d = f64::from(near.0 - markers[i].0)
                        .hypot(f64::from(near.1 - (markers[i].1 - MARKER_PX)));
                    assert!(d <= f64::from(LEADER_MIN_PX) + 2.0, "label {i} floats: {d}");
                }
            }
        }
    }

    #[test]
    fn a_lone_label_sits_straight_above_its_marker() {
        let s = place(&[(200, 200)], &[40], PLOT, &[]);
        let s = s[0].unwrap();
        assert_eq!(s.centre, (200, 200 - RISE_PX));
        assert!(s.leader.is_none());
    }

    #[test]
    fn close_markers_get_separate_labels_by_their_markers() {
        // The case of fig05(h): 3f_vc − f_r (stronger) and 3f_vc 23 px apart at
        // nearly the same height. Before, the weaker label was lifted one row and
        // sat beside the other one, its faint leader unseen.
        let markers = [(150, 250), (173, 252)];
        let widths = [56, 30];
        let s = place(&markers, &widths, PLOT, &[]);
        assert!(s.iter().all(Option::is_some));
        check(&markers, &widths, &s, &[]);
        assert_eq!(
            s[0].unwrap().centre,
            (150, 250 - RISE_PX),
            "the stronger stays put"
        );
    }

    #[test]
    fn a_label_at_the_edge_moves_inside() {
        let markers = [(395, 200)];
        let s = place(&markers, &[50], PLOT, &[]);
        let r = s[0].unwrap().rect;
        assert!(r.right <= PLOT.right, "{r:?}");
        check(&markers, &[50], &s, &[]);
    }

    #[test]
    fn kept_free_boxes_are_avoided_and_a_label_without_room_is_left_out() {
        // The note leaves one row above the markers: three 60 px labels fit in it
        // within reach of their markers, a fourth cannot.
        let note = Rect {
            left: 0,
            top: 0,
            right: 400,
            bottom: 215,
        };
        let markers = [(200, 250), (215, 253), (185, 252), (230, 254)];
        let widths = [60; 4];
        let s = place(&markers, &widths, PLOT, &[note]);
        check(&markers, &widths, &s, &[note]);
        assert!(s[0].is_some());
        assert!(
            s.iter().any(Option::is_none),
            "four wide labels cannot all fit"
        );
    }

    #[test]
    fn crowded_random_markers_keep_every_invariant() {
        // Fixed-seed LCG: 40 layouts of 3-12 markers with labels 20-70 px wide.
        let mut seed = 12345u64;
        let mut next = |n: i32| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % n as u64) as i32
        };
        for _ in 0..40 {
            let k = 3 + next(10) as usize;
            let markers: Vec<(i32, i32)> = (0..k).map(|_| (next(400), 120 + next(180))).collect();
            let widths: Vec<i32> = (0..k).map(|_| 20 + next(50)).collect();
            let avoid = [Rect {
                left: 0,
                top: 0,
                right: 80,
                bottom: 20,
            }];
            let s = place(&markers, &widths, PLOT, &avoid);
            check(&markers, &widths, &s, &avoid);
            assert!(s[0].is_some(), "the strongest is always placed");
        }
    }
}
