//! The prototype's materials.

/// One material of the layered prototype; each goes on its own sheets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Material {
    /// Durilla Premium Ice Paper (paper–film–paper laminate), engraved for hinges.
    Base,
    /// 3M 8153LE (300LSE) adhesive transfer sheet.
    Adhesive,
    /// Transparent plastic cover sheet.
    Cover,
    /// Construction paper for the outer faces.
    Decorative,
}

impl Material {
    /// All materials, in stacking order from the base.
    pub const ALL: [Material; 4] = [Material::Base, Material::Adhesive, Material::Cover, Material::Decorative];

    /// Short name, used in file names and the bill of materials.
    pub fn key(self) -> &'static str {
        match self {
            Material::Base => "base",
            Material::Adhesive => "adhesive",
            Material::Cover => "cover",
            Material::Decorative => "decorative",
        }
    }

    /// What to buy.
    pub fn description(self) -> &'static str {
        match self {
            Material::Base => "Durilla Premium Ice Paper (paper-film-paper laminate)",
            Material::Adhesive => "3M 8153LE (300LSE) adhesive transfer sheet",
            Material::Cover => "transparent plastic sheet",
            Material::Decorative => "construction paper",
        }
    }

    /// Nominal thickness (mm). The cover's is the paper's 0.5 mm; the others are the makers'
    /// usual stock and only feed the bill of materials.
    pub fn thickness(self) -> f64 {
        match self {
            Material::Base => 0.25,
            Material::Adhesive => 0.05,
            Material::Cover => 0.5,
            Material::Decorative => 0.2,
        }
    }
}
