//! DXF R2000 sheets through the `dxf` crate: closed LWPOLYLINEs, circles and text on one layer
//! per operation, in millimetres.

use super::sheet_walk::{SheetSurface, walk_sheet};
use super::{Operation, round_coord};
use crate::layers::polygon::P2;
use crate::layers::{Label, Sheet};
use chrono::TimeZone;
use dxf::entities::{Circle, Entity, EntityType, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, HorizontalTextJustification, Units};
use dxf::tables::Layer;
use dxf::{Color, Drawing, LwPolylineVertex, Point};

/// Days from 1900-01-01 to 2000-01-01, the date every file carries.
const DAYS_1900_TO_2000: i64 = 36_524;

/// Renders `sheet` as a DXF R2000 file.
pub fn write_dxf_r2000(sheet: &Sheet) -> Vec<u8> {
    let mut drawing = Drawing::new();
    let header = &mut drawing.header;
    header.version = AcadVersion::R2000;
    header.default_drawing_units = Units::Millimeters; // $INSUNITS = 4
    header.drawing_units = DrawingUnits::Metric; // $MEASUREMENT = 1
    // Reproducible bytes: no clock, no random GUIDs. The crate writes a local date as days since
    // its local 1900 epoch (its `as_double_local`), and that epoch's offset from UTC differs from
    // 2000's in many zones (Sydney: LMT +10:04:52 against +11:00). Built as that epoch plus whole
    // days, the date is written as exactly 2451545.0 (2000-01-01) in every time zone.
    let epoch = chrono::Local.with_ymd_and_hms(1900, 1, 1, 0, 0, 0).earliest().expect("1900-01-01 exists locally");
    let local = epoch + chrono::Duration::days(DAYS_1900_TO_2000);
    header.creation_date = local;
    header.update_date = local;
    let universal = chrono::Utc.with_ymd_and_hms(2000, 1, 1, 0, 0, 0).single().expect("a valid time");
    header.creation_date_universal = universal;
    header.update_date_universal = universal;
    header.fingerprint_guid = uuid::Uuid::nil();
    header.version_guid = uuid::Uuid::nil();
    // Extents and limits are the sheet: LibreCAD sizes its paper from the limits, which the crate
    // otherwise leaves at its imperial 12 x 9.
    let corner = Point::new(round_coord(sheet.size[0]), round_coord(sheet.size[1]), 0.0);
    header.minimum_drawing_extents = Point::origin();
    header.maximum_drawing_extents = corner.clone();
    header.minimum_drawing_limits = Point::origin();
    header.maximum_drawing_limits = corner.clone();
    header.paperspace_minimum_drawing_limits = Point::origin();
    header.paperspace_maximum_drawing_limits = corner;

    for op in Operation::ALL {
        drawing.add_layer(Layer {
            name: op.dxf_layer().to_string(),
            color: Color::from_index(op.aci()),
            ..Default::default()
        });
    }
    walk_sheet(sheet, &mut DxfSurface { drawing: &mut drawing });
    let mut out = Vec::new();
    drawing.save(&mut out).expect("writing a DXF to memory cannot fail");
    out
}

/// The drawing being filled, entity by entity, each on its operation's layer.
struct DxfSurface<'a> {
    drawing: &'a mut Drawing,
}

impl DxfSurface<'_> {
    fn add(&mut self, op: Operation, specific: EntityType) {
        let mut entity = Entity::new(specific);
        entity.common.layer = op.dxf_layer().to_string();
        entity.common.color = Color::by_layer();
        self.drawing.add_entity(entity);
    }
}

impl SheetSurface for DxfSurface<'_> {
    fn polygon(&mut self, op: Operation, points: &[P2]) {
        let mut line = LwPolyline {
            vertices: points
                .iter()
                .map(|p| LwPolylineVertex { x: round_coord(p.x), y: round_coord(p.y), ..Default::default() })
                .collect(),
            ..Default::default()
        };
        line.set_is_closed(true);
        self.add(op, EntityType::LwPolyline(line));
    }

    fn circle(&mut self, op: Operation, centre: &P2, radius: f64) {
        let centre = Point::new(round_coord(centre.x), round_coord(centre.y), 0.0);
        self.add(op, EntityType::Circle(Circle::new(centre, round_coord(radius))));
    }

    fn label(&mut self, op: Operation, label: &Label) {
        self.add(op, EntityType::Text(text(label)));
    }
}

/// A centred TEXT entity: DXF places centred text at its second alignment point, and measures
/// text by its cap height, so the baseline is half a cap height below the label's centre.
fn text(label: &Label) -> Text {
    let at = Point::new(round_coord(label.at.x), round_coord(label.at.y - 0.5 * label.height), 0.0);
    Text {
        location: at.clone(),
        second_alignment_point: at,
        text_height: round_coord(label.height),
        value: label.text.clone(),
        horizontal_text_justification: HorizontalTextJustification::Center,
        ..Default::default()
    }
}
