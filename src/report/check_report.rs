//! The check report: geometry, stable states, barrier, forces, limits and verdict.

use super::precision::decimals_to_tell_apart;
use crate::design::Design;
use crate::layers::AsBuilt;
use crate::layers::Clearance;
use crate::mechanics::{EnergyModel, EnergyPoint, ForceExtreme, Limits, RowLimit, SheetAnalysis, Stability};
use crate::units::rad_to_deg;
use serde::Serialize;

/// Everything `check` reports. Lengths mm, energies N·mm, forces (dU/dL) N, moduli MPa.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// Design name.
    pub name: String,
    /// Whether the cell snaps between two stable states.
    pub bistable: bool,
    /// One sentence: the verdict and, for a monostable design, which limit it crossed.
    pub verdict: String,
    /// Cell geometry and its key states.
    pub geometry: GeometryReport,
    /// The strings as analysed.
    pub strings: StringsReport,
    /// Stable states, barrier and forces of the paper's model (strings at the panel corners).
    #[serde(flatten)]
    pub landscape: LandscapeReport,
    /// The programmability limits.
    pub limits: LimitsReport,
    /// The same analysis for the cell as built: strings at the anchor holes, whole strands;
    /// null when the design cannot be fabricated as specified.
    pub as_built: Option<AsBuiltReport>,
    /// Why the design cannot be fabricated as specified, if it cannot.
    pub fabrication_problem: Option<String>,
    /// The sheet, for a design of more than one cell; absent for a single cell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tessellation: Option<super::TessellationReport>,
}

/// How close the covers come across the hinges between rest and reverted.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ClearanceReport {
    /// Smallest gap between covers anywhere (mm); negative where they would interpenetrate.
    pub min: f64,
    /// The crease where it occurs.
    pub crease: String,
    /// Cell length there (mm).
    pub L: f64,
    /// Whether covers touch before the reverted state, so the cell cannot snap.
    pub blocks_folding: bool,
    /// The smallest gap across each crease (mm), in X, c1, Y, c2 order.
    pub per_crease: Vec<CreaseClearance>,
    /// The warning, when covers touch or come closer than `min_clearance`.
    pub warning: Option<String>,
}

/// The smallest gap across one crease.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct CreaseClearance {
    /// The crease.
    pub crease: String,
    /// Smallest gap (mm).
    pub clearance: f64,
    /// Cell length there (mm).
    pub L: f64,
}

/// The energy landscape of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandscapeReport {
    /// Local minima of U_T, from the rest state along the folding path.
    pub stable_states: Vec<StableStateReport>,
    /// The barrier between the first two stable states; null when monostable.
    pub barrier: Option<BarrierReport>,
    /// Extremes of dU_T/dL between the stable states.
    pub force: ForceReport,
}

/// The cell as built: where the strings are anchored and what that does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AsBuiltReport {
    /// The design's `anchor_inset`: the least distance of a hole's centre from both edges at the
    /// corner (mm).
    pub anchor_inset: f64,
    /// Where the holes are, for the α and the β panels: `anchor_inset`, or further in to keep
    /// `min_web` around the hole in every layer (mm).
    pub anchor_insets: [f64; 2],
    /// Diameter of the anchor holes (mm).
    pub anchor_hole: f64,
    /// Anchor span over W, front and rear.
    pub span_factors: [f64; 2],
    /// Cross-section of the whole strands (mm²).
    pub string_area: f64,
    /// Whether the cell as built snaps: its strings make it bistable and its covers let it reach
    /// the reverted state.
    pub bistable: bool,
    /// The covers' closest approach across each hinge, from rest to reverted.
    pub clearance: ClearanceReport,
    /// Its stable states, barrier and forces.
    #[serde(flatten)]
    pub landscape: LandscapeReport,
}

/// Geometry of the cell and its rest (0), ψmax (1) and reverted (2) states.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct GeometryReport {
    /// Sector angle α (degrees).
    pub alpha_deg: f64,
    /// Sector angle β (degrees).
    pub beta_deg: f64,
    /// Crease length a (mm).
    pub a: f64,
    /// Crease length b from Eq. 4 (mm).
    pub b: f64,
    /// Crease length c (mm).
    pub c: f64,
    /// ψ at rest (degrees).
    pub rest_psi_deg: f64,
    /// Width at rest (mm).
    pub W0: f64,
    /// Length at rest (mm).
    pub L0: f64,
    /// Width at ψmax (mm).
    pub W1: f64,
    /// Length at ψmax (mm).
    pub L1: f64,
    /// Width in the reverted state, equal to W0 (mm).
    pub W2: f64,
    /// Length in the reverted state (mm).
    pub L2: f64,
    /// ψmax = 2β (degrees).
    pub psi_max_deg: f64,
    /// Hinge modulus K_f (N·mm/(mm·rad)).
    pub k_f: f64,
    /// Poisson's ratio −(dW/W)/(dL/L) of the cell at rest; it changes sign at ψmax.
    pub poisson_ratio_rest: f64,
}

/// The strings as analysed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringsReport {
    /// W_s (mm), W0 when the design omits it.
    pub rest_length: f64,
    /// E_s (MPa).
    pub modulus: f64,
    /// A_s (mm²).
    pub area: f64,
    /// α1, α2.
    pub ogden: [f64; 2],
}

/// A stable state.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct StableStateReport {
    /// Cell length (mm).
    pub L: f64,
    /// Cell width (mm).
    pub W: f64,
    /// ψ (degrees).
    pub psi_deg: f64,
    /// U_T (N·mm).
    pub energy: f64,
    /// Hinge part of U_T (N·mm).
    pub hinge_energy: f64,
    /// String part of U_T (N·mm).
    pub string_energy: f64,
}

/// The barrier top and its heights.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct BarrierReport {
    /// Cell length at the top (mm).
    pub L: f64,
    /// Cell width at the top (mm).
    pub W: f64,
    /// U_T at the top (N·mm).
    pub energy: f64,
    /// Height above the expanded state (N·mm).
    pub forward: f64,
    /// Height above the reverted state (N·mm).
    pub reverse: f64,
}

/// Extremes of dU_T/dL.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceReport {
    /// The most negative force: the peak push from rest.
    pub min: ForceValue,
    /// The most positive force: the peak pull back from the reverted state.
    pub max: ForceValue,
}

/// A force and where it acts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ForceValue {
    /// Cell length (mm).
    pub L: f64,
    /// dU_T/dL (N).
    pub value: f64,
}

/// The longest and the softest band that still snaps; null where none does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitsReport {
    /// Largest W_s, all else fixed (mm).
    pub max_string_rest_length: Option<f64>,
    /// Smallest E_s, all else fixed (MPa).
    pub min_string_modulus: Option<f64>,
}

impl CheckReport {
    /// The report of `design`, analysed as `model` with the result `stability` and `limits`,
    /// and as built: the fabricated cell with its analysis, or why it cannot be fabricated.
    pub fn new(
        design: &Design,
        model: &EnergyModel,
        stability: &Stability,
        limits: &Limits,
        built: Result<(&AsBuilt, &Stability), String>,
        sheet: Option<(&SheetAnalysis, &[RowLimit], Option<&SheetAnalysis>)>,
    ) -> Self {
        let cell = model.cell();
        let rest = cell.at(cell.rest_s());
        let flat_y = cell.at(0.0);
        let reverted = cell.at(cell.reverted_s());
        let strings = model.strings();
        let geometry = GeometryReport {
            alpha_deg: rad_to_deg(cell.alpha()),
            beta_deg: rad_to_deg(cell.beta()),
            a: cell.a(),
            b: cell.b(),
            c: cell.c(),
            rest_psi_deg: rad_to_deg(rest.psi),
            W0: rest.width,
            L0: rest.length,
            W1: flat_y.width,
            L1: flat_y.length,
            W2: reverted.width,
            L2: reverted.length,
            psi_max_deg: rad_to_deg(cell.psi_max()),
            k_f: model.hinge_stiffness(),
            poisson_ratio_rest: -(rest.rate.width / rest.width) / (rest.rate.length / rest.length),
        };
        let limits_report =
            LimitsReport { max_string_rest_length: limits.max_rest_length, min_string_modulus: limits.min_modulus };
        let bistable = stability.is_bistable();
        CheckReport {
            name: design.name().to_string(),
            bistable,
            verdict: verdict(bistable, strings.rest_length, strings.law.modulus, limits),
            geometry,
            strings: StringsReport {
                rest_length: strings.rest_length,
                modulus: strings.law.modulus,
                area: strings.total_area(),
                ogden: [strings.law.alpha1, strings.law.alpha2],
            },
            landscape: LandscapeReport::new(stability),
            limits: limits_report,
            as_built: built.as_ref().ok().map(|(built, built_stability)| AsBuiltReport {
                anchor_inset: design.fabrication().anchor_inset,
                anchor_insets: built.fabrication.anchors.insets,
                anchor_hole: 2.0 * built.fabrication.anchors.radius,
                span_factors: built.fabrication.anchors.span_factors,
                string_area: built.bom.area_built,
                bistable: built_stability.is_bistable() && !built.clearance.blocks_folding(),
                clearance: clearance_report(&built.clearance),
                landscape: LandscapeReport::new(built_stability),
            }),
            fabrication_problem: built.err(),
            tessellation: sheet
                .map(|(analysis, row_limits, built)| super::TessellationReport::new(analysis, row_limits, built)),
        }
    }
}

impl CheckReport {
    /// The report, unless a number in it is not finite.
    pub fn finite(self) -> Result<CheckReport, crate::Error> {
        match super::first_non_finite(&self) {
            None => Ok(self),
            Some(what) => Err(crate::Error::NonFinite { path: self.name, what }),
        }
    }

    /// Whether the cell snaps as designed and, where it can be fabricated, as built: what the
    /// exit code of `check` and the refusal of `build` follow.
    pub fn snaps(&self) -> bool {
        self.bistable && self.as_built.as_ref().is_none_or(|built| built.bistable)
    }
}

impl LandscapeReport {
    /// The landscape of one analysis.
    pub fn new(stability: &Stability) -> Self {
        LandscapeReport {
            stable_states: stability.stable_states.iter().map(stable_state).collect(),
            barrier: stability.barrier.as_ref().map(|barrier| BarrierReport {
                L: barrier.top.point.length,
                W: barrier.top.point.width,
                energy: barrier.top.energy,
                forward: barrier.forward,
                reverse: barrier.reverse,
            }),
            force: ForceReport { min: force_value(&stability.force_min), max: force_value(&stability.force_max) },
        }
    }
}

fn stable_state(state: &EnergyPoint) -> StableStateReport {
    StableStateReport {
        L: state.point.length,
        W: state.point.width,
        psi_deg: rad_to_deg(state.point.psi),
        energy: state.energy,
        hinge_energy: state.hinge_energy,
        string_energy: state.string_energy,
    }
}

fn force_value(extreme: &ForceExtreme) -> ForceValue {
    ForceValue { L: extreme.length, value: extreme.value }
}

/// The verdict sentence; for a monostable design it names each limit crossed and by how much.
fn verdict(bistable: bool, rest_length: f64, modulus: f64, limits: &Limits) -> String {
    if bistable {
        return "bistable: the cell snaps between its expanded and reverted states".to_string();
    }
    let mut reasons = Vec::new();
    if let Some(max) = limits.max_rest_length.filter(|&max| rest_length > max) {
        let decimals = decimals_to_tell_apart(rest_length, max, 3);
        reasons.push(format!(
            "strings.rest_length = {rest_length:.decimals$} mm is {:.decimals$} mm longer than the longest band that still snaps ({max:.decimals$} mm)",
            rest_length - max
        ));
    }
    if let Some(min) = limits.min_modulus.filter(|&min| modulus < min) {
        let decimals = decimals_to_tell_apart(modulus, min, 3);
        reasons.push(format!(
            "strings.modulus = {modulus:.decimals$} MPa is {:.decimals$} MPa softer than the softest band that still snaps ({min:.decimals$} MPa)",
            min - modulus
        ));
    }
    if reasons.is_empty() {
        "not bistable: no band length or stiffness within the searched range makes this cell snap; change the pattern or the hinges".to_string()
    } else {
        format!("not bistable: {}; shorten or stiffen the bands", reasons.join(", and "))
    }
}

fn clearance_report(clearance: &Clearance) -> ClearanceReport {
    let tightest = clearance.tightest();
    ClearanceReport {
        min: tightest.clearance,
        crease: tightest.crease.name().into(),
        L: tightest.length,
        blocks_folding: clearance.blocks_folding(),
        per_crease: clearance
            .hinges
            .iter()
            .map(|h| CreaseClearance { crease: h.crease.name().into(), clearance: h.clearance, L: h.length })
            .collect(),
        warning: clearance.warning(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A band a hair too long or too soft reads as such, not as "0.000 mm longer" than a limit
    /// that prints as its own value.
    #[test]
    fn a_verdict_a_hair_past_a_limit_prints_the_digits_that_show_it() {
        let limits = Limits { max_rest_length: Some(27.041_82), min_modulus: Some(12.000_04) };
        let said = verdict(false, 27.041_85, 12.0, &limits);
        assert!(
            said.contains("strings.rest_length = 27.04185 mm is 0.00003 mm longer than the longest band that still snaps (27.04182 mm)"),
            "{said}"
        );
        assert!(
            said.contains("strings.modulus = 12.00000 MPa is 0.00004 MPa softer than the softest band that still snaps (12.00004 MPa)"),
            "{said}"
        );
        let far = verdict(false, 27.05, 11.0, &limits);
        assert!(far.contains("27.050 mm is 0.008 mm longer") && far.contains("(12.000 MPa)"), "{far}");
    }
}
