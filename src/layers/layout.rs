//! Packing the pieces onto sheets: one material per sheet, as many sheets as it takes.

use super::label_fit::fit_label;
use super::nesting::nest;
use super::polygon::{P2, bounds, is_simple, offset_polygon, rotate};
use super::{FabricationError, Face, Label, Material, Piece};
use crate::design::FabricationSpec;
use nalgebra::Vector2;

/// The scale-check rectangle every sheet carries (mm), as boxes.py draws it.
pub const REFERENCE_SIZE: [f64; 2] = [100.0, 10.0];
/// Turns, evenly spaced, each piece is tried at when nested, from its tightest box and from the
/// way it was drawn: a net's strips run at any angle, and fit into each other only turned alike.
/// Measured on the uniform template's square sheets (docs/sheet-nets.md), quarter turns alone
/// saved 2 of 26 base sheets at 12 x 12; 24 turns save 11 in about a second.
const NESTING_TURNS: usize = 24;
/// Height of the reference rectangle's label (mm).
const REFERENCE_LABEL_HEIGHT: f64 = 3.0;

/// One sheet to put in the laser.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    /// Its material.
    pub material: Material,
    /// 1-based number among the sheets of that material.
    pub number: usize,
    /// Width and height (mm).
    pub size: [f64; 2],
    /// The pieces, placed, with kerf compensation applied to their cuts.
    pub pieces: Vec<Piece>,
    /// The 100 mm × 10 mm reference rectangle, an outer cut.
    pub reference: Vec<P2>,
    /// Its label, with the kerf.
    pub reference_label: Label,
}

/// A piece turned to its smallest bounding box and moved to the origin, its labels not yet
/// fitted: a piece may be turned again before it is placed ([`fit_labels`]).
#[derive(Clone)]
struct Placed {
    piece: Piece,
    size: [f64; 2],
}

fn transform(piece: &Piece, f: impl Fn(&P2) -> P2) -> Piece {
    let mut out = piece.clone();
    out.outline = piece.outline.iter().map(&f).collect();
    out.engraved = piece.engraved.iter().map(|poly| poly.iter().map(&f).collect()).collect();
    for hole in &mut out.holes {
        hole.center = f(&hole.center);
    }
    for label in &mut out.labels {
        label.at = f(&label.at);
        if let Some(region) = &mut label.within {
            *region = region.iter().map(&f).collect();
        }
    }
    out
}

/// Applies the kerf: outlines grow and holes shrink by half of it.
fn compensate_kerf(piece: &Piece, kerf: f64) -> Piece {
    let mut out = piece.clone();
    out.outline = offset_polygon(&piece.outline, 0.5 * kerf);
    for hole in &mut out.holes {
        hole.radius -= 0.5 * kerf;
    }
    out
}

/// The turn (rad) that lays one of `piece`'s outline edges along x with the smallest bounding
/// box of all such turns.
fn tightest_turn(piece: &Piece) -> f64 {
    let n = piece.outline.len();
    let area_at = |angle: f64| {
        let (lo, hi) = bounds(rotate(&piece.outline, angle));
        (hi.x - lo.x) * (hi.y - lo.y)
    };
    (0..n)
        .map(|i| {
            let edge = piece.outline[(i + 1) % n] - piece.outline[i];
            -edge.y.atan2(edge.x)
        })
        .min_by(|a, b| area_at(*a).total_cmp(&area_at(*b)))
        .unwrap_or(0.0)
}

fn settle(piece: &Piece, angle: f64) -> Placed {
    let rotation = nalgebra::Rotation2::new(angle);
    let turned = transform(piece, |p| rotation * p);
    let (lo, hi) = bounds(turned.outline.iter().copied());
    let moved = transform(&turned, |p| p - lo.coords);
    Placed { piece: moved, size: [hi.x - lo.x, hi.y - lo.y] }
}

/// `placed` with its labels fitted to the piece as it lies on the sheet, where they stay
/// horizontal, in the order the piece lists them, each clear of those fitted before it.
/// Fitted only once the piece is turned for good: a label broken into stacked lines and then
/// turned a quarter would put its lines side by side, over each other.
fn fit_labels(mut placed: Placed) -> Placed {
    let piece = &mut placed.piece;
    let mut fitted: Vec<Label> = Vec::with_capacity(piece.labels.len());
    for label in &piece.labels {
        let lines = fit_label(label, label.within.as_deref().unwrap_or(&piece.outline), &fitted);
        fitted.extend(lines);
    }
    piece.labels = fitted;
    placed
}

/// Height kept along a sheet's bottom edge for the reference rectangle, its label and gaps (mm).
fn reserved_height(fab: &FabricationSpec) -> f64 {
    REFERENCE_SIZE[1] + REFERENCE_LABEL_HEIGHT + 2.0 * fab.spacing
}

/// The part of a sheet that takes pieces (mm): less the spacing at its edges and the reference
/// rectangle's strip.
pub(super) fn usable(fab: &FabricationSpec) -> [f64; 2] {
    let [width, height] = fab.sheet;
    [width - 2.0 * fab.spacing, height - reserved_height(fab) - fab.spacing]
}

/// Packs `pieces` onto sheets of `fab.sheet`, by material: in shelves from the top edge down to
/// the reference rectangle along the bottom ([`shelves`]), or, for base pieces where it saves
/// sheets, nested by their outlines ([`nested`]).
pub fn layout(pieces: &[Piece], fab: &FabricationSpec) -> Result<Vec<Sheet>, FabricationError> {
    let [width, height] = fab.sheet;
    let gap = fab.spacing;
    let reserved = reserved_height(fab);
    if width < REFERENCE_SIZE[0] + 2.0 * gap || height < reserved + gap {
        return Err(FabricationError {
            field: "fabrication.sheet".into(),
            value: format!("[{width}, {height}] mm"),
            reason: format!(
                "is too small for the {} x {} mm reference rectangle every sheet carries; use a sheet of at least {:.0} x {:.0} mm",
                REFERENCE_SIZE[0],
                REFERENCE_SIZE[1],
                REFERENCE_SIZE[0] + 2.0 * gap,
                reserved + gap
            ),
        });
    }
    let mut sheets = Vec::new();
    for material in Material::ALL {
        let laid = arranged(pieces, material, fab, usize::MAX)?.expect("no bound on the sheets");
        for (k, pieces) in laid.into_iter().enumerate() {
            sheets.push(Sheet { pieces, ..empty_sheet(material, k + 1, fab) });
        }
    }
    for sheet in &sheets {
        check_drawable(sheet)?;
    }
    Ok(sheets)
}

/// How many laser sheets [`layout`] takes for pieces of `material` with these outlines, or `None`
/// where that is more than `at_most`: the count a sheet's nets are chosen by, found without
/// finishing a nesting that has already opened more sheets. Only a piece's outline decides
/// where it goes.
pub(super) fn sheet_count(
    outlines: Vec<Vec<P2>>,
    material: Material,
    fab: &FabricationSpec,
    at_most: usize,
) -> Result<Option<usize>, FabricationError> {
    let bare = |(k, outline): (usize, Vec<P2>)| Piece {
        name: format!("piece {}", k + 1),
        material,
        panels: Vec::new(),
        face: Face::Inner,
        outline,
        holes: Vec::new(),
        engraved: Vec::new(),
        labels: Vec::new(),
    };
    let pieces: Vec<Piece> = outlines.into_iter().enumerate().map(bare).collect();
    Ok(arranged(&pieces, material, fab, at_most)?.map(|sheets| sheets.len()))
}

/// The pieces of `material` among `pieces`, kerf compensated, placed on sheets: in shelves from
/// the top edge down to the reference rectangle along the bottom ([`shelves`]), or, for base
/// pieces where it saves sheets, nested by their outlines ([`nested`]); `None` where that takes
/// more than `at_most` sheets.
fn arranged(
    pieces: &[Piece],
    material: Material,
    fab: &FabricationSpec,
    at_most: usize,
) -> Result<Option<Vec<Vec<Piece>>>, FabricationError> {
    let usable = usable(fab);
    let compensated: Vec<Piece> =
        pieces.iter().filter(|p| p.material == material).map(|p| compensate_kerf(p, fab.kerf)).collect();
    let placed = compensated
        .iter()
        .map(|piece| shelf_turn(piece, usable, fab).map(fit_labels))
        .collect::<Result<Vec<_>, _>>()?;
    let shelved = shelves(placed, fab);
    let shelves_fit = shelved.len() <= at_most;
    // A sheet's base pieces are nets whose boxes are mostly empty: nested by their outlines they
    // take fewer laser sheets. The shelves stay where nesting saves none. The other layers are
    // cut to the panels: nested too, the 12 x 12 sheet's adhesive, covers and decorative paper
    // took as many sheets as on their shelves, and the build two minutes.
    let nested = match material {
        Material::Base if shelved.len() > 1 => nested(&compensated, usable, fab, at_most.min(shelved.len() - 1)),
        _ => None,
    };
    Ok(nested.or(shelves_fit.then_some(shelved)))
}

/// `piece` turned for the shelves: to its tightest box, and a quarter turn more when that lies
/// flatter; as it was drawn, or a quarter turn from that, when only that fits.
fn shelf_turn(piece: &Piece, usable: [f64; 2], fab: &FabricationSpec) -> Result<Placed, FabricationError> {
    let fits = |way: &Placed| way.size[0] <= usable[0] && way.size[1] <= usable[1];
    let mut fit = settle(piece, tightest_turn(piece));
    // Prefer the orientation that lies flat (wider than tall) when it fits.
    if fit.size[1] > fit.size[0] || fit.size[0] > usable[0] {
        let turned = settle(&fit.piece, std::f64::consts::FRAC_PI_2);
        if fits(&turned) {
            fit = turned;
        }
    }
    // A piece too long for its tightest box may still fit as it was drawn: a sheet's base pieces
    // are drawn upright to fit.
    for angle in [0.0, std::f64::consts::FRAC_PI_2] {
        if !fits(&fit) {
            fit = settle(piece, angle);
        }
    }
    if !fits(&fit) {
        let [width, height] = fab.sheet;
        return Err(FabricationError {
            field: "fabrication.sheet".into(),
            value: format!("[{width}, {height}] mm"),
            reason: format!(
                "cannot hold piece '{}' ({:.1} x {:.1} mm) with {} mm spacing and the reference rectangle; use a larger sheet",
                piece.name, fit.size[0], fit.size[1], fab.spacing
            ),
        });
    }
    Ok(fit)
}

/// The pieces, each turned as it is to lie, in shelves hanging from each sheet's top edge (y up),
/// tallest first, a new shelf where a piece would pass the right edge and a new sheet where it
/// would reach the reference rectangle's strip.
fn shelves(mut placed: Vec<Placed>, fab: &FabricationSpec) -> Vec<Vec<Piece>> {
    let [width, height] = fab.sheet;
    let (gap, reserved) = (fab.spacing, reserved_height(fab));
    placed.sort_by(|a, b| b.size[1].total_cmp(&a.size[1]).then(b.size[0].total_cmp(&a.size[0])));
    let mut sheets: Vec<Vec<Piece>> = Vec::new();
    // `top` is the current shelf's upper edge.
    let (mut x, mut top, mut shelf) = (gap, height - gap, 0.0);
    for item in placed {
        if !sheets.is_empty() && x + item.size[0] > width - gap {
            (x, top, shelf) = (gap, top - shelf - gap, 0.0);
        }
        if sheets.is_empty() || top - item.size[1] < reserved {
            sheets.push(Vec::new());
            (x, top, shelf) = (gap, height - gap, 0.0);
        }
        let offset = Vector2::new(x, top - item.size[1]);
        sheets.last_mut().expect("a sheet is open").push(transform(&item.piece, |p| p + offset));
        x += item.size[0] + gap;
        shelf = f64::max(shelf, item.size[1]);
    }
    sheets
}

/// The pieces nested by their outlines ([`nest`]) onto at most `at_most` sheets, each tried at
/// [`NESTING_TURNS`] turns from its tightest box and as many from the way it was drawn; `None` if
/// one fits no way or they take more sheets.
fn nested(pieces: &[Piece], usable: [f64; 2], fab: &FabricationSpec, at_most: usize) -> Option<Vec<Vec<Piece>>> {
    use std::f64::consts::TAU;
    let ways: Vec<Vec<Placed>> = pieces
        .iter()
        .map(|piece| {
            [tightest_turn(piece), 0.0]
                .into_iter()
                .flat_map(|start| (0..NESTING_TURNS).map(move |k| start + k as f64 * TAU / NESTING_TURNS as f64))
                .map(|angle| settle(piece, angle))
                .filter(|way| way.size[0] <= usable[0] && way.size[1] <= usable[1])
                .collect()
        })
        .collect();
    let outlines: Vec<Vec<(&[P2], [f64; 2])>> =
        ways.iter().map(|turns| turns.iter().map(|way| (way.piece.outline.as_slice(), way.size)).collect()).collect();
    let placements = nest(&outlines, usable, fab.spacing, at_most)?;
    let mut sheets = vec![Vec::new(); placements.iter().map(|at| at.sheet + 1).max().unwrap_or(0)];
    let corner = Vector2::new(fab.spacing, reserved_height(fab));
    for at in placements {
        let way = fit_labels(ways[at.piece][at.turn].clone());
        let offset = corner + Vector2::from(at.offset);
        sheets[at.sheet].push(transform(&way.piece, |p| p + offset));
    }
    Some(sheets)
}

/// Every number on the sheet finite and inside it, every outline and engraved area a simple
/// polygon, every hole a circle: what every writer is allowed to assume.
fn check_drawable(sheet: &Sheet) -> Result<(), FabricationError> {
    let inside = |p: &P2| {
        p.x.is_finite()
            && p.y.is_finite()
            && (0.0..=sheet.size[0]).contains(&p.x)
            && (0.0..=sheet.size[1]).contains(&p.y)
    };
    for piece in &sheet.pieces {
        let problem = if !piece.outline.iter().all(inside) || !piece.engraved.iter().flatten().all(inside) {
            Some("reaches outside its sheet")
        } else if !is_simple(&piece.outline) || !piece.engraved.iter().all(|area| is_simple(area)) {
            Some("has an outline or a hinge band that crosses itself")
        } else if !piece.holes.iter().all(|hole| inside(&hole.center) && hole.radius.is_finite() && hole.radius > 0.0) {
            Some("has a hole of no size")
        } else if !piece.labels.iter().all(|label| inside(&label.at) && label.height.is_finite() && label.height > 0.0)
        {
            Some("has a label that cannot be drawn")
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(FabricationError {
                field: "fabrication".into(),
                value: format!("(piece '{}')", piece.name),
                reason: format!(
                    "{problem} once laid out with this kerf, hinge width and tab depth; use smaller values"
                ),
            });
        }
    }
    Ok(())
}

fn empty_sheet(material: Material, number: usize, fab: &FabricationSpec) -> Sheet {
    let gap = fab.spacing;
    let [w, h] = REFERENCE_SIZE;
    let reference = vec![P2::new(gap, gap), P2::new(gap + w, gap), P2::new(gap + w, gap + h), P2::new(gap, gap + h)];
    let text = format!("100 x 10 mm reference, kerf {} mm: {} sheet {number}", fab.kerf, material.key());
    let reference_label = Label {
        at: P2::new(gap + 0.5 * w, gap + h + 0.5 * gap + 0.5 * REFERENCE_LABEL_HEIGHT),
        height: REFERENCE_LABEL_HEIGHT * 0.8,
        text,
        within: None,
    };
    Sheet { material, number, size: fab.sheet, pieces: Vec::new(), reference, reference_label }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::layers::Face;

    #[test]
    fn a_piece_turned_to_lie_flat_has_its_label_fitted_as_it_lies() {
        let design = Design::from_toml("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n", "flat")
            .expect("a valid cell");
        // Upright, 8 mm wide, the label would break into three stacked lines; turned to lie flat,
        // 40 mm wide, it fits on one line at its own size.
        let outline = vec![P2::new(0.0, 0.0), P2::new(8.0, 0.0), P2::new(8.0, 40.0), P2::new(0.0, 40.0)];
        let piece = Piece::labelled("cover B2 outer", Material::Cover, (Vec::new(), Face::Outer), outline, 2.0);
        let sheets = layout(&[piece], design.fabrication()).expect("the piece fits");
        let laid = &sheets[0].pieces[0];
        let (lo, hi) = bounds(laid.outline.iter().copied());
        assert!(hi.x - lo.x > hi.y - lo.y, "the piece lies flat");
        let texts: Vec<&str> = laid.labels.iter().map(|label| label.text.as_str()).collect();
        assert_eq!(texts, ["cover B2 outer"]);
        assert_eq!(laid.labels[0].height, 2.0);
    }

    #[test]
    fn a_large_sheets_base_is_nested_onto_fewer_sheets_than_its_shelves_take() {
        let design = crate::layers::uniform_sheet(8, 8);
        let fab = design.fabrication();
        let base = crate::layers::sheet_base(&design).expect("the sheet unfolds");
        let usable = usable(fab);
        let compensated: Vec<Piece> =
            base.pieces.iter().filter(|p| p.material == Material::Base).map(|p| compensate_kerf(p, fab.kerf)).collect();
        let turned: Vec<Placed> =
            compensated.iter().map(|p| shelf_turn(p, usable, fab).map(fit_labels).expect("fits")).collect();
        let shelved = shelves(turned, fab).len();
        let nested = nested(&compensated, usable, fab, usize::MAX).expect("every piece fits").len();
        assert!(nested < shelved, "nested onto {nested} sheets, shelved onto {shelved}");
        let laid = layout(&base.pieces, fab).expect("laid out");
        assert_eq!(laid.iter().filter(|s| s.material == Material::Base).count(), nested);
        let pieces: usize = laid.iter().filter(|s| s.material == Material::Base).map(|s| s.pieces.len()).sum();
        assert_eq!(pieces, compensated.len(), "every piece laid once");
    }
}
