//! A reader for the SVG sheets morphcut writes, independent of the code that writes them: the
//! layers by id, with their polygons, circles and texts in sheet millimetres, y up.

use std::collections::HashMap;

/// A point on the sheet (mm, y up from the bottom edge, as the laser sees the sheet).
pub type Point = [f64; 2];

/// One text element.
#[derive(Debug, Clone)]
pub struct Text {
    /// Its anchor (the middle of the baseline, `text-anchor="middle"`).
    pub at: Point,
    /// Font size (mm).
    pub size: f64,
    /// Its characters.
    pub text: String,
}

/// One layer (`<g id=...>`): what it draws.
#[derive(Debug, Clone, Default)]
pub struct Layer {
    /// Closed paths (`M … L … z`).
    pub polygons: Vec<Vec<Point>>,
    /// Circles: centre and radius.
    pub circles: Vec<(Point, f64)>,
    /// Texts.
    pub texts: Vec<Text>,
    /// The group's own attributes.
    pub attributes: HashMap<String, String>,
}

/// A whole sheet.
#[derive(Debug, Clone)]
pub struct Sheet {
    /// Width and height (mm), from the viewBox.
    pub size: [f64; 2],
    /// The layers by id.
    pub layers: HashMap<String, Layer>,
    /// The root element's attributes.
    pub root: HashMap<String, String>,
}

fn attributes(tag: &str) -> HashMap<String, String> {
    let mut out = HashMap::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].rsplit(|c: char| c.is_whitespace() || c == '<').next().unwrap_or("").to_string();
        let value_start = eq + 2;
        let value_end = value_start + rest[value_start..].find('"').expect("a closing quote");
        out.insert(name, rest[value_start..value_end].to_string());
        rest = &rest[value_end + 1..];
    }
    out
}

fn number(attributes: &HashMap<String, String>, name: &str) -> f64 {
    attributes[name].parse().unwrap_or_else(|_| panic!("{name} = {:?} is a number", attributes[name]))
}

/// Reads a sheet written by morphcut.
pub fn read(text: &str) -> Sheet {
    let root_start = text.find("<svg").expect("an svg element");
    let root = attributes(&text[root_start..root_start + text[root_start..].find('>').unwrap()]);
    let view: Vec<f64> = root["viewBox"].split_whitespace().map(|v| v.parse().unwrap()).collect();
    let size = [view[2], view[3]];
    let flip = |x: f64, y: f64| [x, size[1] - y];
    let mut layers: HashMap<String, Layer> = HashMap::new();
    let mut current: Option<String> = None;
    let mut rest = text;
    while let Some(start) = rest.find('<') {
        let end = start + rest[start..].find('>').expect("a closed tag");
        let tag = &rest[start..=end];
        let after = &rest[end + 1..];
        if tag.starts_with("<g") {
            let attrs = attributes(tag);
            let id = attrs.get("id").cloned().unwrap_or_default();
            layers.entry(id.clone()).or_default().attributes = attrs;
            current = if tag.ends_with("/>") { None } else { Some(id) };
        } else if tag.starts_with("</g") {
            current = None;
        } else if let Some(id) = &current {
            let layer = layers.get_mut(id).expect("the open layer");
            let attrs = attributes(tag);
            if tag.starts_with("<path") {
                let data = attrs["d"].replace(['M', 'L', ','], " ");
                let values: Vec<f64> =
                    data.split_whitespace().filter(|t| *t != "z" && *t != "Z").map(|t| t.parse().unwrap()).collect();
                layer.polygons.push(values.chunks(2).map(|xy| flip(xy[0], xy[1])).collect());
            } else if tag.starts_with("<circle") {
                let centre = flip(number(&attrs, "cx"), number(&attrs, "cy"));
                layer.circles.push((centre, number(&attrs, "r")));
            } else if tag.starts_with("<text") {
                let content = after[..after.find('<').unwrap()].trim().to_string();
                let at = flip(number(&attrs, "x"), number(&attrs, "y"));
                layer.texts.push(Text { at, size: number(&attrs, "font-size"), text: content });
            }
        }
        rest = after;
    }
    Sheet { size, layers, root }
}

/// Twice the signed area of a polygon: positive when counter-clockwise.
pub fn twice_area(points: &[Point]) -> f64 {
    let n = points.len();
    (0..n).map(|i| points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1]).sum()
}

/// The polygon counter-clockwise.
pub fn counter_clockwise(points: &[Point]) -> Vec<Point> {
    let mut out = points.to_vec();
    if twice_area(&out) < 0.0 {
        out.reverse();
    }
    out
}

/// Whether `p` is inside the polygon (even-odd).
pub fn contains(polygon: &[Point], p: Point) -> bool {
    let n = polygon.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            inside = !inside;
        }
    }
    inside
}

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

fn length(v: Point) -> f64 {
    v[0].hypot(v[1])
}

/// Distance from `p` to the segment `a b`.
pub fn point_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = sub(b, a);
    let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
    length(sub(p, [a[0] + t * ab[0], a[1] + t * ab[1]]))
}

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn crossing(p0: Point, p1: Point, q0: Point, q1: Point) -> bool {
    let (d1, d2, d3, d4) = (cross(q0, q1, p0), cross(q0, q1, p1), cross(p0, p1, q0), cross(p0, p1, q1));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Distance between the boundaries of two polygons: 0 where they cross.
pub fn boundary_distance(a: &[Point], b: &[Point]) -> f64 {
    let mut gap = f64::INFINITY;
    for i in 0..a.len() {
        let (p0, p1) = (a[i], a[(i + 1) % a.len()]);
        for j in 0..b.len() {
            let (q0, q1) = (b[j], b[(j + 1) % b.len()]);
            if crossing(p0, p1, q0, q1) {
                return 0.0;
            }
            gap = gap
                .min(point_segment(p0, q0, q1))
                .min(point_segment(p1, q0, q1))
                .min(point_segment(q0, p0, p1))
                .min(point_segment(q1, p0, p1));
        }
    }
    gap
}

/// Distance from `p` to the polygon's boundary.
pub fn point_boundary(polygon: &[Point], p: Point) -> f64 {
    (0..polygon.len())
        .map(|i| point_segment(p, polygon[i], polygon[(i + 1) % polygon.len()]))
        .fold(f64::INFINITY, f64::min)
}

/// The interior angle (degrees) at corner `i` of a counter-clockwise polygon.
pub fn corner_angle(polygon: &[Point], i: usize) -> f64 {
    let n = polygon.len();
    let (prev, here, next) = (polygon[(i + n - 1) % n], polygon[i], polygon[(i + 1) % n]);
    let (u, v) = (sub(prev, here), sub(next, here));
    ((u[0] * v[0] + u[1] * v[1]) / (length(u) * length(v))).acos().to_degrees()
}

/// Length of the edge leaving corner `i` counter-clockwise.
pub fn edge_after(polygon: &[Point], i: usize) -> f64 {
    length(sub(polygon[(i + 1) % polygon.len()], polygon[i]))
}

/// Length of the edge arriving at corner `i` counter-clockwise.
pub fn edge_before(polygon: &[Point], i: usize) -> f64 {
    let n = polygon.len();
    length(sub(polygon[i], polygon[(i + n - 1) % n]))
}
