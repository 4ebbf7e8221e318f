//! SVG sheets sized in millimetres, one user unit per mm, y pointing down.

use super::{Operation, round_coord};
use crate::layers::Sheet;
use crate::layers::polygon::P2;
use svg::Document;
use svg::node::element::{Circle, Group, Path, Text, path::Data};

/// The namespace of Inkscape's layer attributes.
const INKSCAPE_NAMESPACE: &str = "http://www.inkscape.org/namespaces/inkscape";

/// Cut stroke width (mm): a hairline, which print-driver lasers treat as a vector cut.
const HAIRLINE: f64 = 0.01;

/// Renders `sheet` as an SVG document.
pub fn write_svg(sheet: &Sheet) -> Vec<u8> {
    let [width, height] = sheet.size;
    // The one place SVG coordinates are made: y flips, values are rounded.
    let at = |p: &P2| (round_coord(p.x), round_coord(height - p.y));
    let polygon = |points: &[P2]| {
        let mut data = Data::new().move_to(at(&points[0]));
        for p in &points[1..] {
            data = data.line_to(at(p));
        }
        data.close()
    };
    let stroke = |op: Operation, path: Path| {
        path.set("fill", "none").set("stroke", op.svg_color()).set("stroke-width", HAIRLINE)
    };
    let mut document = Document::new()
        .set("xmlns:inkscape", INKSCAPE_NAMESPACE)
        .set("width", format!("{}mm", round_coord(width)))
        .set("height", format!("{}mm", round_coord(height)))
        .set("viewBox", (0, 0, round_coord(width), round_coord(height)));
    for op in Operation::ALL {
        // Each operation is an Inkscape layer (its Layers panel lists them; LightBurn still sorts
        // by colour), in the order the laser should run them.
        let mut group = Group::new()
            .set("id", op.dxf_layer())
            .set("inkscape:groupmode", "layer")
            .set("inkscape:label", op.layer_label());
        match op {
            Operation::Engrave => {
                for piece in &sheet.pieces {
                    for area in &piece.engraved {
                        group = group
                            .add(Path::new().set("d", polygon(area)).set("fill", op.svg_color()).set("stroke", "none"));
                    }
                }
            }
            Operation::InnerCut => {
                for hole in sheet.pieces.iter().flat_map(|p| &p.holes) {
                    let (cx, cy) = at(&hole.center);
                    let circle = Circle::new().set("cx", cx).set("cy", cy).set("r", round_coord(hole.radius));
                    group = group
                        .add(circle.set("fill", "none").set("stroke", op.svg_color()).set("stroke-width", HAIRLINE));
                }
            }
            Operation::OuterCut => {
                group = group.add(stroke(op, Path::new().set("d", polygon(&sheet.reference))));
                for piece in &sheet.pieces {
                    group = group.add(stroke(op, Path::new().set("d", polygon(&piece.outline))));
                }
            }
            Operation::Annotate => {
                let labels = sheet.pieces.iter().flat_map(|p| &p.labels).chain(std::iter::once(&sheet.reference_label));
                for label in labels {
                    let (x, y) = at(&label.at);
                    let text = Text::new(label.text.as_str())
                        .set("x", x)
                        .set("y", round_coord(y + 0.35 * label.height))
                        .set("font-size", round_coord(label.height * 1.4))
                        .set("font-family", "sans-serif")
                        .set("text-anchor", "middle")
                        .set("fill", op.svg_color());
                    group = group.add(text);
                }
            }
        }
        document = document.add(group);
    }
    let mut out = document.to_string().into_bytes();
    out.push(b'\n');
    out
}
