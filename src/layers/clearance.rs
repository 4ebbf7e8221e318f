//! Whether the covers leave the cell room to fold: their closest approach across every hinge,
//! along the whole path from the rest state to the reverted state.
//!
//! ## Purpose and design
//!
//! The covers are flat slabs of real thickness on the cell's outer face. Across a crease they
//! approach each other as the outer angle `2π − γ` closes: in the Y crease as it turns into a
//! valley, for example. (On the inner face the c creases of the default cell close to 16° in the
//! reverted state, which is why the covers go outside.) Their edges near a crease run parallel to
//! it, so the approach is a plane problem in the cross-section perpendicular to the crease: the
//! hinge axis at the origin (the middle of the base laminate), each cover a rectangle starting
//! `gap` from the axis along its panel and standing `offset` to `offset + thickness` off the
//! panel's mid-plane, the two panels at the dihedral angle γ. This is exact wherever both covers
//! span the crease, which they do over most of its length.

use super::Fabrication;
use super::polygon::{P2, convex_distance};
use crate::design::FabricationSpec;
use crate::layers::Material;
use crate::numerics::{find_root, minimize_sampled};
use crate::pattern::{Crease, CreaseEdge, MorphCell, Panel, Tessellation};
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};

/// Samples of the path between the rest and the reverted state before refining the closest
/// approach.
const CLEARANCE_SAMPLES: usize = 400;
/// Absolute tolerance on the path parameter of the closest approach (rad).
const CLEARANCE_S_TOL: f64 = 1e-10;
/// How far along its panel a cover's cross-section is taken (mm): beyond any contact.
const SECTION_REACH: f64 = 1e3;

/// The closest approach of the covers across one crease.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeClearance {
    /// The crease.
    pub crease: Crease,
    /// Smallest gap between the two covers (mm); negative when they would interpenetrate.
    pub clearance: f64,
    /// Path parameter where it occurs.
    pub s: f64,
    /// Cell length there (mm).
    pub length: f64,
}

/// Clearance of every hinge along the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// One entry per crease, in [`Crease::ALL`] order.
    pub hinges: Vec<HingeClearance>,
    /// The design's `min_clearance`: below it the build warns (mm).
    pub min_clearance: f64,
}

impl Clearance {
    /// The hinge with the smallest clearance.
    pub fn tightest(&self) -> &HingeClearance {
        self.hinges.iter().min_by(|a, b| a.clearance.total_cmp(&b.clearance)).expect("four hinges")
    }

    /// Whether covers touch somewhere between the rest and the reverted state, so that the cell
    /// cannot reach its reverted state.
    pub fn blocks_folding(&self) -> bool {
        self.tightest().clearance <= 0.0
    }

    /// The warning for covers that touch before the reverted state, or come closer than
    /// `min_clearance`, if they do.
    pub fn warning(&self) -> Option<String> {
        let tightest = self.tightest();
        let (crease, gap, length) = (tightest.crease.name(), tightest.clearance, tightest.length);
        let remedy = "use thinner covers (fabrication.cover_thickness), a smaller fabrication.cover_scale or a wider fabrication.hinge_width";
        if self.blocks_folding() {
            Some(format!(
                "the covers across crease {crease} touch (clearance {gap:.3} mm) at L = {length:.3} mm, before the reverted state: the cell cannot snap; {remedy}"
            ))
        } else if gap < self.min_clearance {
            Some(format!(
                "the covers across crease {crease} come within {gap:.3} mm at L = {length:.3} mm, below fabrication.min_clearance = {} mm: a laser-cut cover and a hand-glued stack may not keep that gap, and the cell may jam; {remedy}",
                self.min_clearance
            ))
        } else {
            None
        }
    }
}

/// The cross-section gap between two covers meeting at angle `gamma` (rad) on their side of the
/// hinge: covers at `gaps` from the hinge axis, `offset` off the mid-plane, `thickness` thick.
pub fn section_gap(gamma: f64, gaps: [f64; 2], offset: f64, thickness: f64) -> f64 {
    let slab = |gap: f64, along: Vector2<f64>, inward: Vector2<f64>| {
        let at = |a: f64, b: f64| P2::from(along * a + inward * b);
        [at(gap, offset), at(SECTION_REACH, offset), at(SECTION_REACH, offset + thickness), at(gap, offset + thickness)]
    };
    let first = slab(gaps[0], Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0));
    let (sin, cos) = gamma.sin_cos();
    let second = slab(gaps[1], Vector2::new(cos, sin), Vector2::new(sin, -cos));
    // Counter-clockwise order for the distance routine.
    let ccw = |mut poly: [P2; 4]| {
        if super::polygon::signed_area(&poly) < 0.0 {
            poly.reverse();
        }
        poly
    };
    convex_distance(&ccw(first), &ccw(second))
}

/// Bisection steps for the stand-off a clearance needs: halves a bracket of [`SECTION_REACH`]
/// below 1e-12 mm.
const STANDOFF_BISECTIONS: usize = 60;

/// The distance from the hinge axis (mm) at which two covers, one on each panel, keep
/// `min_clearance` between them when their side of the hinge opens to `opening` (rad): zero
/// when covers reaching the axis already keep it, and zero for an opening of π or more, where
/// the covers sit on the convex side of the hinge with the base between them. Below π the gap
/// grows with each cover's distance from the axis, so the smallest such distance is found by
/// bisection (capped, and rounded up: the answer always keeps the clearance).
pub fn standoff_for_clearance(opening: f64, offset: f64, thickness: f64, min_clearance: f64) -> f64 {
    if opening >= PI {
        return 0.0;
    }
    let keeps = |standoff: f64| section_gap(opening, [standoff, standoff], offset, thickness) >= min_clearance;
    if keeps(0.0) {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, SECTION_REACH);
    for _ in 0..STANDOFF_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if keeps(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Samples of the closing half-turn (γ from π to 2π) before refining where covers touch.
const TOUCH_SAMPLES: usize = 1000;
/// Absolute tolerance on the dihedral where covers touch (rad).
const TOUCH_ANGLE_TOL: f64 = 1e-13;

/// The covers' cross-section across one crease: what [`section_gap`] needs, for any dihedral.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverSection {
    /// The crease.
    pub crease: Crease,
    /// Each cover's distance from the hinge axis along its panel (mm).
    pub gaps: [f64; 2],
    /// The covers' inner faces off the base's mid-plane (mm).
    pub offset: f64,
    /// Cover thickness (mm).
    pub thickness: f64,
}

impl CoverSection {
    /// The section across `crease` of `fabrication`'s covers. Covers sit on the base's outer
    /// face, on their adhesive; the hinge turns about the film in the middle of the base.
    pub fn across(crease: Crease, fabrication: &Fabrication, fab: &FabricationSpec) -> CoverSection {
        let i = crease.index();
        // Crease i is the first crease of panel i and the second of panel i − 1.
        let gaps = [fabrication.cover_gaps[i][0], fabrication.cover_gaps[Panel::ALL[(i + 3) % 4].index()][1]];
        let offset = 0.5 * Material::Base.thickness(fab) + Material::Adhesive.thickness(fab);
        CoverSection { crease, gaps, offset, thickness: Material::Cover.thickness(fab) }
    }

    /// The section across the sheet crease `edge` of `pattern`, whose panels' covers stand
    /// `cover_edges` from their edges ([`super::SheetLayers::cover_edges`]). The covers are on
    /// the outer face there too, so their side opens to 2π − γ of the crease's dihedral
    /// ([`Tessellation::hinge`]).
    pub fn across_sheet_crease(
        pattern: &Tessellation,
        edge: &CreaseEdge,
        cover_edges: &[[f64; 4]],
        fab: &FabricationSpec,
    ) -> CoverSection {
        let gaps = edge.panels.map(|p| {
            let v = pattern.panels[p].vertices;
            let k = (0..4)
                .find(|&k| [v[k], v[(k + 1) % 4]] == edge.vertices || [v[(k + 1) % 4], v[k]] == edge.vertices)
                .expect("a crease is an edge of both its panels");
            cover_edges[p][k]
        });
        let offset = 0.5 * Material::Base.thickness(fab) + Material::Adhesive.thickness(fab);
        CoverSection { crease: edge.crease, gaps, offset, thickness: Material::Cover.thickness(fab) }
    }

    /// The gap between the covers (mm) at the crease's dihedral `dihedral` (rad): the covers'
    /// side opens to 2π − γ.
    pub fn gap(&self, dihedral: f64) -> f64 {
        section_gap(TAU - dihedral, self.gaps, self.offset, self.thickness)
    }

    /// The dihedral (rad) at which the covers first touch as the crease closes their side
    /// (γ rising from π, flat, towards 2π).
    pub fn touching_dihedral(&self) -> f64 {
        let at = |k: usize| PI + PI * k as f64 / TOUCH_SAMPLES as f64;
        let mut previous = (at(0), self.gap(at(0)));
        // The last sample, γ = 2π, has the panels folded onto each other: the covers overlap.
        for k in 1..=TOUCH_SAMPLES {
            let here = (at(k), self.gap(at(k)));
            if here.1 <= 0.0 {
                return find_root(|g| self.gap(g), previous.0, here.0, previous.1, here.1, TOUCH_ANGLE_TOL);
            }
            previous = here;
        }
        TAU
    }
}

/// The covers' closest approach across every crease of `cell`, from rest (`s0`) to the reverted
/// state (`−s0`).
pub fn clearance(cell: &MorphCell, fabrication: &Fabrication, fab: &FabricationSpec) -> Clearance {
    let (lo, hi) = (cell.reverted_s(), cell.rest_s());
    let samples: Vec<f64> =
        (0..=CLEARANCE_SAMPLES).map(|k| lo + (hi - lo) * k as f64 / CLEARANCE_SAMPLES as f64).collect();
    // The path's dihedrals at the samples, shared by the four creases.
    let dihedrals: Vec<[f64; 4]> = samples.iter().map(|&s| cell.at(s).dihedral).collect();
    let hinges = Crease::ALL
        .iter()
        .map(|&crease| {
            let i = crease.index();
            let section = CoverSection::across(crease, fabrication, fab);
            let gap_at = |s: f64| section.gap(cell.at(s).dihedral[i]);
            let gaps_at: Vec<f64> = dihedrals.iter().map(|dihedral| section.gap(dihedral[i])).collect();
            let (s, value) = minimize_sampled(gap_at, &samples, &gaps_at, CLEARANCE_S_TOL).unwrap_or((lo, f64::NAN));
            HingeClearance { crease, clearance: value, s, length: cell.at(s).length }
        })
        .collect();
    Clearance { hinges, min_clearance: fab.min_clearance }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_covers_are_apart_by_their_gaps() {
        // Flat (γ = π): the two covers lie side by side, gaps apart along the sheet.
        assert!((section_gap(PI, [1.0, 0.5], 0.2, 0.5) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn closing_the_hinge_brings_the_covers_together() {
        let gaps = [1.0, 1.0];
        let open = section_gap(0.8 * PI, gaps, 0.2, 0.5);
        let closing = section_gap(0.4 * PI, gaps, 0.2, 0.5);
        let shut = section_gap(0.05 * PI, gaps, 0.2, 0.5);
        assert!(open > closing && closing > shut, "{open} {closing} {shut}");
        assert!(shut < 0.0, "nearly folded shut, 0.5 mm covers interpenetrate");
    }

    #[test]
    fn the_gap_grows_as_the_covers_side_opens_up_to_flat() {
        // What lets the tightest opening below π along a path stand for the whole path.
        for gaps in [[0.0, 0.0], [1.0, 0.4], [6.0, 6.0]] {
            let gaps_at: Vec<f64> = (1..=400).map(|k| section_gap(PI * k as f64 / 400.0, gaps, 0.175, 0.5)).collect();
            assert!(gaps_at.windows(2).all(|w| w[1] >= w[0] - 1e-12), "{gaps:?}");
        }
    }

    #[test]
    fn the_standoff_keeps_the_clearance_and_no_less_would() {
        for opening in [0.1, 16f64.to_radians(), 0.9 * PI, PI - 1e-6] {
            let standoff = standoff_for_clearance(opening, 0.175, 0.5, 0.2);
            let gap = |d: f64| section_gap(opening, [d, d], 0.175, 0.5);
            assert!(gap(standoff) >= 0.2, "{opening}: {}", gap(standoff));
            if standoff > 0.0 {
                assert!(gap(standoff - 1e-9) < 0.2, "{opening}: the smallest stand-off");
            }
        }
        // Nearly shut, covers must stand far back: 16° wants about cot 8° times the stack height.
        let sixteen = standoff_for_clearance(16f64.to_radians(), 0.175, 0.5, 0.2);
        assert!(sixteen > 0.675 / 8f64.to_radians().tan(), "{sixteen}");
        // Opened past flat, the covers are on the hinge's convex side.
        assert_eq!(standoff_for_clearance(1.1 * PI, 0.175, 0.5, 0.2), 0.0);
    }

    #[test]
    fn covers_touch_where_their_gap_closes() {
        let section = CoverSection { crease: Crease::Y, gaps: [1.0, 0.8], offset: 0.175, thickness: 0.5 };
        let touch = section.touching_dihedral();
        assert!(touch > PI && touch < TAU);
        assert!(section.gap(touch).abs() < 1e-12, "{}", section.gap(touch));
        assert!(section.gap(touch - 1e-3) > 0.0 && section.gap(touch + 1e-3) < 0.0);
    }
}
