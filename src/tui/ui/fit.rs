//! Fitting text into a line without cutting it: a line is made of pieces (a range
//! `u -1.65…1.65 µm`, a status item), and a piece is shown whole or not at all, so
//! that no number is ever cut mid-way. Pieces that do not fit on a panel's border
//! go inside the panel ([`overlay`]); the status line drops its least important
//! pieces first ([`by_priority`]).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

/// Columns of `s` on screen.
pub fn width(s: &str) -> usize {
    Span::raw(s).width()
}

/// The pieces that fit in `room` columns in order, each followed by a space, and
/// the ones that did not.
pub fn greedy(pieces: Vec<Span<'static>>, room: usize) -> (Vec<Span<'static>>, Vec<Span<'static>>) {
    let (mut fitted, mut rest, mut used) = (vec![], vec![], 0);
    for p in pieces {
        let w = p.width() + 1;
        if used + w <= room {
            used += w;
            fitted.push(p);
            fitted.push(Span::raw(" "));
        } else {
            rest.push(p);
        }
    }
    (fitted, rest)
}

/// A border line of `pieces` for a panel `outer_width` wide (corners and one space
/// each side kept), and what did not fit.
pub fn border(pieces: Vec<Span<'static>>, outer_width: u16) -> (Line<'static>, Vec<Span<'static>>) {
    let room = usize::from(outer_width).saturating_sub(3);
    let (mut fitted, rest) = greedy(pieces, room);
    if !fitted.is_empty() {
        fitted.insert(0, Span::raw(" "));
    }
    (Line::from(fitted), rest)
}

/// Draw `pieces` on the last rows of `inner` (over the plot), as many whole pieces
/// as fit, one row after another from the bottom up; returns the rows taken.
pub fn overlay(buf: &mut Buffer, inner: Rect, pieces: Vec<Span<'static>>) -> u16 {
    let mut rest = pieces;
    let mut y = inner.bottom();
    while !rest.is_empty() && y > inner.y {
        y -= 1;
        let (fitted, left) = greedy(rest, usize::from(inner.width));
        if fitted.is_empty() {
            break; // a piece wider than the panel: left out rather than cut
        }
        let line = Line::from(fitted);
        for x in inner.x..inner.right() {
            buf[(x, y)].reset();
        }
        buf.set_line(inner.x, y, &line, inner.width);
        rest = left;
    }
    inner.bottom() - y
}

/// The pieces (`(priority, span)`, lower is more important) that fit in `room`
/// columns, the least important dropped first, shown in their original order
/// separated by `sep`.
pub fn by_priority(
    pieces: Vec<(u8, Span<'static>)>,
    sep: Span<'static>,
    room: usize,
) -> Line<'static> {
    let mut keep = vec![true; pieces.len()];
    let total = |keep: &[bool]| -> usize {
        let shown: Vec<usize> = pieces
            .iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|((_, s), _)| s.width())
            .collect();
        shown.iter().sum::<usize>() + sep.width() * shown.len().saturating_sub(1)
    };
    let mut order: Vec<usize> = (0..pieces.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(pieces[i].0));
    for i in order {
        if total(&keep) <= room {
            break;
        }
        keep[i] = false;
    }
    let mut spans = vec![];
    for ((_, s), k) in pieces.into_iter().zip(keep) {
        if k {
            if !spans.is_empty() {
                spans.push(sep.clone());
            }
            spans.push(s);
        }
    }
    Line::from(spans)
}

/// The first of `candidates` (longest first) that fits on the top border of a
/// panel `outer_width` wide; the last one if none does.
pub fn title(candidates: &[String], outer_width: u16) -> String {
    let room = usize::from(outer_width).saturating_sub(2);
    candidates
        .iter()
        .find(|t| width(t) <= room)
        .or(candidates.last())
        .cloned()
        .unwrap_or_default()
}

/// `lo…hi` with as many decimals as the span needs (two significant digits of
/// it), so that the two ends differ and stay short.
pub fn range(lo: f64, hi: f64) -> String {
    let span = (hi - lo).abs();
    let decimals = if span > 0.0 && span.is_finite() {
        (1.0 - span.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    format!("{lo:.decimals$}…{hi:.decimals$}")
}

/// `s` cut from the left to `room` columns, with `…` in front (for a path whose end,
/// the file name, is what matters).
pub fn elide_left(s: &str, room: usize) -> String {
    if width(s) <= room {
        return s.to_string();
    }
    if room == 0 {
        return String::new();
    }
    let chars: Vec<char> = s.chars().collect();
    let keep = room - 1;
    let tail: String = chars[chars.len().saturating_sub(keep)..].iter().collect();
    format!("…{tail}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_fit_whole_or_not_at_all() {
        let pieces = vec![Span::raw("aaaa"), Span::raw("bbbbbb"), Span::raw("cc")];
        let (fitted, rest) = greedy(pieces, 8);
        let text: String = fitted.iter().map(|s| s.content.as_ref()).collect();
        assert_eq!(text, "aaaa cc ");
        assert_eq!(rest.len(), 1);
        assert_eq!(rest[0].content, "bbbbbb");
    }

    #[test]
    fn the_least_important_piece_goes_first() {
        let pieces = vec![
            (0, Span::raw("regime")),
            (3, Span::raw("stats")),
            (1, Span::raw("key")),
        ];
        let line = by_priority(pieces, Span::raw("|"), 10);
        assert_eq!(line.to_string(), "regime|key");
    }

    #[test]
    fn ranges_have_the_decimals_their_span_needs() {
        assert_eq!(range(-5.61, -5.39), "-5.61…-5.39");
        assert_eq!(range(0.996, 1.084), "0.996…1.084");
        assert_eq!(range(0.0, 6000.0), "0…6000");
        assert_eq!(elide_left("/a/b/params.toml", 12), "…params.toml");
        assert_eq!(elide_left("p.toml", 12), "p.toml");
    }
}
