//! Every rule a design must satisfy, checked all at once.

use super::{Design, DesignError, DesignFile, FieldError, HingeSpec, PatternSpec, StringSpec};
use crate::units::deg_to_rad;

/// `value` as a person reads it in a message: as written for everyday magnitudes, in exponent
/// form past them (1e300, not three hundred digits).
pub fn readable(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude != 0.0 && magnitude.is_finite() && !(1e-6..1e9).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// Collects field errors in file order, so every problem is reported at once.
#[derive(Default)]
pub struct Findings(pub Vec<FieldError>);

impl Findings {
    pub fn add(&mut self, field: &str, value: impl Into<String>, reason: impl Into<String>) {
        self.0.push(FieldError { field: field.into(), value: value.into(), reason: reason.into() });
    }

    /// Checks that `value` lies in `[lo, hi]`, the range morphcut models (`unit` for the message);
    /// returns whether it does.
    pub fn within(&mut self, field: &str, value: f64, [lo, hi]: [f64; 2], unit: &str) -> bool {
        if !value.is_finite() {
            self.add(field, format!("{value}"), "is not a finite number");
            false
        } else if !(lo..=hi).contains(&value) {
            self.add(
                field,
                format!("{}{unit}", readable(value)),
                format!("must lie in [{}, {}]{unit}, the range morphcut models", readable(lo), readable(hi)),
            );
            false
        } else {
            true
        }
    }

    /// Checks that `value` is finite and positive; returns whether it is.
    pub fn positive(&mut self, field: &str, value: f64, unit: &str) -> bool {
        if !value.is_finite() {
            self.add(field, format!("{value}"), "is not a finite number");
            false
        } else if value <= 0.0 {
            self.add(field, format!("{}{unit}", readable(value)), "must be positive");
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
        let from_file_name = file.name.is_none();
        let name = file.name.unwrap_or_else(|| default_name.to_string());
        check_name(&name, from_file_name, &mut findings);
        check_pattern(&file.pattern, &mut findings);

        let h = &file.hinges;
        findings.within("hinges.panel_modulus", h.panel_modulus, range::PANEL_MODULUS, " MPa");
        findings.within("hinges.thickness", h.thickness, range::HINGE_THICKNESS, " mm");
        if !(h.poisson > -1.0 && h.poisson <= 0.5) {
            findings.add(
                "hinges.poisson",
                readable(h.poisson),
                "must lie in (-1, 0.5] for an isotropic panel material",
            );
        }
        if let Some(k_f) = h.k_f {
            findings.within("hinges.k_f", k_f, range::HINGE_MODULUS, " N*mm/(mm*rad)");
        }
        check_strings(&file.strings, &file.pattern, &mut findings);
        check_fabrication(&file.fabrication, &mut findings);
        let tessellation = check_tessellation(&file.tessellation, &file.strings, &file.pattern, &mut findings);

        if !findings.0.is_empty() {
            return Err(DesignError::Invalid(findings.0));
        }
        let (p, s) = (&file.pattern, &file.strings);
        let design = Design {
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
            fabrication: super::FabricationSpec(file.fabrication),
            tessellation,
            simulation: file.simulation,
        };
        Ok(design)
    }
}

/// The physical range of every numeric key (the design file's units), documented in the README's
/// table. Within them every quantity morphcut computes stays finite.
pub mod range {
    /// `pattern.a`, `pattern.c` (mm).
    pub const CREASE_LENGTH: [f64; 2] = [0.1, 10_000.0];
    /// Shortest crease Y, `b = a·cos α / cos β` (mm).
    pub const MIN_B: f64 = 0.1;
    /// Smallest `pattern.alpha − pattern.beta` (degrees).
    pub const MIN_ALPHA_MINUS_BETA: f64 = 0.01;
    /// Smallest `pattern.rest_psi` (degrees).
    pub const MIN_REST_PSI: f64 = 0.01;
    /// `hinges.panel_modulus` (MPa): from soft foam board to steel.
    pub const PANEL_MODULUS: [f64; 2] = [0.1, 1e6];
    /// `hinges.thickness` (mm).
    pub const HINGE_THICKNESS: [f64; 2] = [0.01, 10.0];
    /// `hinges.k_f` (N·mm/(mm·rad)).
    pub const HINGE_MODULUS: [f64; 2] = [1e-6, 1e4];
    /// `strings.modulus` (MPa): from the softest elastomer to steel wire.
    pub const STRING_MODULUS: [f64; 2] = [1e-3, 1e6];
    /// `strings.area` (mm²).
    pub const STRING_AREA: [f64; 2] = [1e-3, 1e3];
    /// Largest |Ogden exponent|.
    pub const MAX_OGDEN: f64 = 30.0;
    /// Smallest |α1 − α2|.
    pub const MIN_OGDEN_GAP: f64 = 0.01;
    /// The most a string is stretched anywhere on the path, W1 / W_s: latex breaks at about 8.
    pub const MAX_STRETCH: f64 = 10.0;
    /// Longest `strings.rest_length` over W1 (beyond 1 the strings are never taut).
    pub const MAX_REST_OVER_W1: f64 = 10.0;
    /// `fabrication.sheet` sides (mm).
    pub const SHEET: [f64; 2] = [1.0, 10_000.0];
    /// `fabrication.spacing` (mm).
    pub const SPACING: [f64; 2] = [0.1, 100.0];
    /// `fabrication.kerf` (mm).
    pub const KERF: [f64; 2] = [0.0, 1.0];
    /// `fabrication.hinge_width` (mm).
    pub const HINGE_WIDTH: [f64; 2] = [0.05, 50.0];
    /// `fabrication.tab_depth` (mm).
    pub const TAB_DEPTH: [f64; 2] = [1.0, 100.0];
    /// `fabrication.cover_scale`.
    pub const COVER_SCALE: [f64; 2] = [0.5, 1.0];
    /// `fabrication.cover_thickness` (mm).
    pub const COVER_THICKNESS: [f64; 2] = [0.01, 10.0];
    /// `fabrication.anchor_hole` (mm).
    pub const ANCHOR_HOLE: [f64; 2] = [0.1, 20.0];
    /// `fabrication.anchor_inset` (mm).
    pub const ANCHOR_INSET: [f64; 2] = [0.05, 100.0];
    /// `fabrication.band_section` sides (mm).
    pub const BAND_SECTION: [f64; 2] = [0.01, 20.0];
    /// `fabrication.hinge_end_clearance` (mm): the tabs' roots keep it from the panels' corners
    /// too, and at 0 a tab starts on its corner and the base's outline touches itself there.
    pub const HINGE_END_CLEARANCE: [f64; 2] = [0.01, 100.0];
    /// `fabrication.decor_margin` (mm).
    pub const DECOR_MARGIN: [f64; 2] = [0.0, 100.0];
    /// `fabrication.tie_allowance` (mm).
    pub const TIE_ALLOWANCE: [f64; 2] = [0.0, 1000.0];
    /// `fabrication.band_flat_length` (mm).
    pub const BAND_FLAT_LENGTH: [f64; 2] = [5.0, 1000.0];
    /// `fabrication.min_web` (mm).
    pub const MIN_WEB: [f64; 2] = [0.0, 10.0];
    /// `fabrication.min_clearance` (mm).
    pub const MIN_CLEARANCE: [f64; 2] = [0.0, 10.0];
    /// `fabrication.seams_per_sheet` (seams a laser sheet is worth).
    pub const SEAMS_PER_SHEET: [f64; 2] = [0.0, 10_000.0];
    /// `fabrication.hinge_length` (mm).
    pub const HINGE_LENGTH: [f64; 2] = [0.1, 10_000.0];
    /// `fabrication.areal_density.*` (g/m²): from tissue paper to 10 mm of steel.
    pub const AREAL_DENSITY: [f64; 2] = [1.0, 100_000.0];
}

/// The strings' material and rest length: exponents that keep Eq. 16 finite, and a rest length
/// the bands can stretch from to the cell's widest point, W1 = 2c·sin β.
fn check_strings(s: &super::StringsTable, p: &super::PatternTable, findings: &mut Findings) {
    findings.within("strings.modulus", s.modulus, range::STRING_MODULUS, " MPa");
    findings.within("strings.area", s.area, range::STRING_AREA, " mm^2");
    let [alpha1, alpha2] = s.ogden;
    let ogden = format!("[{alpha1}, {alpha2}]");
    if !(alpha1.is_finite() && alpha2.is_finite()) {
        findings.add("strings.ogden", ogden, "exponents must be finite numbers");
    } else if alpha1 == 0.0 || alpha2 == 0.0 {
        findings.add("strings.ogden", ogden, "exponents must be non-zero (Eq. 16 divides by each of them)");
    } else if alpha1.abs().max(alpha2.abs()) > range::MAX_OGDEN {
        findings.add(
            "strings.ogden",
            ogden,
            format!("exponents must lie in [-{0}, {0}], the range morphcut models", range::MAX_OGDEN),
        );
    } else if (alpha1 - alpha2).abs() < range::MIN_OGDEN_GAP {
        findings.add(
            "strings.ogden",
            ogden,
            format!(
                "the two exponents must differ by at least {} (Eq. 16 divides by alpha1 - alpha2)",
                range::MIN_OGDEN_GAP
            ),
        );
    }
    match s.rest_length {
        Some(rest_length) => check_rest_length("strings.rest_length", rest_length, p, findings),
        None => check_default_rest_length(p, findings),
    }
}

/// The bands' default rest length, the rest width W0, within the same stretch as one given: a
/// cell resting nearly flat would otherwise stretch them past breaking on its way to W1. Left
/// to `check_pattern` where the rest angle is itself out of range.
fn check_default_rest_length(p: &super::PatternTable, findings: &mut Findings) {
    let (psi, beta) = (deg_to_rad(p.rest_psi), deg_to_rad(p.beta));
    let (rest, widest) = (crate::geometry::width(p.c, psi), crate::geometry::max_width(p.c, beta));
    let sane = rest.is_finite() && widest.is_finite() && rest > 0.0 && p.rest_psi < 2.0 * p.beta;
    if sane && widest / rest > range::MAX_STRETCH {
        findings.add(
            "strings.rest_length",
            format!("not set, so the rest width W0 = {rest:.4} mm at pattern.rest_psi = {}°", readable(p.rest_psi)),
            format!(
                "the bands would stretch {:.1}x to the cell's widest W1 = {widest:.4} mm, more than {}x: set strings.rest_length to at least {:.4} mm, or rest the cell wider",
                widest / rest,
                range::MAX_STRETCH,
                widest / range::MAX_STRETCH
            ),
        );
    }
}

/// A band rest length `field` the bands can stretch from to the cell's widest point W1.
fn check_rest_length(field: &str, rest_length: f64, p: &super::PatternTable, findings: &mut Findings) {
    let widest = crate::geometry::max_width(p.c, deg_to_rad(p.beta));
    if !widest.is_finite() || widest <= 0.0 {
        findings.positive(field, rest_length, " mm");
        return;
    }
    let bounds = [widest / range::MAX_STRETCH, widest * range::MAX_REST_OVER_W1];
    if !rest_length.is_finite() {
        findings.add(field, format!("{rest_length}"), "is not a finite number");
    } else if !(bounds[0]..=bounds[1]).contains(&rest_length) {
        findings.add(
            field,
            format!("{} mm", readable(rest_length)),
            format!(
                "must lie in [{:.4}, {:.4}] mm: the bands stretch at most {}x, to the cell's widest W1 = {widest:.4} mm",
                bounds[0],
                bounds[1],
                range::MAX_STRETCH
            ),
        );
    }
}

/// The most rows and columns of a sheet. `check` solves each of the 2^rows branch patterns and
/// reports every stable state: 2^12 = 4096 patterns take a quarter of a second and a report of
/// about a megabyte; 2^16 take seconds and tens of megabytes.
pub const MAX_ROWS: i64 = 12;
/// See [`MAX_ROWS`].
pub const MAX_COLUMNS: i64 = 64;

/// `[tessellation]`: its size, and per-row strings of one entry per row, each in the range of the
/// `[strings]` key it overrides.
fn check_tessellation(
    t: &super::TessellationTable,
    strings: &super::StringsTable,
    p: &super::PatternTable,
    findings: &mut Findings,
) -> super::TessellationSpec {
    for (field, value, max) in
        [("tessellation.rows", t.rows, MAX_ROWS), ("tessellation.columns", t.columns, MAX_COLUMNS)]
    {
        if !(1..=max).contains(&value) {
            findings.add(field, value.to_string(), format!("must lie in 1..={max}, the largest sheet morphcut checks"));
        }
    }
    // Per-row lists are counted against a valid row count only; their values are checked either way.
    let rows_valid = (1..=MAX_ROWS).contains(&t.rows);
    let rows = t.rows.clamp(1, MAX_ROWS) as usize;
    let columns = t.columns.clamp(1, MAX_COLUMNS) as usize;
    let mut row_strings = vec![
        StringSpec {
            modulus: strings.modulus,
            ogden: strings.ogden,
            area: strings.area,
            rest_length: strings.rest_length
        };
        rows
    ];
    let per_row = [
        ("rest_length", &t.strings.rest_length, None, " mm"),
        ("modulus", &t.strings.modulus, Some(range::STRING_MODULUS), " MPa"),
        ("area", &t.strings.area, Some(range::STRING_AREA), " mm^2"),
    ];
    for (key, values, bounds, unit) in per_row {
        let Some(values) = values else { continue };
        let field = format!("tessellation.strings.{key}");
        if rows_valid && values.len() != rows {
            let given = match values.len() {
                1 => "(1 value)".to_string(),
                count => format!("({count} values)"),
            };
            findings.add(&field, given, format!("must give one value per row: {rows}"));
            continue;
        }
        for (row, &value) in values.iter().enumerate() {
            let field = format!("{field}[{row}]");
            let ok = match bounds {
                Some(bounds) => findings.within(&field, value, bounds, unit),
                None => {
                    let before = findings.0.len();
                    check_rest_length(&field, value, p, findings);
                    findings.0.len() == before
                }
            };
            if ok && row < rows {
                match key {
                    "rest_length" => row_strings[row].rest_length = Some(value),
                    "modulus" => row_strings[row].modulus = value,
                    _ => row_strings[row].area = value,
                }
            }
        }
    }
    super::TessellationSpec { rows, columns, row_strings }
}

/// The longest design name: every output file name (`NAME-decorative-12.pdf`, the longest
/// suffix) stays far below the 255 bytes file systems allow.
pub const MAX_NAME_LEN: usize = 100;

/// A name is one plain file-name component, as it names the output folder and files: no
/// separators, no control or reserved characters, not hidden, not `.` or `..`, not too long.
fn check_name(name: &str, from_file_name: bool, findings: &mut Findings) {
    let origin = if from_file_name { " (taken from the design file's name; set `name` in the file)" } else { "" };
    let reserved = |ch: char| ch.is_control() || matches!(ch, '/' | '\\' | ':' | '*' | '?' | '"' | '<' | '>' | '|');
    let reason = if name.trim().is_empty() {
        Some("must not be empty".to_string())
    } else if name.len() > MAX_NAME_LEN {
        Some(format!("is {} bytes long; names output files, so keep it to {MAX_NAME_LEN}", name.len()))
    } else if name.starts_with('.') || name.starts_with('-') {
        Some("must not start with '.' or '-': it names output files and folders".to_string())
    } else if name.trim() != name {
        Some("must not start or end with spaces".to_string())
    } else {
        name.chars()
            .find(|&ch| reserved(ch))
            .map(|ch| format!("must not contain {ch:?}: it names output files and folders"))
    };
    if let Some(reason) = reason {
        findings.add("name", format!("{name:?}"), format!("{reason}{origin}"));
    }
}

/// The domain of the Morph cell parametrisation: `0 < β < α < 90°`, `0 < ψ0 < 2β`, positive
/// lengths (see `MODEL-NOTES.md`).
fn check_pattern(p: &super::PatternTable, findings: &mut Findings) {
    let lengths_ok = findings.within("pattern.a", p.a, range::CREASE_LENGTH, " mm")
        & findings.within("pattern.c", p.c, range::CREASE_LENGTH, " mm");
    let alpha_ok = findings.positive("pattern.alpha", p.alpha, "°");
    let beta_ok = findings.positive("pattern.beta", p.beta, "°");
    let psi_ok = findings.positive("pattern.rest_psi", p.rest_psi, "°");
    if !(alpha_ok && beta_ok) {
        return;
    }
    let (alpha, beta) = (p.alpha, p.beta);
    let shown_beta = readable(beta);
    let cos_product = deg_to_rad(alpha).cos() * deg_to_rad(beta).cos();
    if alpha == beta {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            format!("equals pattern.beta = {shown_beta}°: with alpha = beta the reverted branch collapses (phi stays 0), so the cell cannot snap; make alpha larger than beta"),
        );
        return;
    }
    if alpha < beta {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            format!("is smaller than pattern.beta = {shown_beta}°: alpha (the a-c panels) must be the larger angle, or crease X goes flat first; swap the two values"),
        );
        return;
    }
    if cos_product <= 0.0 {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            format!("with pattern.beta = {shown_beta}° gives cos(alpha)*cos(beta) = {cos_product:.4} <= 0: no orthorhombic cell exists (b = a*cos(alpha)/cos(beta) would not be positive); keep alpha below 90°"),
        );
        return;
    }
    if alpha >= 90.0 {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            "must be below 90°: morphcut models cells with 0 < beta < alpha < 90°",
        );
        return;
    }
    if alpha - beta < range::MIN_ALPHA_MINUS_BETA {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            format!(
                "is within {}° of pattern.beta = {shown_beta}°: the reverted branch all but collapses there; widen the gap",
                range::MIN_ALPHA_MINUS_BETA
            ),
        );
        return;
    }
    let b = p.a * deg_to_rad(alpha).cos() / deg_to_rad(beta).cos();
    if lengths_ok && b < range::MIN_B {
        findings.add(
            "pattern.alpha",
            format!("{}°", readable(alpha)),
            format!(
                "with pattern.beta = {shown_beta}° and pattern.a = {} mm gives crease Y a length b = a*cos(alpha)/cos(beta) = {b:.3e} mm, below {} mm; use a smaller alpha or a longer a",
                readable(p.a),
                range::MIN_B
            ),
        );
    }
    if psi_ok && p.rest_psi < range::MIN_REST_PSI {
        findings.add(
            "pattern.rest_psi",
            format!("{}°", readable(p.rest_psi)),
            format!("must be at least {}°: the cell is folded flat at 0", range::MIN_REST_PSI),
        );
    }
    if psi_ok && p.rest_psi >= 2.0 * beta {
        findings.add(
            "pattern.rest_psi",
            format!("{}°", readable(p.rest_psi)),
            format!(
                "must be below psi_max = 2*beta = {}°, where crease Y goes flat; the rest state lies before it",
                readable(2.0 * beta)
            ),
        );
    }
}

/// Every fabrication key within its range; the checks against the panels' own sizes come when
/// the pieces are laid out ([`crate::layers`]), which knows them.
fn check_fabrication(f: &super::FabricationTable, findings: &mut Findings) {
    for (field, value, bounds) in [
        ("fabrication.sheet[0]", f.sheet[0], range::SHEET),
        ("fabrication.sheet[1]", f.sheet[1], range::SHEET),
        ("fabrication.spacing", f.spacing, range::SPACING),
        ("fabrication.kerf", f.kerf, range::KERF),
        ("fabrication.hinge_width", f.hinge_width, range::HINGE_WIDTH),
        ("fabrication.hinge_end_clearance", f.hinge_end_clearance, range::HINGE_END_CLEARANCE),
        ("fabrication.tab_depth", f.tab_depth, range::TAB_DEPTH),
        ("fabrication.cover_thickness", f.cover_thickness, range::COVER_THICKNESS),
        ("fabrication.decor_margin", f.decor_margin, range::DECOR_MARGIN),
        ("fabrication.anchor_inset", f.anchor_inset, range::ANCHOR_INSET),
        ("fabrication.band_section[0]", f.band_section[0], range::BAND_SECTION),
        ("fabrication.band_section[1]", f.band_section[1], range::BAND_SECTION),
        ("fabrication.tie_allowance", f.tie_allowance, range::TIE_ALLOWANCE),
        ("fabrication.band_flat_length", f.band_flat_length, range::BAND_FLAT_LENGTH),
        ("fabrication.min_web", f.min_web, range::MIN_WEB),
        ("fabrication.min_clearance", f.min_clearance, range::MIN_CLEARANCE),
    ] {
        findings.within(field, value, bounds, " mm");
    }
    findings.within("fabrication.cover_scale", f.cover_scale, range::COVER_SCALE, "");
    findings.within("fabrication.seams_per_sheet", f.seams_per_sheet, range::SEAMS_PER_SHEET, " seams");
    let densities = &f.areal_density;
    for (field, value) in [
        ("fabrication.areal_density.base", Some(densities.base)),
        ("fabrication.areal_density.adhesive", Some(densities.adhesive)),
        ("fabrication.areal_density.cover", densities.cover),
        ("fabrication.areal_density.decorative", Some(densities.decorative)),
    ] {
        if let Some(value) = value {
            findings.within(field, value, range::AREAL_DENSITY, " g/m^2");
        }
    }
    if let Some(length) = f.hinge_length {
        findings.within("fabrication.hinge_length", length, range::HINGE_LENGTH, " mm");
    }
    if let Some(hole) = f.anchor_hole
        && findings.within("fabrication.anchor_hole", hole, range::ANCHOR_HOLE, " mm")
        && f.kerf.is_finite()
        && f.kerf >= 0.5 * hole
    {
        findings.add(
            "fabrication.kerf",
            format!("{} mm", f.kerf),
            format!(
                "must be less than half of fabrication.anchor_hole ({hole} mm): the holes are drawn a kerf smaller, so the laser cuts them to size"
            ),
        );
    }
}
