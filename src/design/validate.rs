//! Every rule a design must satisfy, checked all at once.

use super::{Design, DesignError, DesignFile, FieldError, HingeSpec, PatternSpec, SimulationSpec, StringSpec};
use crate::units::deg_to_rad;

/// Collects field errors in file order.
#[derive(Default)]
pub(super) struct Findings(pub(super) Vec<FieldError>);

impl Findings {
    pub(super) fn add(&mut self, field: &str, value: impl Into<String>, reason: impl Into<String>) {
        self.0.push(FieldError { field: field.into(), value: value.into(), reason: reason.into() });
    }

    /// Checks that `value` is finite and positive; returns whether it is.
    pub(super) fn positive(&mut self, field: &str, value: f64, unit: &str) -> bool {
        if !value.is_finite() {
            self.add(field, format!("{value}"), "is not a finite number");
            false
        } else if value <= 0.0 {
            self.add(field, format!("{value}{unit}"), "must be positive");
            false
        } else {
            true
        }
    }
}

impl Design {
    /// Validates the raw file into a design; `default_name` is used when the file has no `name`.
    pub fn from_file(file: DesignFile, default_name: &str) -> Result<Design, DesignError> {
        let mut findings = Findings::default();
        let name = file.name.unwrap_or_else(|| default_name.to_string());
        if name.trim().is_empty() || name.chars().any(|ch| ch.is_control() || matches!(ch, '/' | '\\')) {
            findings.add(
                "name",
                format!("{name:?}"),
                "must be a non-empty name without slashes or control characters, as it names output files",
            );
        }
        check_pattern(&file.pattern, &mut findings);

        let h = &file.hinges;
        findings.positive("hinges.panel_modulus", h.panel_modulus, " MPa");
        findings.positive("hinges.thickness", h.thickness, " mm");
        if !(h.poisson > -1.0 && h.poisson <= 0.5) {
            findings.add(
                "hinges.poisson",
                format!("{}", h.poisson),
                "must lie in (-1, 0.5] for an isotropic panel material",
            );
        }
        if let Some(k_f) = h.k_f {
            findings.positive("hinges.k_f", k_f, " N*mm/(mm*rad)");
        }

        let s = &file.strings;
        findings.positive("strings.modulus", s.modulus, " MPa");
        findings.positive("strings.area", s.area, " mm^2");
        if let Some(rest_length) = s.rest_length {
            findings.positive("strings.rest_length", rest_length, " mm");
        }
        let [alpha1, alpha2] = s.ogden;
        let ogden = format!("[{alpha1}, {alpha2}]");
        if !(alpha1.is_finite() && alpha2.is_finite()) {
            findings.add("strings.ogden", ogden, "exponents must be finite numbers");
        } else if alpha1 == 0.0 || alpha2 == 0.0 {
            findings.add("strings.ogden", ogden, "exponents must be non-zero (Eq. 16 divides by each of them)");
        } else if alpha1 == alpha2 {
            findings.add("strings.ogden", ogden, "the two exponents must differ (Eq. 16 divides by alpha1 - alpha2)");
        }

        check_fabrication(&file.fabrication, &mut findings);

        if !findings.0.is_empty() {
            return Err(DesignError::Invalid(findings.0));
        }
        let p = &file.pattern;
        let mut design = Design {
            name,
            pattern: PatternSpec {
                alpha: deg_to_rad(p.alpha),
                beta: deg_to_rad(p.beta),
                a: p.a,
                c: p.c,
                rest_psi: deg_to_rad(p.rest_psi),
            },
            hinges: HingeSpec {
                panel_modulus: h.panel_modulus,
                poisson: h.poisson,
                thickness: h.thickness,
                k_f_override: h.k_f,
            },
            strings: StringSpec { modulus: s.modulus, ogden: s.ogden, area: s.area, rest_length: s.rest_length },
            fabrication: file.fabrication,
            simulation: None,
        };
        // The scene is checked against the cell, so only once the rest is valid.
        if let Some(table) = &file.simulation {
            design.simulation = Some(SimulationSpec::from_table(table, &design)?);
        }
        Ok(design)
    }
}

/// The domain of the Morph cell parametrisation: `0 < β < α < 90°`, `0 < ψ0 < 2β`, positive
/// lengths (see `MODEL-NOTES.md`).
fn check_pattern(p: &super::PatternTable, findings: &mut Findings) {
    findings.positive("pattern.a", p.a, " mm");
    findings.positive("pattern.c", p.c, " mm");
    let alpha_ok = findings.positive("pattern.alpha", p.alpha, "°");
    let beta_ok = findings.positive("pattern.beta", p.beta, "°");
    let psi_ok = findings.positive("pattern.rest_psi", p.rest_psi, "°");
    if !(alpha_ok && beta_ok) {
        return;
    }
    let (alpha, beta) = (p.alpha, p.beta);
    let cos_product = deg_to_rad(alpha).cos() * deg_to_rad(beta).cos();
    if alpha == beta {
        findings.add(
            "pattern.alpha",
            format!("{alpha}°"),
            format!("equals pattern.beta = {beta}°: with alpha = beta the reverted branch collapses (phi stays 0), so the cell cannot snap; make alpha larger than beta"),
        );
        return;
    }
    if alpha < beta {
        findings.add(
            "pattern.alpha",
            format!("{alpha}°"),
            format!("is smaller than pattern.beta = {beta}°: alpha (the a-c panels) must be the larger angle, or crease X goes flat first; swap the two values"),
        );
        return;
    }
    if cos_product <= 0.0 {
        findings.add(
            "pattern.alpha",
            format!("{alpha}°"),
            format!("with pattern.beta = {beta}° gives cos(alpha)*cos(beta) = {cos_product:.4} <= 0: no orthorhombic cell exists (b = a*cos(alpha)/cos(beta) would not be positive); keep alpha below 90°"),
        );
        return;
    }
    if alpha >= 90.0 {
        findings.add(
            "pattern.alpha",
            format!("{alpha}°"),
            "must be below 90°: morphcut models cells with 0 < beta < alpha < 90°",
        );
        return;
    }
    if psi_ok && p.rest_psi >= 2.0 * beta {
        findings.add(
            "pattern.rest_psi",
            format!("{}°", p.rest_psi),
            format!(
                "must be below psi_max = 2*beta = {}°, where crease Y goes flat; the rest state lies before it",
                2.0 * beta
            ),
        );
    }
}

/// Sizes must be positive (the kerf may be zero); fractions must lie in (0, 1].
fn check_fabrication(f: &super::FabricationTable, findings: &mut Findings) {
    findings.positive("fabrication.sheet[0]", f.sheet[0], " mm");
    findings.positive("fabrication.sheet[1]", f.sheet[1], " mm");
    for (field, value) in [
        ("fabrication.spacing", f.spacing),
        ("fabrication.hinge_width", f.hinge_width),
        ("fabrication.tab_depth", f.tab_depth),
        ("fabrication.cover_thickness", f.cover_thickness),
        ("fabrication.anchor_inset", f.anchor_inset),
        ("fabrication.anchor_hole", f.anchor_hole),
        ("fabrication.band_section[0]", f.band_section[0]),
        ("fabrication.band_section[1]", f.band_section[1]),
    ] {
        findings.positive(field, value, " mm");
    }
    if let Some(length) = f.hinge_length {
        findings.positive("fabrication.hinge_length", length, " mm");
    }
    for (field, value) in [
        ("fabrication.kerf", f.kerf),
        ("fabrication.hinge_end_clearance", f.hinge_end_clearance),
        ("fabrication.decor_margin", f.decor_margin),
        ("fabrication.tie_allowance", f.tie_allowance),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            findings.add(field, format!("{value} mm"), "must be zero or positive");
        }
    }
    if !(f.cover_scale > 0.0 && f.cover_scale <= 1.0) {
        findings.add(
            "fabrication.cover_scale",
            format!("{}", f.cover_scale),
            "must lie in (0, 1]: the cover is a fraction of its panel",
        );
    }
    if f.anchor_hole.is_finite() && f.anchor_inset.is_finite() && f.anchor_inset < 0.5 * f.anchor_hole {
        findings.add(
            "fabrication.anchor_inset",
            format!("{} mm", f.anchor_inset),
            format!(
                "must be at least half of fabrication.anchor_hole ({} mm), or the hole breaks through the panel edge",
                f.anchor_hole
            ),
        );
    }
}
