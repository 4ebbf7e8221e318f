//! The one table of laser operations: colour in SVG, layer and ACI colour in DXF.

/// What the laser does with a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operation {
    /// Cut around a piece (and the reference rectangle).
    OuterCut,
    /// Cut out a hole inside a piece; cut before the outer cuts.
    InnerCut,
    /// Engrave a filled area: the hinge bands.
    Engrave,
    /// Labels for assembly; never sent to the laser.
    Annotate,
}

impl Operation {
    /// All operations, in the order they are written and a laser that cuts in file order runs
    /// them: engrave while the sheet is whole and flat, holes before the outlines (a piece that
    /// drops out first leaves its holes uncut), labels last (never cut).
    pub const ALL: [Operation; 4] = [Operation::Engrave, Operation::InnerCut, Operation::OuterCut, Operation::Annotate];

    /// SVG colour (the boxes.py convention: black outer cut, blue inner cut, green engrave,
    /// red annotation).
    pub fn svg_color(self) -> &'static str {
        match self {
            Operation::OuterCut => "#000000",
            Operation::InnerCut => "#0000ff",
            Operation::Engrave => "#00aa00",
            Operation::Annotate => "#ff0000",
        }
    }

    /// What a person calls the layer, in SVG layer names and the guide.
    pub fn layer_label(self) -> &'static str {
        match self {
            Operation::OuterCut => "outer cut",
            Operation::InnerCut => "inner cut (holes)",
            Operation::Engrave => "engrave (hinge bands)",
            Operation::Annotate => "annotation (do not cut)",
        }
    }

    /// DXF layer name.
    pub fn dxf_layer(self) -> &'static str {
        match self {
            Operation::OuterCut => "CUT",
            Operation::InnerCut => "CUT_INNER",
            Operation::Engrave => "ENGRAVE",
            Operation::Annotate => "ANNOTATE",
        }
    }

    /// AutoCAD Color Index of the DXF layer (7 white/black, 5 blue, 3 green, 1 red).
    pub fn aci(self) -> u8 {
        match self {
            Operation::OuterCut => 7,
            Operation::InnerCut => 5,
            Operation::Engrave => 3,
            Operation::Annotate => 1,
        }
    }
}
