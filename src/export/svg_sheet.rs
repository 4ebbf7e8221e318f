//! SVG sheets sized in millimetres, one user unit per mm, y pointing down; each operation an
//! Inkscape layer.

use super::sheet_walk::{BASELINE_BELOW_CENTRE, FONT_PER_CAP, HAIRLINE, SheetSurface, walk_sheet};
use super::{Operation, round_coord};
use crate::layers::polygon::P2;
use crate::layers::{Label, Sheet};
use svg::node::element::{Circle, Group, Path, Text, path::Data};
use svg::{Document, Node};

/// The namespace of Inkscape's layer attributes.
const INKSCAPE_NAMESPACE: &str = "http://www.inkscape.org/namespaces/inkscape";

/// The SVG being written: the document, and the layer being filled.
struct SvgSurface {
    height: f64,
    document: Document,
    group: Option<Group>,
}

impl SvgSurface {
    /// The one place SVG coordinates are made: y flips, values are rounded.
    fn at(&self, p: &P2) -> (f64, f64) {
        (round_coord(p.x), round_coord(self.height - p.y))
    }

    fn add(&mut self, node: impl Into<Box<dyn svg::Node>>) {
        self.group.as_mut().expect("inside a layer").append(node);
    }
}

impl SheetSurface for SvgSurface {
    fn begin(&mut self, op: Operation) {
        // Each operation is an Inkscape layer (its Layers panel lists them; LightBurn still sorts
        // by colour), in the order the laser should run them.
        self.group = Some(
            Group::new()
                .set("id", op.dxf_layer())
                .set("inkscape:groupmode", "layer")
                .set("inkscape:label", op.layer_label()),
        );
    }

    fn end(&mut self, _op: Operation) {
        let group = self.group.take().expect("inside a layer");
        self.document.append(group);
    }

    fn polygon(&mut self, op: Operation, points: &[P2]) {
        let mut data = Data::new().move_to(self.at(&points[0]));
        for p in &points[1..] {
            data = data.line_to(self.at(p));
        }
        let path = Path::new().set("d", data.close());
        let path = if op == Operation::Engrave {
            path.set("fill", op.svg_color()).set("stroke", "none")
        } else {
            path.set("fill", "none").set("stroke", op.svg_color()).set("stroke-width", HAIRLINE)
        };
        self.add(path);
    }

    fn circle(&mut self, op: Operation, centre: &P2, radius: f64) {
        let (cx, cy) = self.at(centre);
        let circle = Circle::new().set("cx", cx).set("cy", cy).set("r", round_coord(radius));
        self.add(circle.set("fill", "none").set("stroke", op.svg_color()).set("stroke-width", HAIRLINE));
    }

    fn label(&mut self, op: Operation, label: &Label) {
        let (x, y) = self.at(&label.at);
        let text = Text::new(label.text.as_str())
            .set("x", x)
            .set("y", round_coord(y + BASELINE_BELOW_CENTRE * label.height))
            .set("font-size", round_coord(label.height * FONT_PER_CAP))
            .set("font-family", "sans-serif")
            .set("text-anchor", "middle")
            .set("fill", op.svg_color());
        self.add(text);
    }
}

/// Renders `sheet` as an SVG document.
pub fn write_svg(sheet: &Sheet) -> Vec<u8> {
    let [width, height] = sheet.size;
    let document = Document::new()
        .set("xmlns:inkscape", INKSCAPE_NAMESPACE)
        .set("width", format!("{}mm", round_coord(width)))
        .set("height", format!("{}mm", round_coord(height)))
        .set("viewBox", (0, 0, round_coord(width), round_coord(height)));
    let mut surface = SvgSurface { height, document, group: None };
    walk_sheet(sheet, &mut surface);
    let mut out = surface.document.to_string().into_bytes();
    out.push(b'\n');
    out
}
